#!/usr/bin/env bash
# Study: does the nodal-pressure tetrahedron lock on the beat's own (CGAL, unstructured) mesh?
# The biventricular phantom meshed at CELLS tetrahedra (default 20,000, the sample's), its LV
# inflated statically to 2 kPa with the base fixed, isotropic Guccione C = 10 kPa (problem 2's
# material), for each bulk modulus K (MPa; default 1 3 10 30), the element share of the
# volumetric energy held (bulk_problem.sh). Prints the wall time per K, then how much the
# displacement field changes from one K to the next: a locking-free solid changes like 1/K (by
# a third from one factor of 3 to the next), a locking one does not settle.
# Usage: bench/phantom_bulk.sh [CELLS [K_MPa...]]   (build first; the comparison needs
# python3-numpy)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/bench/bulk_problem.sh"  # also sets bin and work
cells=${1:-20000}
shift || true
moduli=("$@")
[ ${#moduli[@]} -eq 0 ] && moduli=(1 3 10 30)
"$bin/heart-phantom" -q -o "$work/labels.mha"
"$bin/heart-mesh" -q "$work/labels.mha" --target-cells "$cells" -o "$work/mesh.vtu" \
  --surfaces "$work/surfaces.vtp"
deformed=()
for K in "${moduli[@]}"; do
  bulk_problem "$work/p.yaml" "$K" "{steps: 10, cavity_pressure: 2 kPa}" > /dev/null
  /usr/bin/time -f "%e" -o "$work/time" "$bin/heart-simulate" -q --static "$work/p.yaml" \
    --mesh "$work/mesh.vtu" --surfaces "$work/surfaces.vtp" -o "$work/p.csv" \
    --deformed "$work/K$K.vtu"
  echo "K = $K MPa: $(cat "$work/time") s"
  deformed+=("$work/K$K.vtu")
done
(cd "$work" && "$root/verification/compare_displacements.py" "${deformed[@]##*/}")
