// keeler/core/random.hpp — uniform random numbers that are the same for
// every compiler and standard library.
//
// std::mt19937_64's output is fixed by the C++ standard (the 10000th value
// of a default-seeded engine is 9981545732273789042, [rand.predef]), but
// std::uniform_real_distribution's algorithm is implementation-defined
// (libc++ and libstdc++ differ), so initial conditions drawn through it
// depend on the library. keeler::uniform draws through one documented
// formula instead:
//   u = double(g()) / 2^64            (one 64-bit draw, rounded to double)
//   u = the largest double below 1    if the rounding gave 1
//   x = fma(b - a, u, a)              (one rounding: no contraction choice)
//   x = the largest double below b    if the rounding gave b (u near 1)
// which is what libstdc++ 12 computes for mt19937_64 when the compiler
// fuses (b - a) u + a (GCC with FMA hardware does; libstdc++ can return b
// itself, this cannot), so seeds used so far give the same numbers under
// GCC. Draw in separate statements: the order in
// which a function's arguments are evaluated is unspecified.
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>

#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <random>

KEELER_NAMESPACE_BEGIN

/// A uniform double in [a, b) from a 64-bit engine (see the header).
template <class URBG>
  requires std::uniform_random_bit_generator<URBG>
double uniform(URBG& g, double a, double b) {
  static_assert(URBG::min() == 0 && URBG::max() == std::numeric_limits<std::uint64_t>::max(),
                "keeler::uniform needs an engine of 64 full bits (std::mt19937_64)");
  double u = double(g()) / 18446744073709551616.0;  // 2^64
  if (u >= 1.0) u = std::nextafter(1.0, 0.0);
  const double x = std::fma(b - a, u, a);
  return x < b ? x : std::nextafter(b, a);
}

KEELER_NAMESPACE_END
