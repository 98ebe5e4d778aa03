#!/usr/bin/env bash
# Benchmark: the unloaded reference (heart-unload). Part 1, the Land et al. 2015 ellipsoid
# (problem 2, inflated to 10 kPa with a fixed base) at resolutions LAND (default "1 2 3"):
# inflate, unload the inflated mesh, and the unloading's iterations, wall time, peak memory and
# final distance (the twice-inflated mesh against the first). Part 2, the phantom at the
# targets given (default 20000 80000): heart-unload at the default end-diastolic pressures
# against one default beat from the image (wall time, peak memory), and that beat's EDV
# against the beat from the unloaded reference (heart-simulate --reference).
# Usage: [LAND="1 2"] bench/unload.sh [TARGET...]   (build first)
source "$(dirname "$0")/common.sh"
problem="$root/samples/verification/land2015_p2.yaml"
g() { awk -F, -v k="$1" '$1==k{print $2}' "$2"; }
printf '%-4s %7s %6s %8s %8s %12s\n' N tets iters wall_s peak_MB distance_mm
for n in ${LAND:-1 2 3}; do
  "$bin/heart-phantom" -q --land-ellipsoid --resolution "$n" -o "$work/e.vtu" --surfaces "$work/s.vtp"
  "$bin/heart-simulate" -q --static "$problem" --mesh "$work/e.vtu" --surfaces "$work/s.vtp" \
    -o "$work/p2.csv" --deformed "$work/inflated.vtu"
  /usr/bin/time -f "%e %M" -o "$work/time" "$bin/heart-unload" -q --static "$problem" \
    --mesh "$work/inflated.vtu" --displaced --surfaces "$work/s.vtp" -o "$work/u.vtu" \
    --summary "$work/u.csv"
  read -r wall kb < "$work/time"
  printf '%-4s %7d %6d %8.1f %8d %12.2e\n' "$n" "$(g tetrahedra "$work/u.csv")" \
    "$(g unload_iterations "$work/u.csv")" "$wall" $((kb / 1024)) "$(g unload_distance_mm "$work/u.csv")"
done
printf 'region,t_ms\nlv,0\nrv,0\n' > "$work/onsets.csv"
printf '\n%6s %6s %9s %9s %8s %8s %9s %9s %9s %9s\n' tets iters unload_s unload_MB beat_s beat_MB \
  V_LV_mL EDV_mesh EDV_unl EF_mesh/unl
phantom() {
  "$bin/heart-activate" -q "$work/fibred.vtu" --onsets "$work/onsets.csv" \
    --surfaces "$work/surfaces.vtp" --anisotropy 0.3 --period 0.93 -o "$work/activated.vtu"
  /usr/bin/time -f "%e %M" -o "$work/time_u" "$bin/heart-unload" -q --mesh "$work/activated.vtu" \
    --surfaces "$work/surfaces.vtp" -o "$work/unloaded.vtu" --summary "$work/u.csv"
  /usr/bin/time -f "%e %M" -o "$work/time_b" "$bin/heart-simulate" -q --mesh "$work/activated.vtu" \
    --surfaces "$work/surfaces.vtp" -o "$work/c0.csv" --summary "$work/b0.csv"
  "$bin/heart-simulate" -q --mesh "$work/activated.vtu" --surfaces "$work/surfaces.vtp" \
    --reference "$work/unloaded.vtu" -o "$work/c1.csv" --summary "$work/b1.csv"
  read -r wu ku < "$work/time_u"
  read -r wb kb < "$work/time_b"
  printf '%6d %6d %9.1f %9d %8.1f %8d %9.2f %9.2f %9.2f %4.1f/%4.1f\n' "$(g tetrahedra "$work/u.csv")" \
    "$(g unload_iterations "$work/u.csv")" "$wu" $((ku / 1024)) "$wb" $((kb / 1024)) \
    "$(g unload_image_V_LV_mL "$work/u.csv")" "$(g EDV_LV_mL "$work/b0.csv")" \
    "$(g EDV_LV_mL "$work/b1.csv")" "$(awk "BEGIN{print 100*$(g EF_LV "$work/b0.csv")}")" \
    "$(awk "BEGIN{print 100*$(g EF_LV "$work/b1.csv")}")"
}
[ $# -eq 0 ] && set -- 20000 80000
for_phantom_meshes --fibres phantom "$@"
