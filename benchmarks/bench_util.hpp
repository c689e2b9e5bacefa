// Helpers shared by the benchmarks.
#pragma once

#include <benchmark/benchmark.h>

#include <chrono>
#include <fstream>
#include <string>

namespace keeler_bench {

/// Runs body once per benchmark iteration and returns the total wall time
/// of the bodies in ns (Google Benchmark's inverted rate counters print in
/// seconds, so per-item figures are computed from this instead).
template <class Body>
double timed_loop(benchmark::State& st, Body body) {
  double elapsed = 0;
  for (auto _ : st) {
    const auto t0 = std::chrono::steady_clock::now();
    body();
    elapsed += std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  }
  return elapsed;
}

inline std::string compiled_isa() {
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

inline std::string compiler() {
#if defined(__clang__)
  return "clang " __clang_version__;
#elif defined(__GNUC__)
  return "g++ " __VERSION__;
#else
  return "unknown";
#endif
}


/// The CPU's model name (Linux: /proc/cpuinfo), or "unknown".
inline std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  return "unknown";
}

/// The machine and the code in the benchmarks' context: keeler_cpu,
/// keeler_isa (what the kernels were compiled for), keeler_compiler.
inline void add_context() {
  benchmark::AddCustomContext("keeler_cpu", cpu_model());
  benchmark::AddCustomContext("keeler_isa", compiled_isa());
  benchmark::AddCustomContext("keeler_compiler", compiler());
}

}  // namespace keeler_bench
