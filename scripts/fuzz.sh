#!/usr/bin/env bash
# Fuzzes the readers of user files with libFuzzer (Clang, ASan+UBSan; docs/hostile_input.md).
# Usage: scripts/fuzz.sh [SECONDS] [HARNESS...]
#   SECONDS  each harness's run (default 60); FUZZ_RUNS=N runs N inputs each instead
#   HARNESS  csv parameters vtu vtp vtk_legacy pvd metaimage nifti gmsh stage_inputs (default: all
#            but stage_inputs, which builds the whole library; FUZZ_ALL=1 adds it)
# Builds in build-fuzz/, runs nproc harnesses at a time, each from its seeds
# (tests/fuzz/corpus/NAME) into a growing corpus build-fuzz/corpus/NAME. A crash, a leak, a
# hang (FUZZ_TIMEOUT s, 10) or an allocation over FUZZ_MALLOC_MB (2048) leaves its input in
# build-fuzz/crashes/NAME/ and makes the script exit 1; minimise it (fuzz_NAME -minimize_crash=1
# -runs=10000 FILE) and add it to tests/fuzz/crashes/NAME/ with the fix. Each harness's figures
# (executions, rate, coverage) go to build-fuzz/logs/NAME.log and a line each to stdout.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=60
if [[ ${1:-} =~ ^[0-9]+$ ]]; then seconds=$1; shift; fi
harnesses=("$@")
if ((${#harnesses[@]} == 0)); then
  harnesses=(csv parameters vtu vtp vtk_legacy pvd metaimage nifti gmsh)
  [ -n "${FUZZ_ALL:-}" ] && harnesses+=(stage_inputs)
fi
dir="$root/build-fuzz"
"$root/scripts/install-deps.sh"
CC=clang CXX=clang++ cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=Fuzz -DHEART_FUZZ=ON \
  -DHEART_TESTS=OFF >/dev/null
targets=()
for h in "${harnesses[@]}"; do targets+=("fuzz_$h"); done
cmake --build "$dir" -j "$(nproc)" --target "${targets[@]}" -- --no-print-directory >/dev/null

dict_of() {
  case $1 in
    vtu | vtp | pvd) echo xml ;; vtk_legacy) echo legacy ;; metaimage | nifti) echo image ;;
    parameters) echo yaml ;; csv | stage_inputs) echo csv ;; gmsh) echo gmsh ;;
  esac
}
run_one() {
  local h=$1 corpus="$dir/corpus/$1" crashes="$dir/crashes/$1" log="$dir/logs/$1.log"
  mkdir -p "$corpus" "$crashes" "$dir/logs"
  local budget=(-max_total_time="$seconds")
  [ -n "${FUZZ_RUNS:-}" ] && budget=(-runs="$FUZZ_RUNS")
  local code=0
  # detect_leaks: readers must not leak on refusal either. ASan's options: a fault aborts.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "$dir/tests/fuzz/fuzz_$h" "${budget[@]}" -timeout="${FUZZ_TIMEOUT:-10}" \
    -malloc_limit_mb="${FUZZ_MALLOC_MB:-2048}" -rss_limit_mb=4096 \
    -dict="$root/tests/fuzz/dict/$(dict_of "$h").dict" -artifact_prefix="$crashes/" \
    -print_final_stats=1 "$corpus" "$root/tests/fuzz/corpus/$h" >"$log" 2>&1 || code=$?
  local runs rate cov
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo 0)
  printf '%-14s %10s runs %7s/s  cov %6s  corpus %5s  %s\n' "$h" "${runs:-0}" "${rate:-0}" \
    "${cov:-0}" "$(ls "$corpus" | wc -l)" "$([ $code -eq 0 ] && echo ok || echo "FOUND (exit $code): $crashes")"
  return $code
}
export -f run_one dict_of
export dir root seconds FUZZ_RUNS FUZZ_TIMEOUT FUZZ_MALLOC_MB
printf '%s\n' "${harnesses[@]}" | xargs -P "$(nproc)" -I{} bash -c 'run_one {}' || exit 1
