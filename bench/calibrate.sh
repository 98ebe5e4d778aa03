#!/usr/bin/env bash
# Benchmark: a calibration end to end on synthetic truth, through Makefile.pipeline. The
# phantom meshed at about CELLS tetrahedra (default 80,000), fibres and activation, one beat
# with the truth (sigma0 8.5 MPa, mu 0.38 MPa s, K 10 MPa, R_p 90 MPa m^-3 s: 21-29% from the
# defaults) sampled at 30 frames as the data, then `make calibrate` of the paper's X4 from the
# defaults with the sigma points on a coarse mesh of COARSE tetrahedra (default 10,000; 0: on
# the fine mesh, single fidelity) and the verification on the fine one. Prints the wall time
# of each stage, the beats run, and the errors of the verification run.
# Usage: bench/calibrate.sh [CELLS [COARSE [JOBS]]]   (build first)
source "$(dirname "$0")/common.sh"
cells=${1:-80000} coarse=${2:-10000} jobs=${3:-2}
p="$work/patient"
mkdir -p "$p"
make_p() { make -s -j"$jobs" -f "$root/Makefile.pipeline" BIN="$bin" P="$p" MESH_CELLS="$cells" "$@"; }
stamp() { date +%s.%N; }
t0=$(stamp)
"$bin/heart-phantom" -q -o "$p/labels.mha"
make_p activation > "$work/model.log" 2>&1
t1=$(stamp)
printf 'active:\n  sigma0: 8.5 MPa\n  mu: 0.38 MPa.s\npassive:\n  K: 10 MPa\nlv:\n  R_p: 90 MPa.m^-3.s\n' \
  > "$work/truth.yaml"
"$bin/heart-simulate" -q --mesh "$p/ep/activated.vtu" --surfaces "$p/mesh/surfaces.vtp" \
  --params "$work/truth.yaml" -o "$work/truth.csv"
"$bin/heart-observe" "$work/truth.csv" --period 0.93 --resample-frames 30 \
  --frames-out "$p/volumes.csv" -o "$work/truth_obs.csv"
t2=$(stamp)
coarse_arg=()
[ "$coarse" != 0 ] && coarse_arg=(COARSE_CELLS="$coarse")
/usr/bin/time -f "%e %M" -o "$work/time" \
  make -s -j"$jobs" -f "$root/Makefile.pipeline" BIN="$bin" P="$p" MESH_CELLS="$cells" \
  VOLUME_INPUT=table "${coarse_arg[@]}" calibrate > "$work/calibrate.log" 2>&1 ||
  { cat "$work/calibrate.log"; exit 1; }
t3=$(stamp)
read -r wall kb < "$work/time"
beats=$(ls -d "$p"/calibration/ut*/runs/* "$p"/calibration/verify | wc -l)
iterations=$(ls -d "$p"/calibration/ut* | wc -l)
echo "tetrahedra $(awk -F, '$1=="tetrahedra"{print $2}' "$p/mesh/quality.csv")," \
  "sigma points on ${coarse/#0/the fine mesh}$([ "$coarse" != 0 ] && echo " ($(awk -F, '$1=="tetrahedra"{print $2}' "$p/calibration/coarse/quality.csv") tetrahedra)")," \
  "make -j$jobs"
awk -v a="$t0" -v b="$t1" -v c="$t2" -v d="$t3" 'BEGIN{printf "model %.0f s, truth beat %.0f s, calibration %.0f s, total %.0f s\n", b-a, c-b, d-c, d-a}'
echo "calibration: $iterations iterations, $beats beats, peak $((kb / 1024)) MB per process"
cat "$p/calibration/errors.csv"
