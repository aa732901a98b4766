#!/usr/bin/env bash
# Every test flatcut has: the GoogleTest suites in a Release build and again under ASan + UBSan, the
# command-line tool built alone with the service's packages out of reach, then each libFuzzer target
# (the readers, format detection, the request parsers, base64, the job store's scan, the HTTP framing) for
# FLATCUT_FUZZ_SECONDS (default 20) each. Exits non-zero on any failure. Expects the
# packages of scripts/install-deps.sh.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== Release build and tests"
cmake --preset release
cmake --build --preset release
ctest --preset release -j2

echo "== ASan + UBSan build and tests"
cmake --preset asan
cmake --build --preset asan
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS=suppressions="$PWD/tests/sanitizer/lsan.supp" ctest --preset asan -j2

echo "== The command-line tool alone (no cpprestsdk, Protobuf, OpenSSL or zlib; Boost only as CGAL's headers)"
cmake --preset cli
cmake --build --preset cli
ctest --preset cli

echo "== Fuzzing"
bash tests/fuzz/run.sh "${FLATCUT_FUZZ_SECONDS:-20}"
