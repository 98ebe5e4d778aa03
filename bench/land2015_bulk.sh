#!/usr/bin/env bash
# Study: how Land et al. 2015 problem 2's apex depends on the bulk modulus K at one mesh
# resolution (default 3, 31,860 tetrahedra), at 2.8 kPa (the benchmark's first reference
# point, 14 load steps), the element share of the volumetric energy held (bulk_problem.sh).
# A locking-free solid converges to the incompressible answer like 1/K; a locking one keeps
# stiffening with K. Usage: [WALL_LAYERS=L] bench/land2015_bulk.sh [RESOLUTION [K_MPa...]]
# (build first); WALL_LAYERS sets the transmural layers apart from the surface resolution.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/bench/bulk_problem.sh"  # also sets bin and work
n=${1:-3}
shift || true
moduli=("$@")
[ ${#moduli[@]} -eq 0 ] && moduli=(0.3 1 3 10 30)
layers=${WALL_LAYERS:-$n}
"$bin/heart-phantom" -q --land-ellipsoid --resolution "$n" --wall-layers "$layers" -o "$work/e.vtu" \
  --surfaces "$work/s.vtp"
printf '%-4s %6s %8s %10s %12s %12s %8s\n' N layers K_MPa fraction endo_z_mm epi_z_mm wall_s
for K in "${moduli[@]}"; do
  fraction=$(bulk_problem "$work/p.yaml" "$K" "{steps: 14, cavity_pressure: 2.8 kPa}" \
    "probes:" "  endo_apex: [0, 0, -17]" "  epi_apex: [0, 0, -20]")
  if /usr/bin/time -f "%e" -o "$work/time" "$bin/heart-simulate" -q --static "$work/p.yaml" \
    --mesh "$work/e.vtu" --surfaces "$work/s.vtp" -o "$work/p.csv" 2> "$work/err"; then
    z() { awk -F, -v k="$1" 'NR==1{for(i=1;i<=NF;i++)if($i==k)c=i} END{print v} {v=$c}' "$work/p.csv"; }
    printf '%-4s %6s %8s %10s %12.4f %12.4f %8s\n' "$n" "$layers" "$K" "$fraction" "$(z endo_apex_z_mm)" \
      "$(z epi_apex_z_mm)" "$(cat "$work/time")"
  else
    printf '%-4s %6s %8s %10s %12s %12s %8s\n' "$n" "$layers" "$K" "$fraction" failed failed "-"
  fi
done
