#!/usr/bin/env bash
# The long fuzzing run, outside CI: every libFuzzer target for RUNS executions (default 10^7), growing
# the corpus in tests/fuzz/corpus with what adds coverage (commit it), crashing inputs kept in
# build-fuzz/crashes/TARGET/ (move each into tests/fuzz/regressions/TARGET with its fix). Prints each
# target's executions, speed, coverage and findings for docs/testing.md. FLATCUT_FUZZ_TARGETS picks
# some of the targets.
set -euo pipefail
runs=${1:-10000000}
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
bash tests/fuzz/run.sh 1 >/dev/null  # replays the regressions
for target in ${FLATCUT_FUZZ_TARGETS:-obj off ply stl mesh_format job_request base64 job_store http_framing}; do
  case "$target" in obj | off | ply | stl) program="build-fuzz/bin/fuzz_${target}_reader" ;; *) program="build-fuzz/bin/fuzz_$target" ;; esac
  scratch=$(mktemp -d)
  cp tests/fuzz/corpus/"$target"/* "$scratch/"
  mkdir -p "build-fuzz/crashes/$target"
  options=(-timeout=10 -rss_limit_mb=2048 -max_len=65536 -artifact_prefix="build-fuzz/crashes/$target/"
           -dict="tests/fuzz/dictionaries/$target.dict")
  start=$(date +%s)
  status=0
  "$program" "${options[@]}" -runs="$runs" -print_final_stats=1 "$scratch" > "build-fuzz/$target-long.log" 2>&1 || status=$?
  seconds=$(($(date +%s) - start))
  executed=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "build-fuzz/$target-long.log" | grep -o '[0-9]*$' || echo "?")
  coverage=$(grep -o 'cov: [0-9]*' "build-fuzz/$target-long.log" | tail -n 1 | grep -o '[0-9]*' || echo "?")
  "$program" -merge=1 "${options[@]}" tests/fuzz/corpus/"$target" "$scratch" > /dev/null 2>&1
  rm -rf "$scratch"
  echo "$target: $executed executions in ${seconds}s, coverage $coverage, exit $status, corpus $(ls tests/fuzz/corpus/"$target" | wc -l) files"
done
