#!/usr/bin/env bash
# Installs the system packages (if missing) and builds heartcal.
# Usage: scripts/build.sh [--sanitize [io]]
#   build/ (Release), or with --sanitize build-sanitize/ (ASan+UBSan); "io": only what the io
#   tests need (heart_io, test_io, the fuzz harnesses' replays), a few minutes instead of the
#   whole library.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
type=Release dir="$root/build"
if [ "${1:-}" = "--sanitize" ]; then type=Sanitize dir="$root/build-sanitize"; fi
targets=()
if [ "${2:-}" = "io" ]; then
  targets=(--target test_io)
  for h in csv parameters vtu vtp vtk_legacy pvd metaimage nifti gmsh; do targets+=("replay_$h"); done
fi
"$root/scripts/install-deps.sh"
cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE="$type" >/dev/null
cmake --build "$dir" -j "$(nproc)" "${targets[@]}" -- --no-print-directory >/dev/null
echo "build.sh: built $type${2:+ ($2)} in $dir" >&2
