#!/usr/bin/env bash
# Benchmark: heart-activate on a slab of about 100k nodes (30 x 10 x 5 mm at 0.25 mm, fibres
# oblique, r = 0.3, one point onset). Prints the solve time (the tool's log) and peak memory.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin="$root/build/tools"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin/heart-phantom" -q --slab 30x10x5 --spacing 0.25 --fibre 1,1,0 -o "$work/slab.vtu"
printf 'x_mm,y_mm,z_mm,t_ms\n15,5,2.5,0\n' > "$work/onsets.csv"
/usr/bin/time -f "whole run (with I/O): %e s, peak %M KB" \
  "$bin/heart-activate" "$work/slab.vtu" --onsets "$work/onsets.csv" --anisotropy 0.3 -o "$work/out.vtu"
