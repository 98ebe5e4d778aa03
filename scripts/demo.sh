#!/usr/bin/env bash
# Sets up, builds and calibrates the bundled synthetic patient end to end (patients/demo: its
# labels, a volume curve from known parameters, the calibration and its report). With
# "cohort" as the first argument: both demo patients and the cohort table.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh"
target=demo
[ "${1:-}" = cohort ] && target=cohort && shift
make -C "$root" -f Makefile.pipeline "$target" -j "$(nproc)" "$@"
