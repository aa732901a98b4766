#!/usr/bin/env bash
# Load benchmark of flatcutd with wrk: a real server on loopback, a small mesh.
#  1. the workers' own core time per job, from the server's /metrics after a warm-up, with jobs sent
#     one at a time so that nothing else runs beside them;
#  2. job throughput: wrk submits for SECONDS, then every job is timed until finished (the last one's
#     own finished_at), against workers x 1000 / core-ms-per-job;
#  3. status latency (p50/p99) from wrk while both workers run cow jobs, and the same for /healthz
#     beside busy loops in the workers' place (what any server gets on this machine);
#  4. memory: RSS over ROUNDS rounds of SECONDS of submissions, once their results have expired.
# Usage: tests/bench/service_load.sh [SECONDS] [ROUNDS]   (after a Release build in build/); the data
# folder goes under FLATCUT_BENCH_DIR (default /tmp; /dev/shm takes the disk out of the figures), and
# the patch has FLATCUT_BENCH_PATCH cells a side (default 6: 72 triangles).
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-5}
rounds=${2:-10}
workers=2
port=$((20000 + RANDOM % 20000))
data=$(mktemp -d "${FLATCUT_BENCH_DIR:-/tmp}/flatcut-load.XXXXXX")
body=$(mktemp --suffix=.json)
script=$(mktemp --suffix=.lua)
loops=()  # the busy loops of the floor's run
trap 'kill $server "${loops[@]}" 2>/dev/null || true; rm -rf "$data" "$body" "$script"' EXIT

# An n x n curved patch (2 n^2 triangles), as JSON arrays.
patch=${FLATCUT_BENCH_PATCH:-6}
python3 tests/clients/curved_patch.py "$patch" "$body"

build/bin/flatcutd --port "$port" --data-dir "$data" --workers "$workers" --queue-max 1000000 --result-ttl-s 2 2>/dev/null &
server=$!
until curl -sf "localhost:$port/healthz" >/dev/null; do sleep 0.1; done
url="http://127.0.0.1:$port"

metric() { curl -s "$url/metrics" | awk -v name="$1" '$1 == name { print $2 }'; }
# Polls twice a second: the poller's curl and awk run at a higher priority than the nice-10 workers,
# and polling 20 times a second took a sixth of a core from them.
wait_idle() {
  while :; do
    q=$(metric flatcut_queue_depth); b=$(metric flatcut_workers_busy)
    [ "$q" = 0 ] && [ "$b" = 0 ] && break
    sleep 0.5
  done
}
job_id() { python3 -c 'import json,sys; print(json.load(sys.stdin)["id"])'; }
# finished_at of a job, in seconds since the epoch.
finished_at() {
  curl -s "$url/v1/jobs/$1" | python3 -c '
import datetime, json, sys
stamp = json.load(sys.stdin)["finished_at"]
print(datetime.datetime.strptime(stamp, "%Y-%m-%dT%H:%M:%S.%fZ").replace(tzinfo=datetime.timezone.utc).timestamp())'
}

# Core time per job once caches are warm: the stage sums over 200 jobs after 50 of warm-up.
stage_sums() { curl -s "$url/metrics" | awk '/^flatcut_stage_seconds_sum/ { s += $2 } /^flatcut_stage_seconds_count\{stage="load"\}/ { n = $2 } END { print s, n }'; }
# One job at a time on one kept-alive connection, 5 ms apart for the 6 x 6 patch (a job takes about
# 1.5) and longer as the patch grows: no submission, and no curl process starting, overlaps the job
# being timed.
submit_quietly() {
  python3 - "$port" "$body" "$1" "$patch" <<'PY'
import http.client, sys, time
port, body, count, patch = int(sys.argv[1]), open(sys.argv[2], "rb").read(), int(sys.argv[3]), int(sys.argv[4])
gap = 0.005 * max(1.0, (patch / 6) ** 2)
connection = http.client.HTTPConnection("127.0.0.1", port)
for _ in range(count):
    connection.request("POST", "/v1/jobs", body, {"Content-Type": "application/json"})
    response = connection.getresponse()
    response.read()
    assert response.status == 202, response.status
    time.sleep(gap)
PY
  wait_idle
}
submit_quietly 50
read -r sum0 count0 <<< "$(stage_sums)"
submit_quietly 200
read -r sum1 count1 <<< "$(stage_sums)"
per_job=$(python3 -c "print(f'{1000 * ($sum1 - $sum0) / ($count1 - $count0):.3f}')")

