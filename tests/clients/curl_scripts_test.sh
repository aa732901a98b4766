#!/usr/bin/env bash
# Runs every script of clients/curl against the flatcutd at FLATCUT_URL (with_server.py starts one with
# --workers 1) and checks what they produced: the cow's seams and pattern, files that parse.
set -euo pipefail
cd "$(dirname "$0")/../.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
check() { /usr/bin/python3 -c "$1" "${@:2}" || { echo "FAILED: $1 ${*:2}" >&2; exit 1; }; }

# submit.sh: the cow, its SVG and its result document.
id=$(FLATCUT_QUERY='units=cm' clients/curl/submit.sh tests/data/cow.obj "$work/cow.svg" "$work/cow.json")
check 'import json, sys; d = json.load(open(sys.argv[1]))
assert d["seams"]["paths"], "no seams"
assert len(d["pattern"]["faces"]) == 5804 == d["input"]["file_faces"], len(d["pattern"]["faces"])
assert d["pattern"]["units"] == "cm" and d["metrics"]["flipped_triangles"] == 0' "$work/cow.json"
check 'import sys, xml.etree.ElementTree as E; r = E.parse(sys.argv[1]).getroot()
assert r.tag.endswith("svg") and len(list(r.iter("{http://www.w3.org/2000/svg}path"))) > 0' "$work/cow.svg"
[ -n "$id" ]

# flatten.sh: a small patch, as JSON and as DXF.
/usr/bin/python3 tests/clients/curved_patch.py 4 "$work/patch.obj"
clients/curl/flatten.sh "$work/patch.obj" "$work/patch.json" json
check 'import json, sys; d = json.load(open(sys.argv[1])); assert len(d["pattern"]["faces"]) == 32' "$work/patch.json"
clients/curl/flatten.sh "$work/patch.obj" "$work/patch.dxf" dxf
check 'import sys, ezdxf; doc = ezdxf.readfile(sys.argv[1]); assert len(doc.modelspace().query("POLYLINE")) > 0' "$work/patch.dxf"
if clients/curl/flatten.sh "$work/patch.obj" "$work/x" png 2>/dev/null; then echo "FAILED: png accepted" >&2; exit 1; fi

# cancel.sh: a job queued behind a running one, held running (with_server.py's hold file) so that the
# second cannot start before it is cancelled.
submit() { curl -sS --fail-with-body -H 'Content-Type: model/obj' --data-binary @tests/data/cow.obj "$FLATCUT_URL/v1/jobs" | sed -n 's/.*"id":"\([^"]*\)".*/\1/p'; }
touch "$FLATCUT_TEST_HOLD_FILE"
first=$(submit)
second=$(submit)
clients/curl/cancel.sh "$second" > "$work/cancel.json"
check 'import json, sys; d = json.load(open(sys.argv[1])); assert d["state"] == "cancelled", d' "$work/cancel.json"
# And submit.sh reports a bad mesh with the service's own words, exiting non-zero.
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n' > "$work/bad.obj"
if clients/curl/submit.sh "$work/bad.obj" "$work/bad.svg" "$work/bad.json" > "$work/bad.out" 2>&1; then echo "FAILED: bad mesh accepted" >&2; exit 1; fi
grep -q '"code":"invalid-mesh"' "$work/bad.out"
clients/curl/cancel.sh "$first" > /dev/null
rm -f "$FLATCUT_TEST_HOLD_FILE"
echo "curl scripts: all checks passed"
