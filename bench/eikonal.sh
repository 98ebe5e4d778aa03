#!/usr/bin/env bash
# Accuracy benchmark: the Eikonal point-source error table (README, "Eikonal accuracy").
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/build/bench/eikonal_convergence"
