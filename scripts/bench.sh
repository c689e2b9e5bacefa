#!/usr/bin/env bash
# Runs keeler's benchmarks and writes docs/benchmarks.md from their JSON.
#
#   bash scripts/bench.sh                 # every benchmark, 3 repetitions (about 10 minutes on 2 cores)
#   bash scripts/bench.sh 'BM_kepler.*'   # only those matching a regular expression
#
# The JSON stays in build/benchmarks.json; the page names the CPU, the
# compiler and the flags of the run. Run it on an otherwise idle machine.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh" --target keeler_benchmarks
json="$root/build/benchmarks.json"
"$root/build/benchmarks/keeler_benchmarks" --benchmark_filter="${1:-.}" --benchmark_repetitions=3 \
  --benchmark_report_aggregates_only=true --benchmark_out="$json" --benchmark_out_format=json
/usr/bin/python3 "$root/scripts/bench_tables.py" "$json" > "$root/docs/benchmarks.md"
echo "wrote docs/benchmarks.md from $json"
