#!/usr/bin/env bash
# Flattens a small mesh in one request (POST /v1/flatten) and writes the result in the format asked.
#   clients/curl/flatten.sh MESH OUT [json|svg|obj|dxf]     e.g.  clients/curl/flatten.sh patch.obj patch.svg svg
# FLATCUT_URL (default http://localhost:8080), FLATCUT_API_KEY, FLATCUT_QUERY as in submit.sh.
set -euo pipefail
mesh=${1:?usage: flatten.sh MESH OUT [json|svg|obj|dxf]}
out=${2:?usage: flatten.sh MESH OUT [json|svg|obj|dxf]}
format=${3:-json}
url=${FLATCUT_URL:-http://localhost:8080}
auth=(); [ -n "${FLATCUT_API_KEY:-}" ] && auth=(-H "Authorization: Bearer $FLATCUT_API_KEY")
case "$format" in
  json) accept=application/json ;; svg) accept=image/svg+xml ;; obj) accept=model/obj ;; dxf) accept=image/vnd.dxf ;;
  *) echo "flatten.sh: format is json, svg, obj or dxf, not $format" >&2; exit 2 ;;
esac
curl -sS --fail-with-body "${auth[@]}" -H "Content-Type: application/octet-stream" -H "Accept: $accept" \
  --data-binary @"$mesh" -o "$out" "$url/v1/flatten?format=${mesh##*.}&${FLATCUT_QUERY:-}"
echo "$out" >&2
