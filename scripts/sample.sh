#!/usr/bin/env bash
# Sets up and runs the pipeline on the bundled synthetic patient (patients/sample).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh"
make -C "$root" -f Makefile.pipeline sample -j "$(nproc)" "$@"
