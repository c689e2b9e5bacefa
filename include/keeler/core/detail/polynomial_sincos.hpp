// keeler/core/detail/polynomial_sincos.hpp — sin and cos from arithmetic only.
//
// The batched Kepler drift needs sin and cos inside a loop the compiler must
// vectorize. Calls to std::sin/std::cos block that (glibc's vector variants
// are only declared under -ffast-math), so this is a branch-free version made
// of multiplies, adds and selects that vectorizes at -O3:
//   x = q (pi/2) + t, q = nearbyint(2x/pi), |t| <= pi/4 (Cody & Waite 1980
//   reduction with pi/2 split into three parts of 33, 33 and 53 bits, exact
//   products for |q| < 2^20), then the Taylor series of sin t to t^17 and
//   cos t to t^18 (truncation below 1e-19 for |t| <= pi/4), and the quadrant
//   q mod 4 picks +-sin t or +-cos t.
// It also returns 1 - cos x, as t^2 (1/2! - t^2/4! + ...) in quadrant 0,
// free of the cancellation of 1 - cos x near x = 0.
// Accuracy: absolute error below 1.5 eps for |x| < 1e5, relative error below
// 2 eps for |x| <= pi/4
// (tests/core/kepler_drift.test.cpp); larger |x| loses ~eps |x| absolute,
// as any reduction with a finite pi does.
#pragma once

#include <keeler/core/config.hpp>

#include <keeler/core/detail/lane_select.hpp>

#include <cmath>

KEELER_NAMESPACE_BEGIN
namespace detail {

template <class T>
struct sin_cos {
  T s, c;
  T omc;  ///< 1 - cos x without cancellation near x = 0 (see polynomial_sincos)
};

template <bool Masks = true, class T>
[[gnu::always_inline]] inline sin_cos<T> polynomial_sincos(T x) {
  constexpr T two_over_pi = T(0.63661977236758134307553505349006L);
  constexpr T pio2_hi = T(1.5707963267341256);      // 33 bits of pi/2
  constexpr T pio2_mid = T(6.077100506303966e-11);  // next 33 bits
  constexpr T pio2_lo = T(2.0222662487959506e-21);  // remainder
  const T q = std::nearbyint(x * two_over_pi);
  const T t = ((x - q * pio2_hi) - q * pio2_mid) - q * pio2_lo;
  const T t2 = t * t;
  // sin t = t (1 - t^2/3! + t^4/5! - ... + t^16/17!), Horner in t^2.
  T ps = T(1.0L / 355687428096000.0L);         // 1/17!
  ps = ps * -t2 + T(1.0L / 1307674368000.0L);  // 1/15!
  ps = ps * -t2 + T(1.0L / 6227020800.0L);     // 1/13!
  ps = ps * -t2 + T(1.0L / 39916800.0L);       // 1/11!
  ps = ps * -t2 + T(1.0L / 362880.0L);         // 1/9!
  ps = ps * -t2 + T(1.0L / 5040.0L);           // 1/7!
  ps = ps * -t2 + T(1.0L / 120.0L);            // 1/5!
  ps = ps * -t2 + T(1.0L / 6.0L);              // 1/3!
  const T sin_t = t - t * t2 * ps;
  // cos t = 1 - t^2/2! + t^4/4! - ... + t^18/18!.
  T pc = T(1.0L / 6402373705728000.0L);         // 1/18!
  pc = pc * -t2 + T(1.0L / 20922789888000.0L);  // 1/16!
  pc = pc * -t2 + T(1.0L / 87178291200.0L);     // 1/14!
  pc = pc * -t2 + T(1.0L / 479001600.0L);       // 1/12!
  pc = pc * -t2 + T(1.0L / 3628800.0L);         // 1/10!
  pc = pc * -t2 + T(1.0L / 40320.0L);           // 1/8!
  pc = pc * -t2 + T(1.0L / 720.0L);             // 1/6!
  pc = pc * -t2 + T(1.0L / 24.0L);              // 1/4!
  pc = pc * -t2 + T(0.5L);                      // 1/2!
  const T omc_t = t2 * pc;                      // 1 - cos t, free of the cancellation in 1 - cos_t
  const T cos_t = T(1) - omc_t;
  // Quadrant q mod 4 in floating point (exact for |q| < 2^52); nearbyint
  // rather than floor, which GCC does not vectorize under -ftrapping-math.
  // Quadrant q4 (q mod 4 in {-2, ..., 2}; -1 is quadrant 3, +-2 quadrant 2):
  // odd quadrants swap sin and cos, and signs flip for s in quadrants 2, 3
  // and for c in 1, 2; by lane_select (see lane_select.hpp: with plain
  // selects, the drift's loop did not vectorize with AVX2).
  const T q4 = q - T(4) * std::nearbyint(q * T(0.25));
  const bool swap = (q4 == T(1)) | (q4 == T(-1));
  const bool neg_s = (q4 < T(0)) | (q4 > T(1.5));
  const bool neg_c = (q4 > T(0.5)) | (q4 < T(-1.5));
  const T s = lane_negate_if<Masks>(neg_s, lane_select<Masks>(swap, cos_t, sin_t));
  const T c = lane_negate_if<Masks>(neg_c, lane_select<Masks>(swap, sin_t, cos_t));
  // 1 - cos x: t^2 pc in quadrant 0 (|x| <= pi/4 there: no cancellation),
  // 1 - c elsewhere, where c <= cos(pi/4) and 1 - c >= 0.29 loses nothing.
  return {s, c, lane_select<Masks>(q4 == T(0), omc_t, T(1) - c)};
}

}  // namespace detail
KEELER_NAMESPACE_END
