#!/usr/bin/env bash
# Cancels a job: a queued one at once, a running one at its next stage. Prints its status.
#   clients/curl/cancel.sh JOB_ID
set -euo pipefail
id=${1:?usage: cancel.sh JOB_ID}
url=${FLATCUT_URL:-http://localhost:8080}
auth=(); [ -n "${FLATCUT_API_KEY:-}" ] && auth=(-H "Authorization: Bearer $FLATCUT_API_KEY")
curl -sS --fail-with-body "${auth[@]}" -X DELETE "$url/v1/jobs/$id"
echo
