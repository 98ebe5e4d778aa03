#!/usr/bin/env bash
# Benchmark: one default beat (0.93 s, 180 BDF2 steps of 5.17 ms) of heart-simulate on the phantom
# meshed at about 20k, 40k and 80k tetrahedra (or the targets given), with fibres and
# activation from both endocardia as the pipeline makes them. Prints per mesh: wall time and
# peak memory (/usr/bin/time), Newton iterations per step, factorisations, CG iterations on
# reused factors, the largest final residual, time in assembly and in linear solves, and the
# beat's physiology (EF, peak pressures, stroke volumes, LV power) and its energy imbalance (in %
# of the active work: the time scheme's own dissipation), so that its convergence
# under refinement shows. Usage: bench/beat.sh [TARGET...]   (build first)
source "$(dirname "$0")/common.sh"
printf 'region,t_ms\nlv,0\nrv,0\n' > "$work/onsets.csv"
printf '%6s %7s %7s %6s %6s %6s %9s %7s %7s | %6s %6s %7s %7s %7s %7s %6s %5s\n' tets wall_s peak_MB \
  newton factor cg max_res_N assem_s solve_s EF_LV EF_RV P_LV_kPa P_RV_kPa SV_LV SV_RV W_LV imb_%
beat() {
  "$bin/heart-activate" -q "$work/fibred.vtu" --onsets "$work/onsets.csv" \
    --surfaces "$work/surfaces.vtp" --anisotropy 0.3 --period 0.93 -o "$work/activated.vtu"
  /usr/bin/time -f "%e %M" -o "$work/time" "$bin/heart-simulate" -q --mesh "$work/activated.vtu" \
    --surfaces "$work/surfaces.vtp" -o "$work/curves.csv" --summary "$work/beat.csv"
  read -r wall kb < "$work/time"
  g() { awk -F, -v k="$1" '$1==k{print $2}' "$work/beat.csv"; }
  printf '%6d %7.1f %7d %6.2f %6d %6d %9.2e %7.1f %7.1f | %5.1f%% %5.1f%% %7.2f %7.2f %7.1f %7.1f %6.2f %5.2f\n' \
    "$(g tetrahedra)" "$wall" $((kb / 1024)) "$(awk "BEGIN{print $(g step_newton_iterations)/$(g steps)}")" \
    "$(g factorisations)" "$(g cg_iterations)" "$(g max_final_residual_N)" "$(g assembly_s)" \
    "$(g linear_solve_s)" "$(awk "BEGIN{print 100*$(g EF_LV)}")" "$(awk "BEGIN{print 100*$(g EF_RV)}")" \
    "$(g peak_P_LV_kPa)" "$(g peak_P_RV_kPa)" "$(awk "BEGIN{print $(g EDV_LV_mL)-$(g ESV_LV_mL)}")" \
    "$(awk "BEGIN{print $(g EDV_RV_mL)-$(g ESV_RV_mL)}")" "$(g power_LV_W)" \
    "$(awk "BEGIN{x=$(g energy_imbalance_J)/$(g energy_active_work_J); print 100*(x<0?-x:x)}")"
}
for_phantom_meshes --fibres beat "$@"
