#!/usr/bin/env bash
# Sets up and runs the whole test suite (CTest). --sanitize: the ASan+UBSan build instead.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh" "$@"
dir="$root/build"
[ "${1:-}" = "--sanitize" ] && dir="$root/build-sanitize"
cd "$dir"
ctest -j "$(nproc)" --output-on-failure
