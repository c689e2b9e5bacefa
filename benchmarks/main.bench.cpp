// The benchmarks' main: Google Benchmark's, with the CPU model, the
// instruction set the kernels were compiled for and the compiler in the
// context header (and in --benchmark_format json's "context"), so that a
// figure always says what machine and what code produced it.
#include "bench_util.hpp"

#include <benchmark/benchmark.h>

int main(int argc, char** argv) {
  keeler_bench::add_context();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
