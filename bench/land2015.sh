#!/usr/bin/env bash
# Benchmark: Land et al. 2015 problem 2 (passive inflation to 10 kPa, the benchmark input's 12
# load steps) with heart-simulate --static at ellipsoid resolutions N (default 1 2 3 4: 1,140,
# 9,360, 31,860 and 75,840 tetrahedra). ELEMENT=quadratic runs the quadratic-cell input
# (land2015_p2_quadratic.yaml) instead of the linear one. Prints per run: wall time and peak
# memory (/usr/bin/time), Newton iterations, factorisations, CG iterations on reused factors,
# time in assembly, in linear solves and, of that, in numeric factorisations, the factor's
# nonzeros, the endocardial apex z; and, for the fill, the factor of the plain-P1 pattern.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin="$root/build/tools"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
levels=("$@")
[ ${#levels[@]} -eq 0 ] && levels=(1 2 3 4)
problem="$root/samples/verification/land2015_p2.yaml"
[ "${ELEMENT:-linear}" = quadratic ] && problem="$root/samples/verification/land2015_p2_quadratic.yaml"
# The plain-P1 factor size, from one tiny load step (its analysis is all that is needed).
cat > "$work/plain1.yaml" <<'YAML'
material: {law: guccione, C: 10 kPa, bf: 1, bt: 1, bfs: 1}
volume: {treatment: element, K: 10 MPa}
fixed: [4]
cavity: 1
stages:
  - {steps: 1, cavity_pressure: 0.01 kPa}
YAML
printf '%-4s %8s %8s %9s %9s %6s %6s %6s %8s %8s %8s %10s %10s %10s\n' N tets dofs wall_s peak_MB \
  newton factor cg_it assem_s solve_s fact_s L_nnz L_nnz_P1 endo_z_mm
for n in "${levels[@]}"; do
  "$bin/heart-phantom" -q --land-ellipsoid --resolution "$n" -o "$work/e.vtu" --surfaces "$work/s.vtp"
  /usr/bin/time -f "%e %M" -o "$work/time" "$bin/heart-simulate" -q --static "$problem" \
    --mesh "$work/e.vtu" --surfaces "$work/s.vtp" -o "$work/p2.csv" --summary "$work/sum.csv"
  "$bin/heart-simulate" -q --static "$work/plain1.yaml" --mesh "$work/e.vtu" --surfaces "$work/s.vtp" \
    -o "$work/plain.csv" --summary "$work/plain_sum.csv"
  get() { awk -F, -v k="$1" '$1==k{print $2}' "$2"; }
  read -r wall peak < "$work/time"
  endo=$(awk -F, 'NR==1{for(i=1;i<=NF;i++)if($i=="endo_apex_z_mm")c=i} END{print v} {v=$c}' "$work/p2.csv")
  printf '%-4s %8s %8s %9s %9.0f %6s %6s %6s %8.2f %8.2f %8.2f %10.3g %10.3g %10.4f\n' "$n" \
    "$(get tetrahedra "$work/sum.csv")" "$(get free_dofs "$work/sum.csv")" "$wall" "$((peak / 1024))" \
    "$(get newton_iterations "$work/sum.csv")" "$(get factorisations "$work/sum.csv")" \
    "$(get cg_iterations "$work/sum.csv")" \
    "$(get assembly_s "$work/sum.csv")" "$(get linear_solve_s "$work/sum.csv")" \
    "$(get factorisation_s "$work/sum.csv")" \
    "$(get factor_nonzeros "$work/sum.csv")" "$(get factor_nonzeros "$work/plain_sum.csv")" "$endo"
done