cat > "$script" <<LUA
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
local f = io.open("$body", "rb"); wrk.body = f:read("*a"); f:close()
LUA
start=$(date +%s.%N)
wrk -t2 -c8 -d"${seconds}s" -s "$script" "$url/v1/jobs" > /dev/null
submitted=$(date +%s.%N)
# The queue is first in, first out: a job submitted after wrk's finishes last (give or take the one
# the other worker runs), and its own finished_at ends the run, whenever the poller sees it.
last=$(curl -s -H 'Content-Type: application/json' --data-binary @"$body" "$url/v1/jobs" | job_id)
wait_idle
finished=$(finished_at "$last")
done_jobs=$(curl -s "$url/metrics" | awk '/^flatcut_stage_seconds_count\{stage="load"\}/ { print $2 }')
python3 - "$start" "$submitted" "$finished" "$per_job" "$workers" "$done_jobs" <<'PY'
import sys
start, submitted, finished, per_job, workers, done = map(float, sys.argv[1:])
jobs = done - 250
rate = jobs / (finished - start)
ceiling = workers * 1000 / per_job
print(f"core time per job {per_job:.2f} ms; {jobs:.0f} jobs submitted in {submitted - start:.2f} s, all done in {finished - start:.2f} s")
print(f"jobs per second {rate:.0f}, ceiling workers x 1000 / core ms {ceiling:.0f}: {100 * rate / ceiling:.0f} %")
PY

# Status latency while both workers run: 32 cow jobs (0.4-0.5 s each, so that they outlast wrk's 4 s
# on two workers), one job's status polled.
for _ in $(seq 32); do curl -s -o /dev/null -H 'Content-Type: model/obj' --data-binary @tests/data/cow.obj "$url/v1/jobs"; done
id=$(curl -s -H 'Content-Type: application/json' --data-binary @"$body" "$url/v1/jobs" | job_id)
sleep 0.3
echo "busy workers during the status run: $(metric flatcut_workers_busy)"
wrk -t1 -c2 -d4s --latency "$url/v1/jobs/$id" | grep -E "Requests/sec|50%|99%"
echo "busy workers after it: $(metric flatcut_workers_busy)"
wait_idle
# The machine's own floor for that figure: /healthz while two busy loops at the workers' nice 10 hold
# both cores in their place.
for _ in $(seq "$workers"); do nice -n 10 sh -c 'while :; do :; done' & loops+=($!); done
echo "the floor, /healthz beside $workers busy loops at nice 10:"
wrk -t1 -c2 -d4s --latency "$url/healthz" | grep -E "Requests/sec|50%|99%"
kill "${loops[@]}"
loops=()

# Memory over many jobs once their results expire (TTL 2 s).
rss() { awk '/VmRSS/ { print $2 }' "/proc/$server/status"; }
sleep 3; curl -s -o /dev/null "$url/healthz"
before=$(rss)
for r in $(seq "$rounds"); do
  wrk -t2 -c8 -d"${seconds}s" -s "$script" "$url/v1/jobs" > /dev/null
  peak=$(metric flatcut_queue_depth)  # the queue is longest as wrk stops
  wait_idle
  sleep 2.5
  curl -s -H 'Content-Type: application/json' --data-binary @"$body" "$url/v1/jobs" > /dev/null  # a worker pass expires the old ones
  wait_idle
  echo "round $r: $peak jobs queued at the peak; RSS $(rss) KiB, jobs kept $(curl -s "$url/metrics" | awk '/^flatcut_jobs/ { s += $2 } END { print s }')"
done
echo "RSS before $before KiB, after $(rss) KiB"
