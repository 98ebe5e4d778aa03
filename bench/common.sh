# Sourced by the bench scripts: strict mode, the checkout ($root) and its tools ($bin), a
# scratch directory ($work) removed on exit.
set -euo pipefail
# As Makefile.pipeline runs the tools: OpenBLAS's idle threads sleep at once (docs/beat_time.md).
export OPENBLAS_THREAD_TIMEOUT=${OPENBLAS_THREAD_TIMEOUT:-4}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin="$root/build/tools"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# for_phantom_meshes [--fibres] STEP TARGET...: the phantom meshed at about each target's
# tetrahedra (20k, 40k and 80k if none) into $work/mesh.vtu, surfaces.vtp and rings.vtp (and
# with --fibres, fibred.vtu), then the command STEP (a function or program, given the target).
for_phantom_meshes() {
  local fibres=0
  [ "${1:-}" = --fibres ] && fibres=1 && shift
  local step=$1
  shift
  local targets=("$@")
  [ ${#targets[@]} -eq 0 ] && targets=(20000 40000 80000)
  [ -f "$work/phantom.mha" ] || "$bin/heart-phantom" -q -o "$work/phantom.mha"
  local target
  for target in "${targets[@]}"; do
    "$bin/heart-mesh" -q "$work/phantom.mha" --target-cells "$target" -o "$work/mesh.vtu" \
      --surfaces "$work/surfaces.vtp" --rings "$work/rings.vtp"
    [ $fibres -eq 0 ] ||
      "$bin/heart-fibres" -q "$work/mesh.vtu" --surfaces "$work/surfaces.vtp" -o "$work/fibred.vtu"
    "$step" "$target"
  done
}
