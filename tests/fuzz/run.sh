#!/usr/bin/env bash
# Builds the libFuzzer targets (clang-14, ASan + UBSan) in build-fuzz/ and runs each reader's fuzzer for
# SECONDS (default 60) from the seed corpus in tests/fuzz/corpus. Fails on any crash, leak, timeout or
# allocation over the RSS limit. New inputs go to a scratch copy; the checked-in corpus is not changed.
set -euo pipefail
seconds=${1:-60}
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target fuzz_obj_reader fuzz_off_reader fuzz_ply_reader fuzz_stl_reader
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
for format in obj off ply stl; do
  mkdir -p "$scratch/$format"
  cp tests/fuzz/corpus/$format/* "$scratch/$format/"
  echo "fuzzing the $format reader for ${seconds}s"
  (cd "$scratch" && "$root/build-fuzz/bin/fuzz_${format}_reader" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 "$scratch/$format" 2>&1 | tail -n 12)
  # libFuzzer exits non-zero on any finding; pipefail carries that out of the subshell.
done
echo "fuzzing done: 4 readers, ${seconds}s each, no crash, leak or hang"
