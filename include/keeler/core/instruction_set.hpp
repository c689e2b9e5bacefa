// keeler/core/instruction_set.hpp — which vector instructions the hot loops
// run with, chosen when the program runs, not when it is compiled.
//
// keeler is header-only, so its speed would otherwise be set by the flags of
// whoever compiles it: a build without -march (a CMake Release build, a
// cluster's module) gets SSE2, and a binary built with -march=native on a
// login node may not start on the cluster's other nodes. So every lane loop
// (the batched Kepler drift, the kick, the removal checks, Bulirsch-Stoer's
// steps, the wire binning and the image renderer) is compiled three times,
// for the x86-64 micro-architecture levels of the psABI:
//   baseline   the build's own flags;
//   x86-64-v3  AVX2, FMA, BMI2 (x86-64 servers since about 2013): 4 doubles a vector;
//   x86-64-v4  AVX-512 F/BW/CD/DQ/VL (the newer server CPUs): 8 doubles a vector;
// and each call runs the widest one the CPU has (detail::dispatch below:
// GCC's and Clang's target attribute on a function that inlines the loop,
// chosen by __builtin_cpu_supports; one relaxed atomic load per call of a
// loop over a block of particles). On other architectures there is one
// version, the build's.
//
// What a level changes is round-off: AVX2 and AVX-512 fuse multiply-adds
// that SSE2 cannot, so a run's states depend on the level it ran with (and
// on nothing else: thread count, chunking and order still do not matter).
// A checkpoint records the level and a run resumed on another is refused.
// To get the same bits on machines of different levels, set the level:
// the environment variable KEELER_INSTRUCTION_SET (baseline, x86-64-v3 or
// x86-64-v4; read once, at the first dispatch) or use_instruction_set().
// A level the build already exceeds (a -march=native build on an AVX-512
// machine asked for x86-64-v3) cannot be taken away: effective_instruction_set()
// says what the loops really use.
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>

#include <atomic>
#include <cstdlib>
#include <string>
#include <string_view>

KEELER_NAMESPACE_BEGIN

/// The x86-64 micro-architecture levels keeler's lane loops are built for.
enum class instruction_set : int { baseline = 0, x86_64_v3 = 1, x86_64_v4 = 2 };

/// "baseline", "x86-64-v3" or "x86-64-v4".
constexpr std::string_view name(instruction_set s) noexcept {
  switch (s) {
    case instruction_set::x86_64_v3:
      return "x86-64-v3";
    case instruction_set::x86_64_v4:
      return "x86-64-v4";
    default:
      return "baseline";
  }
}

/// The level a name denotes; throws invalid_input naming it otherwise.
inline instruction_set instruction_set_from_name(std::string_view s) {
  for (auto level : {instruction_set::baseline, instruction_set::x86_64_v3, instruction_set::x86_64_v4})
    if (s == name(level)) return level;
  throw invalid_input("instruction set \"" + std::string(s) + "\" is not one of baseline, x86-64-v3, x86-64-v4");
}

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#define KEELER_DISPATCH 1
#else
#define KEELER_DISPATCH 0
#endif

/// The level the build's own flags give (the compiler's predefined macros).
constexpr instruction_set compiled_instruction_set() noexcept {
#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512CD__) && defined(__AVX512DQ__) && \
    defined(__AVX512VL__)
  return instruction_set::x86_64_v4;
#elif defined(__AVX2__) && defined(__FMA__) && defined(__BMI2__)
  return instruction_set::x86_64_v3;
#else
  return instruction_set::baseline;
#endif
}

/// The widest level this CPU (and its operating system) supports.
inline instruction_set supported_instruction_set() noexcept {
#if KEELER_DISPATCH
  __builtin_cpu_init();
  const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2");
  const bool v4 = v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                  __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
                  __builtin_cpu_supports("avx512vl");
  return v4 ? instruction_set::x86_64_v4 : v3 ? instruction_set::x86_64_v3 : instruction_set::baseline;
#else
  return instruction_set::baseline;
#endif
}

