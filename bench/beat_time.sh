#!/usr/bin/env bash
# Benchmark: the beat's time schemes on the phantom meshed at about 20k, 40k and 80k
# tetrahedra (or the targets given). Per mesh: backward Euler at 4 steps per frame (the old
# default scheme), BDF2 at the defaults (6 steps per frame), with OLD_BIN=DIR also
# DIR/heart-simulate (a build of another commit, at this build's default parameters less its
# time-scheme keys), and a time-converged reference (BDF2 at 16 steps per frame). Prints wall
# time, peak memory, steps, Newton iterations, factorisations, CG iterations, assembly and
# solve seconds, and the largest error against the reference of the observations the
# calibration uses: V_min, q_max, q_min, EDV, ESV, EF (both ventricles, at 30 frames, as
# heart-observe --resample-frames computes them) and the peak pressures.
# Usage: bench/beat_time.sh [TARGET...]   (build first)
source "$(dirname "$0")/common.sh"
printf 'region,t_ms\nlv,0\nrv,0\n' > "$work/onsets.csv"
printf 'beat: {order: 1, steps_per_frame: 4}\n' > "$work/be.yaml"
printf 'beat: {order: 2}\n' > "$work/bdf2.yaml"
printf 'beat: {order: 2, steps_per_frame: 16}\n' > "$work/reference.yaml"
"$bin/heart-simulate" --print-defaults "$work/defaults.yaml"
grep -vE '^  (order|steps_per_frame|step_tolerance|max_steps_per_frame):' "$work/defaults.yaml" > "$work/old.yaml"
printf '%6s %-10s %7s %7s %5s %6s %6s %6s %7s %7s %9s\n' tets scheme wall_s peak_MB steps newton \
  factor cg assem_s solve_s max_err_%
# observe NAME: the observations and peak pressures of $work/NAME.csv, one value per line.
observe() {
  "$bin/heart-observe" -q "$work/$1.csv" --period 0.93 --resample-frames 30 -o "$work/$1.obs"
  awk -F, 'NR == 2 { for (i = 1; i <= NF; ++i) print $i }' "$work/$1.obs"
  awk -F, '$1 ~ /^peak_P_/ { print $2 }' "$work/$1.sum"
}
run() {  # run NAME BINARY [PARAMS]
  local name=$1 exe=$2
  shift 2
  /usr/bin/time -f "%e %M" -o "$work/time" "$exe" -q --mesh "$work/activated.vtu" \
    --surfaces "$work/surfaces.vtp" "$@" -o "$work/$name.csv" --summary "$work/$name.sum"
}
beats() {
  "$bin/heart-activate" -q "$work/fibred.vtu" --onsets "$work/onsets.csv" \
    --surfaces "$work/surfaces.vtp" --anisotropy 0.3 --period 0.93 -o "$work/activated.vtu"
  run reference "$bin/heart-simulate" --params "$work/reference.yaml"
  cp "$work/time" "$work/reference.time"
  observe reference > "$work/reference.values"
  local rows=(be bdf2 reference)
  [ -n "${OLD_BIN:-}" ] && rows=(old "${rows[@]}")
  local name
  for name in "${rows[@]}"; do
    case $name in
      old) run old "$OLD_BIN/heart-simulate" --params "$work/old.yaml" ;;
      reference) cp "$work/reference.time" "$work/time" ;;
      *) run "$name" "$bin/heart-simulate" --params "$work/$name.yaml" ;;
    esac
    read -r wall kb < "$work/time"
    g() { awk -F, -v k="$1" '$1==k{print $2}' "$work/$name.sum"; }
    local err
    err=$(observe "$name" | paste - "$work/reference.values" |
      awk '{ e = ($2 != 0) ? 100 * ($1 - $2) / $2 : 0; if (e < 0) e = -e; if (e > m) m = e }
           END { printf "%.3f", m }')
    printf '%6d %-10s %7.1f %7d %5d %6d %6d %6d %7.1f %7.1f %9s\n' "$(g tetrahedra)" "$name" \
      "$wall" $((kb / 1024)) "$(g steps)" "$(g step_newton_iterations)" "$(g factorisations)" \
      "$(g cg_iterations)" "$(g assembly_s)" "$(g linear_solve_s)" "$err"
  done
}
for_phantom_meshes --fibres beats "$@"
