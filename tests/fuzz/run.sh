#!/usr/bin/env bash
# Builds the libFuzzer targets (clang-14, ASan + UBSan) in build-fuzz/ and, for each: replays its kept
# regression inputs (tests/fuzz/regressions/TARGET, each once a crash), then fuzzes it for SECONDS
# (default 30) from the corpus in tests/fuzz/corpus/TARGET with the dictionary in tests/fuzz/dictionaries.
# Fails on any crash, leak, timeout or allocation over the RSS limit, and prints where the crashing input
# was kept (build-fuzz/crashes/TARGET/) and its base64, so that it outlives the machine.
#
# With --grow, the new inputs that add coverage are merged into tests/fuzz/corpus (to commit); CI runs
# without it, on a scratch copy. scripts/fuzz-long.sh is the long run.
set -euo pipefail
seconds=30
grow=false
for arg in "$@"; do
  case "$arg" in
    --grow) grow=true ;;
    *) seconds=$arg ;;
  esac
done
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
targets=(obj off ply stl mesh_format job_request base64 job_store http_framing)
binary() { case "$1" in obj | off | ply | stl) echo "fuzz_$1_reader" ;; *) echo "fuzz_$1" ;; esac; }
binaries=()
for target in "${targets[@]}"; do binaries+=("$(binary "$target")"); done
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target "${binaries[@]}"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
for target in "${targets[@]}"; do
  program="$root/build-fuzz/bin/$(binary "$target")"
  crashes="$root/build-fuzz/crashes/$target/"
  mkdir -p "$scratch/$target" "$crashes"
  cp tests/fuzz/corpus/"$target"/* "$scratch/$target/"
  options=(-timeout=10 -rss_limit_mb=2048 -max_len=65536 -artifact_prefix="$crashes"
           -dict="$root/tests/fuzz/dictionaries/$target.dict")
  if compgen -G "tests/fuzz/regressions/$target/*" >/dev/null; then
    echo "replaying the $target regressions"
    if ! "$program" "${options[@]}" tests/fuzz/regressions/"$target"/* 2>&1 | tail -n 12; then
      echo "a kept regression input of $target fails again"
      exit 1
    fi
  fi
  echo "fuzzing $target for ${seconds}s"
  log="$scratch/$target.log"
  if ! (cd "$scratch" && "$program" "${options[@]}" -max_total_time="$seconds" -print_final_stats=1 "$scratch/$target" \
        >"$log" 2>&1); then
    tail -n 12 "$log"
    echo "what failed (the harness's message and the sanitizer's first lines):"
    grep -E -m 6 -A 3 '^fuzz_|ERROR|runtime error|timeout' "$log" || true
    for input in "$crashes"*; do echo "kept $input; base64: $(base64 -w0 "$input")"; done
    exit 1
  fi
  tail -n 12 "$log"
  if $grow; then
    "$program" -merge=1 "${options[@]}" tests/fuzz/corpus/"$target" "$scratch/$target" 2>&1 | tail -n 1
  fi
done
echo "fuzzing done: ${#targets[@]} targets, ${seconds}s each, no crash, leak or hang"