namespace detail {

/// The level the next dispatch takes: -1 until first read (then the
/// environment's choice, or the CPU's widest).
inline std::atomic<int> chosen_instruction_set{-1};

inline instruction_set checked_instruction_set(instruction_set s, std::string_view where) {
  const instruction_set cpu = supported_instruction_set();
  if (int(s) > int(cpu))
    throw invalid_input(std::string(where) + ": instruction set " + std::string(name(s)) +
                        " is wider than this CPU's widest, " + std::string(name(cpu)));
  return s;
}

inline instruction_set initial_instruction_set() {
  const char* env = std::getenv("KEELER_INSTRUCTION_SET");  // NOLINT(concurrency-mt-unsafe): read once
  if (env == nullptr || *env == '\0') return supported_instruction_set();
  return checked_instruction_set(instruction_set_from_name(env), "KEELER_INSTRUCTION_SET");
}

}  // namespace detail

/// The level the lane loops are dispatched to (the environment's
/// KEELER_INSTRUCTION_SET, or what use_instruction_set() set, or the CPU's
/// widest). Throws invalid_input for an unknown name or a level the CPU lacks.
inline instruction_set active_instruction_set() {
  int s = detail::chosen_instruction_set.load(std::memory_order_relaxed);
  if (s < 0) {
    s = int(detail::initial_instruction_set());
    detail::chosen_instruction_set.store(s, std::memory_order_relaxed);
  }
  return instruction_set(s);
}

/// What the lane loops really run with: the wider of the dispatched level and
/// the build's own (what a checkpoint records).
inline instruction_set effective_instruction_set() {
  const instruction_set a = active_instruction_set(), c = compiled_instruction_set();
  return int(a) > int(c) ? a : c;
}

/// Sets the level for every later call, in every thread; returns the one
/// before. Set it before starting runs: a run must not change level midway.
/// Throws invalid_input for a level the CPU lacks.
inline instruction_set use_instruction_set(instruction_set s) {
  const instruction_set before = active_instruction_set();
  detail::chosen_instruction_set.store(int(detail::checked_instruction_set(s, "use_instruction_set")),
                                       std::memory_order_relaxed);
  return before;
}

namespace detail {

#if KEELER_DISPATCH
// Feature lists rather than arch=: GCC inlines a function into one with a
// target attribute only if their arch and tune agree, and the loops' inline
// helpers (sin/cos, selects, the force policies) carry the build's.
#define KEELER_TARGET_X86_64_V3 [[gnu::target("avx,avx2,fma,bmi,bmi2,f16c,lzcnt,movbe,popcnt,sse4.1,sse4.2,ssse3")]]
#define KEELER_TARGET_X86_64_V4                                                             \
  [[gnu::target(                                                                            \
      "avx,avx2,fma,bmi,bmi2,f16c,lzcnt,movbe,popcnt,sse4.1,sse4.2,ssse3,avx512f,avx512bw," \
      "avx512cd,avx512dq,avx512vl")]]

/// f() compiled for x86-64-v3 (and v4): every call in it is inlined, so the
/// loops it holds are vectorized for that level.
template <class F>
KEELER_TARGET_X86_64_V3 KEELER_FLATTEN inline void run_x86_64_v3(const F& f) {
  f();
}
template <class F>
KEELER_TARGET_X86_64_V4 KEELER_FLATTEN inline void run_x86_64_v4(const F& f) {
  f();
}
#endif

/// Runs f (a lambda calling the inline function that holds a lane loop)
/// compiled for the active instruction set: every call inside f is inlined
/// into the version chosen, so keep f to the loop and what it calls.
template <class F>
inline void dispatch(const F& f) {
#if KEELER_DISPATCH
  if constexpr (compiled_instruction_set() != instruction_set::x86_64_v4) {
    switch (active_instruction_set()) {
      case instruction_set::x86_64_v4:
        run_x86_64_v4(f);
        return;
      case instruction_set::x86_64_v3:
        if constexpr (compiled_instruction_set() == instruction_set::baseline) {
          run_x86_64_v3(f);
          return;
        }
        break;
      default:
        break;
    }
  }
#endif
  f();
}

}  // namespace detail

KEELER_NAMESPACE_END
