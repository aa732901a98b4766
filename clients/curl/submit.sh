#!/usr/bin/env bash
# Submits a mesh file, waits for the job, saves its SVG pattern (and the result document).
#   clients/curl/submit.sh MESH [OUT.svg] [OUT.json]        e.g.  clients/curl/submit.sh tests/data/cow.obj
# FLATCUT_URL (default http://localhost:8080); FLATCUT_API_KEY if the service wants one. Parameters go in
# the query: FLATCUT_QUERY='strategy=auto&units=mm'.
set -euo pipefail
mesh=${1:?usage: submit.sh MESH [OUT.svg] [OUT.json]}
svg=${2:-$(basename "${mesh%.*}").svg}
json=${3:-$(basename "${mesh%.*}").json}
url=${FLATCUT_URL:-http://localhost:8080}
auth=(); [ -n "${FLATCUT_API_KEY:-}" ] && auth=(-H "Authorization: Bearer $FLATCUT_API_KEY")
case "${mesh##*.}" in
  obj|OBJ) type=model/obj ;; off|OFF) type=model/off ;; ply|PLY) type=model/ply ;; stl|STL) type=model/stl ;;
  *) echo "submit.sh: cannot tell the format of $mesh (obj, off, ply, stl)" >&2; exit 2 ;;
esac

# An error answer (problem+json, naming what is wrong) goes to stderr and the script stops.
call() {
  local answer
  if ! answer=$(curl -sS --fail-with-body "${auth[@]}" "$@"); then echo "$answer" >&2; return 1; fi
  printf '%s' "$answer"
}

job=$(call -H "Content-Type: $type" \
  -H "Idempotency-Key: $(cat /proc/sys/kernel/random/uuid 2>/dev/null || date +%s%N)" \
  --data-binary @"$mesh" "$url/v1/jobs?${FLATCUT_QUERY:-}")
id=$(printf '%s' "$job" | sed -n 's/.*"id":"\([^"]*\)".*/\1/p')
echo "job $id" >&2

while :; do
  status=$(call "$url/v1/jobs/$id")
  state=$(printf '%s' "$status" | sed -n 's/.*"state":"\([a-z]*\)".*/\1/p')
  case "$state" in
    succeeded) break ;;
    failed|cancelled) echo "$status" >&2; exit 1 ;;
  esac
  sleep 0.5
done

curl -sS --fail-with-body "${auth[@]}" -o "$svg" "$url/v1/jobs/$id/result?format=svg"
curl -sS --fail-with-body "${auth[@]}" -o "$json" "$url/v1/jobs/$id/result"
echo "$svg $json" >&2
echo "$id"
