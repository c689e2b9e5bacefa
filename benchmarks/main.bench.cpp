// The benchmarks' main: Google Benchmark's, with the instruction set the
// kernels were compiled for in the context header (and in --benchmark_format
// json's "context"), so that a figure always says what code produced it.
#include <benchmark/benchmark.h>

#include <string>

namespace {
std::string compiled_isa() {
  std::string isa;
#if defined(__AVX512F__)
  isa = "AVX-512F";
#if defined(__AVX512DQ__)
  isa += "+DQ";
#endif
#if defined(__AVX512VL__)
  isa += "+VL";
#endif
#elif defined(__AVX2__)
  isa = "AVX2";
#elif defined(__AVX__)
  isa = "AVX";
#elif defined(__SSE4_2__)
  isa = "SSE4.2";
#elif defined(__x86_64__)
  isa = "SSE2 (x86-64 baseline)";
#else
  isa = "not x86-64";
#endif
#if defined(__FMA__)
  isa += ", FMA";
#endif
  return isa;
}

std::string compiler() {
#if defined(__clang__)
  return "clang " __clang_version__;
#elif defined(__GNUC__)
  return "g++ " __VERSION__;
#else
  return "unknown";
#endif
}
}  // namespace

int main(int argc, char** argv) {
  benchmark::AddCustomContext("keeler_isa", compiled_isa());
  benchmark::AddCustomContext("keeler_compiler", compiler());
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
