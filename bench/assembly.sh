#!/usr/bin/env bash
# Benchmark: one evaluation of the nodal-pressure solid (forces alone, and forces with the
# tangent) on the phantom meshed at about 20k, 40k and 80k tetrahedra (or the targets given),
# fibred as the pipeline does; the fastest of ten (ASSEMBLY_REPEATS=), in milliseconds.
# Usage: bench/assembly.sh [TARGET...]   (build first)
source "$(dirname "$0")/common.sh"
time_assembly() { "$root/build/bench/assembly" "$work/fibred.vtu"; }
for_phantom_meshes --fibres time_assembly "$@"
