#!/usr/bin/env bash
# Installs the system packages (if missing) and builds heartcal.
# Usage: scripts/build.sh [--sanitize]   (build/ or, with --sanitize, build-sanitize/)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
type=Release dir="$root/build"
if [ "${1:-}" = "--sanitize" ]; then type=Sanitize dir="$root/build-sanitize"; fi
"$root/scripts/install-deps.sh"
cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE="$type" >/dev/null
cmake --build "$dir" -j "$(nproc)" -- --no-print-directory >/dev/null
echo "build.sh: built $type in $dir" >&2
