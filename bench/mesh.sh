#!/usr/bin/env bash
# Benchmark: heart-mesh on the phantom (1 mm voxels) and on the segmentation-like phantom
# (open base, touching mitral and aortic openings, 2.5 mm RV wall, 1.5 mm voxels) and its
# short-axis stack (1.5 x 1.5 x 8 mm, slices shifted by up to 2 mm), at each target. Prints wall time, peak memory and the mesh figures against the exact volumes.
# Usage: bench/mesh.sh [TARGET...]   (default 10000 20000 40000 80000; build first)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin="$root/build/tools"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin/heart-phantom" -q -o "$work/phantom.mha" --volumes "$work/phantom.csv"
"$bin/heart-phantom" -q -o "$work/segmentation.mha" --segmentation --voxel 1.5 \
  --volumes "$work/segmentation.csv"
"$bin/heart-phantom" -q -o "$work/stack.mha" --segmentation --voxel 1.5,1.5,8 --slice-shift 2 \
  --volumes "$work/stack.csv"
targets=("${@:-10000 20000 40000 80000}")
for image in phantom segmentation stack; do
  IFS=, read -r lv rv _ < <(tail -1 "$work/$image.csv")
  printf '%s: exact LV %.1f mL, RV %.1f mL\n' "$image" "$lv" "$rv"
  for t in ${targets[*]}; do
    /usr/bin/time -f "%e %M" -o "$work/time" "$bin/heart-mesh" -q "$work/$image.mha" \
      -o "$work/mesh.vtu" --surfaces "$work/surfaces.vtp" --target-cells "$t" --quality "$work/q.csv"
    read -r secs kb < "$work/time"
    q() { awk -F, -v k="$1" '$1==k{print $2}' "$work/q.csv"; }
    printf '  target %6d: %6d tets in %5.1f s, peak %4d MB; min dihedral %.1f deg; LV %+.1f%%, RV %+.1f%%; perforations %d; repairs %d; held by thin walls %d\n' \
      "$t" "$(q tetrahedra)" "$secs" $((kb / 1024)) "$(q min_dihedral_deg)" \
      "$(awk -v m="$(q LV_cavity_mesh_mL)" -v e="$lv" 'BEGIN{print 100*(m/e-1)}')" \
      "$(awk -v m="$(q RV_cavity_mesh_mL)" -v e="$rv" 'BEGIN{print 100*(m/e-1)}')" \
      "$(( $(q LV_perforations) + $(q RV_perforations) ))" "$(q wall_repairs)" \
      "$(q target_held_by_thin_walls)"
  done
done
