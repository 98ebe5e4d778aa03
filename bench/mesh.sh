#!/usr/bin/env bash
# Benchmark: heart-mesh on the phantom at about 80k tetrahedra (and 20k). Prints wall time,
# peak memory and the mesh figures. Usage: bench/mesh.sh [TARGET...]   (build first)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin="$root/build/tools"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin/heart-phantom" -q -o "$work/phantom.mha" --volumes "$work/exact.csv"
echo "phantom exact volumes: $(tail -1 "$work/exact.csv") (LV_cavity_mL,RV_cavity_mL,myocardium_mL)"
for target in "${@:-20000 80000}"; do
  for t in $target; do
    /usr/bin/time -f "%e %M" -o "$work/time" "$bin/heart-mesh" -q "$work/phantom.mha" \
      -o "$work/mesh.vtu" --surfaces "$work/surfaces.vtp" --target-cells "$t" --quality "$work/q.csv"
    read -r secs kb < "$work/time"
    q() { awk -F, -v k="$1" '$1==k{print $2}' "$work/q.csv"; }
    printf 'target %6d: %6d tets in %5.1f s, peak %4d MB; min dihedral %.1f deg; LV %.1f mL, RV %.1f mL\n' \
      "$t" "$(q tetrahedra)" "$secs" $((kb / 1024)) "$(q min_dihedral_deg)" \
      "$(q LV_cavity_mesh_mL)" "$(q RV_cavity_mesh_mL)"
  done
done
