#!/usr/bin/env bash
# Sets up and runs the test suite (CTest).
# Usage: scripts/test.sh [--sanitize [io]]
#   the Release build and every test; --sanitize: the ASan+UBSan build instead; --sanitize io:
#   that build of the readers alone and the tests labelled io (their unit tests and the fuzz
#   harnesses' replays of the seeds and of every crash found), as CI runs it.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh" "$@"
dir="$root/build"
[ "${1:-}" = "--sanitize" ] && dir="$root/build-sanitize"
label=()
[ "${2:-}" = "io" ] && label=(-L io)
cd "$dir"
# On a fresh build, the tests' costs from a run of ours, so that CTest starts the long ones
# (the synthetic patient's make all, 4 minutes) first instead of last.
mkdir -p Testing/Temporary
[ -f Testing/Temporary/CTestCostData.txt ] || cp "$root/tests/ctest_costs.txt" Testing/Temporary/CTestCostData.txt
# A sanitizer's report fails the test: halt_on_error is UBSan's default here
# (-fno-sanitize-recover) and ASan's.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
# OpenBLAS's idle threads sleep at once instead of spinning on the cores the tests use
# (read when OpenBLAS loads; README, Benchmarks).
export OPENBLAS_THREAD_TIMEOUT=${OPENBLAS_THREAD_TIMEOUT:-4}
ctest -j "$(nproc)" --output-on-failure "${label[@]}"
