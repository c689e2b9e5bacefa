#!/usr/bin/env bash
# A short run of the hot loops' benchmarks in two builds, printing each
# build's figures and their ratio, so that a loop one compiler stops
# vectorizing shows in CI's log (CI runs it for its GCC and Clang builds).
# It asserts nothing about speed: machines differ.
#
#   bash scripts/bench_smoke.sh BUILD_A BUILD_B   # each a build directory with benchmarks/keeler_benchmarks
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
filter='BM_kepler_drift_batch/10000|BM_wisdom_holman_step/10000|BM_wisdom_holman_unbound/(0|100)/|BM_wire_binning|BM_bulirsch_stoer_orbit/10$'
jsons=()
for build in "$@"; do
  out="$build/bench_smoke.json"
  "$build/benchmarks/keeler_benchmarks" --benchmark_filter="$filter" --benchmark_min_time=0.05 \
    --benchmark_out="$out" --benchmark_out_format=json >/dev/null
  jsons+=("$(basename "$build")=$out")
done
/usr/bin/python3 "$root/scripts/bench_tables.py" --builds "${jsons[@]}"
