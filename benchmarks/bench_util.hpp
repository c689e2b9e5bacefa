// Helpers shared by the benchmarks.
#pragma once

#include <keeler/core/instruction_set.hpp>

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

/// One field of /proc/cpuinfo's first processor (Linux), or "".
inline std::string cpuinfo_field(const std::string& key) {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) break;  // the end of the first processor
    const auto colon = line.find(':');
    if (colon == std::string::npos || line.rfind(key, 0) != 0) continue;
    if (line.find_first_not_of(" \t", key.size()) != colon) continue;  // "model" is not "model name"
    const auto value = line.find_first_not_of(" \t", colon + 1);
    return value == std::string::npos ? std::string() : line.substr(value);
  }
  return {};
}

/// The microarchitecture of an AMD family and model (as Linux's
/// arch/x86 tables group them), or "" where not known: a virtual machine's
/// model name is often only "AMD EPYC", which does not tell a Zen 3 from a
/// Zen 5, and this project's figures differ 2x between them.
inline std::string amd_microarchitecture(int family, int model) {
  auto in = [model](int lo, int hi) { return model >= lo && model <= hi; };
  if (family == 0x17) return model < 0x30 ? "Zen/Zen+" : "Zen 2";
  if (family == 0x19) {
    if (in(0x00, 0x0f) || in(0x20, 0x5f)) return "Zen 3";
    if (in(0x10, 0x1f) || in(0x60, 0x7f) || in(0xa0, 0xaf)) return "Zen 4";
  }
  if (family == 0x1a) {
    if (in(0x00, 0x2f) || in(0x40, 0x4f) || in(0x60, 0x7f)) return "Zen 5";
    if (in(0x50, 0x5f) || in(0x80, 0xaf) || in(0xc0, 0xcf)) return "Zen 6";
  }
  return {};
}

/// The CPU (Linux: /proc/cpuinfo): model name, family, model and stepping,
/// and for AMD the Zen generation, e.g. "AMD EPYC (family 26, model 2,
/// stepping 1: Zen 5)"; "unknown" without /proc/cpuinfo.
inline std::string cpu_model() {
  const std::string name = cpuinfo_field("model name");
  if (name.empty()) return "unknown";
  const std::string family = cpuinfo_field("cpu family"), model = cpuinfo_field("model"),
                    stepping = cpuinfo_field("stepping");
  if (family.empty() || model.empty()) return name;
  std::string out = name + " (family " + family + ", model " + model;
  if (!stepping.empty()) out += ", stepping " + stepping;
  if (cpuinfo_field("vendor_id") == "AuthenticAMD") {
    const std::string uarch = amd_microarchitecture(std::stoi(family), std::stoi(model));
    if (!uarch.empty()) out += ": " + uarch;
  }
  return out + ")";
}

/// What the CPU running the benchmark supports (not what it was compiled
/// for): "AVX-512F", "AVX2" or less, with ", FMA".
inline std::string cpu_isa() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  std::string isa = __builtin_cpu_supports("avx512f") ? "AVX-512F"
                    : __builtin_cpu_supports("avx2")  ? "AVX2"
                    : __builtin_cpu_supports("avx")   ? "AVX"
                                                      : "SSE";
  if (__builtin_cpu_supports("fma")) isa += ", FMA";
  return isa;
#else
  return "unknown";
#endif
}

/// The machine and the code in the benchmarks' context: keeler_cpu,
/// keeler_cpu_isa (what the CPU has), keeler_isa (what the build's flags
/// give), keeler_kernels (the instruction set the lane loops run with: the
/// run-time dispatch's, or the build's if wider), keeler_flags (the build's compiler flags; CMake passes
/// them, with what GCC makes of -march=native) and keeler_compiler.
inline void add_context() {
  benchmark::AddCustomContext("keeler_cpu", cpu_model());
  benchmark::AddCustomContext("keeler_cpu_isa", cpu_isa());
  benchmark::AddCustomContext("keeler_isa", compiled_isa());
  benchmark::AddCustomContext("keeler_kernels", std::string(keeler::name(keeler::effective_instruction_set())));
#if defined(KEELER_BENCH_FLAGS)
  benchmark::AddCustomContext("keeler_flags", KEELER_BENCH_FLAGS);
#endif
  benchmark::AddCustomContext("keeler_compiler", compiler());
}

}  // namespace keeler_bench
