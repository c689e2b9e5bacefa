// keeler/core/config.hpp — library version and the versioned inline namespace.
//
// Every keeler declaration lives in an inline namespace named after the
// version that fixes its interface: keeler::v0_1 while the major version is
// 0 (every minor release may change it), keeler::v1 from 1.0 on. Code built
// against incompatible versions fails at link time instead of mixing
// silently. Users write keeler::name; the inline namespace is invisible to
// them.
#pragma once

#define KEELER_VERSION_MAJOR 0
#define KEELER_VERSION_MINOR 1
#define KEELER_VERSION_PATCH 0

/// The inline namespace of this version (see above).
#define KEELER_ABI_NAMESPACE v0_1

#define KEELER_NAMESPACE_BEGIN \
  namespace keeler {           \
  inline namespace KEELER_ABI_NAMESPACE {
#define KEELER_NAMESPACE_END \
  }                          \
  }

/// Before the batched Kepler drift's lane loops: their iterations are
/// independent (GCC's ivdep), and each iteration should hold several
/// vectors of lanes, so that the kernel's long dependency chain (about 180
/// operations, six of them divisions or square roots) has independent
/// chains beside it. GCC gets that from the loop's two-byte flag (a vector
/// iteration spans as many lanes as a vector of the narrowest type holds:
/// 16 with AVX2 and with AVX-512, see kepler_drift.hpp's drift_flag); Clang
/// takes one vector of doubles per iteration and needs interleave_count(4)
/// (measured: the batched drift 1.9x slower without it, as fast as GCC's
/// with it). Clang vectorizes these loops from their __restrict pointers
/// alone, and its assume_safety would turn a loop it cannot vectorize
/// (under the sanitizers) into a warning, so it gets no ivdep. The loops
/// run over 32 or 256 lanes, whole multiples of what one iteration holds
/// (4 x 8 with AVX-512), so none runs a scalar remainder.
#if defined(__clang__)
#define KEELER_LANE_LOOP _Pragma("clang loop interleave_count(4)")
#elif defined(__GNUC__)
#define KEELER_LANE_LOOP _Pragma("GCC ivdep")
#else
#define KEELER_LANE_LOOP
#endif

/// Inlines every call in the function's body, recursively (GCC's and
/// Clang's flatten): for the hot functions whose callees must be inlined for
/// their lane loops to get compile-time trip counts (Bulirsch-Stoer's
/// right-hand side: without it, whether GCC inlined the force policy there
/// depended on what else the translation unit held).
#if defined(__GNUC__) || defined(__clang__)
#define KEELER_FLATTEN [[gnu::flatten]]
#else
#define KEELER_FLATTEN
#endif

KEELER_NAMESPACE_BEGIN
/// Library version as {major, minor, patch}.
struct version_info {
  int major, minor, patch;
};
inline constexpr version_info version{KEELER_VERSION_MAJOR, KEELER_VERSION_MINOR, KEELER_VERSION_PATCH};
KEELER_NAMESPACE_END
