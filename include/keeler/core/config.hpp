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

/// Tells the compiler that the next loop's iterations are independent (the
/// batched kernels' lane loops): GCC's ivdep. Clang vectorizes those loops
/// from their __restrict pointers alone (checked with -Rpass=loop-vectorize:
/// width 8 with AVX-512), and its assume_safety would turn a loop it cannot
/// vectorize (under the sanitizers) into a warning, so it gets nothing.
#if defined(__clang__)
#define KEELER_IVDEP
#elif defined(__GNUC__)
#define KEELER_IVDEP _Pragma("GCC ivdep")
#else
#define KEELER_IVDEP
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
