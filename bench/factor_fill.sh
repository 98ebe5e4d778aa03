#!/usr/bin/env bash
# Benchmark: the Cholesky factor's nonzeros and flops of plain P1, heartcal's nodal-pressure
# solid and a mixed u-p element, on the phantom meshed at about 20k, 40k and 80k tetrahedra
# (or the targets given): what a formulation without the 2-ring coupling would save in each
# factorisation. FACTOR_TIME=1 also times one numeric factorisation of the nodal-pressure
# tangent against the mixed element's saddle-point matrix (UMFPACK LU, CHOLMOD LDL', heartcal's
# LDL' in double and in single precision).
# Usage: [FACTOR_TIME=1] bench/factor_fill.sh [TARGET...]   (build first)
source "$(dirname "$0")/common.sh"
fill() { "$root/build/bench/factor_fill" "$work/mesh.vtu" ${FACTOR_TIME:+--time}; }
for_phantom_meshes fill "$@"
