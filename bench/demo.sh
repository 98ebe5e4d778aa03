#!/usr/bin/env bash
# Benchmark: the bundled demonstration (make demo: patients/demo from its labels and truth to
# the calibrated report) in a fresh folder, serial (-j1), side by side (-j2), and with -j2
# through a local single-node Slurm (scripts/slurm-local.sh; LAUNCHER=srun), or the modes
# given (serial j2 slurm). Prints per mode: wall time, beats run, the calibrated observations'
# largest error, and whether the result files equal the first mode's byte for byte.
# Usage: bench/demo.sh [MODE...]   (build first; slurm needs root and slurm-wlm)
source "$(dirname "$0")/common.sh"
modes=("$@")
[ ${#modes[@]} -eq 0 ] && modes=(serial j2 slurm)
printf '%-7s %8s %6s %12s %10s\n' mode wall_s beats max_err_pct same_bytes
first=""
for mode in "${modes[@]}"; do
  d="$work/$mode"
  mkdir -p "$d"
  jobs=2 launcher=""
  [ "$mode" = serial ] && jobs=1
  if [ "$mode" = slurm ]; then
    HEARTCAL_SLURM_DIR="$work/slurm" "$root/scripts/slurm-local.sh" start >/dev/null
    launcher="env SLURM_CONF=$work/slurm/slurm.conf srun -n1 --exact --quiet"
  fi
  start=$(date +%s.%N)
  (cd "$d" && make -s -j"$jobs" -f "$root/Makefile.pipeline" BIN="$bin" LAUNCHER="$launcher" demo \
    > "$d/make.log" 2>&1)
  end=$(date +%s.%N)
  [ "$mode" = slurm ] && HEARTCAL_SLURM_DIR="$work/slurm" "$root/scripts/slurm-local.sh" stop
  p="$d/patients/demo"
  beats=$(find "$p/calibration" -name status | wc -l)
  err=$(awk -F, '$1 ~ /^LV_(V_min|q_max|q_min)/ {e = $4 < 0 ? -$4 : $4; if (e > m) m = e} END {print m}' \
    "$p/calibration/errors.csv")
  same=-
  if [ -z "$first" ]; then first=$p; else
    same=yes
    for f in calibration/errors.csv calibration/params.yaml calibration/verify/curves.csv; do
      cmp -s "$first/$f" "$p/$f" || same=no
    done
  fi
  printf '%-7s %8.1f %6d %12.4f %10s\n' "$mode" "$(awk -v a="$start" -v b="$end" 'BEGIN {print b - a}')" \
    "$beats" "$err" "$same"
done
