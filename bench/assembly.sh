#!/usr/bin/env bash
# Benchmark: one evaluation of the nodal-pressure solid (forces alone, and forces with the
# tangent) on the phantom meshed at about 20k, 40k and 80k tetrahedra (or the targets given),
# fibred as the pipeline does; the fastest of ten (ASSEMBLY_REPEATS=), in milliseconds.
# Usage: bench/assembly.sh [TARGET...]   (build first)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin="$root/build/tools"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin/heart-phantom" -q -o "$work/phantom.mha"
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(20000 40000 80000)
for target in "${targets[@]}"; do
  "$bin/heart-mesh" -q "$work/phantom.mha" --target-cells "$target" -o "$work/mesh.vtu" \
    --surfaces "$work/surfaces.vtp"
  "$bin/heart-fibres" -q "$work/mesh.vtu" --surfaces "$work/surfaces.vtp" -o "$work/fibred.vtu"
  "$root/build/bench/assembly" "$work/fibred.vtu"
done
