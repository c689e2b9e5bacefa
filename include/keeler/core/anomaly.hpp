// keeler/core/anomaly.hpp — anomaly conversions and Kepler's equation.
//
// Elliptic orbits (0 <= e < 1): mean M, eccentric E and true f anomalies,
//   M = E - e sin E                                  (Kepler's equation)
//   f = E + 2 atan2(b sin E, 1 - b cos E),  b = e / (1 + sqrt(1 - e^2))
// (the form of Broucke & Cefola 1973, continuous in E, no tan(E/2) pole).
// Hyperbolic orbits (e > 1): hyperbolic anomaly H with
//   M = e sinh H - H,  tan(f/2) = sqrt((e + 1)/(e - 1)) tanh(H/2).
// Parabolic orbits (e = 1): Barker's equation M = D + D^3/3, D = tan(f/2).
//
// Kepler's equation is solved by Halley's method inside a bracket that always
// holds the root (Newton/Halley steps that leave it are replaced by
// bisection), so it converges for every e in [0, 1) and every M; the residual
// E - e sin E - M is evaluated as (1 - e) E + e (E - sin E) - M, with E - sin E
// from its series for small E, which keeps full relative accuracy near e = 1,
// M = 0 (the near-parabolic periapsis passage).
//
// Angle ranges: every function accepts any finite angle; the eccentric anomaly
// returned by eccentric_from_mean differs from M by e sin E, so it follows M
// through its revolutions (E - M is in [-e, e]).
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>

#include <cmath>
#include <limits>
#include <numbers>

KEELER_NAMESPACE_BEGIN

namespace detail {

/// x - sin x without cancellation for small |x| (series below 1/2).
template <class T>
T x_minus_sin_x(T x) {
  using std::abs, std::sin;
  if (abs(x) >= T(0.5)) return x - sin(x);
  // x^3/3! - x^5/5! + ...; 10 terms reach 2^-60 relative for |x| < 1/2.
  const T x2 = x * x;
  T term = x * x2 / T(6), sum = term;
  for (int k = 2; k <= 10; ++k) {
    term *= -x2 / T((2 * k) * (2 * k + 1));
    sum += term;
  }
  return sum;
}

/// sinh x - x without cancellation for small |x| (series below 1/2).
template <class T>
T sinh_x_minus_x(T x) {
  using std::abs, std::sinh;
  if (abs(x) >= T(0.5)) return sinh(x) - x;
  const T x2 = x * x;
  T term = x * x2 / T(6), sum = term;
  for (int k = 2; k <= 10; ++k) {
    term *= x2 / T((2 * k) * (2 * k + 1));
    sum += term;
  }
  return sum;
}

/// Reduces an angle to (-pi, pi].
template <class T>
T wrap_pi(T x) {
  using std::remainder;
  const T r = remainder(x, T(2) * std::numbers::pi_v<T>);
  return r <= -std::numbers::pi_v<T> ? r + T(2) * std::numbers::pi_v<T> : r;
}

/// Reduces an angle to [0, 2 pi).
template <class T>
T wrap_two_pi(T x) {
  const T r = wrap_pi(x);
  return r < T(0) ? r + T(2) * std::numbers::pi_v<T> : r;
}

template <class T>
void check_elliptic_e(const char* where, T e) {
  require_finite(where, "e", e);
  require(e >= T(0) && e < T(1), where, "e", e, "must satisfy 0 <= e < 1 (an ellipse)");
}
template <class T>
void check_hyperbolic_e(const char* where, T e) {
  require_finite(where, "e", e);
  require(e > T(1), where, "e", e, "must be > 1 (a hyperbola)");
}

}  // namespace detail

/// Mean anomaly from eccentric anomaly, M = E - e sin E (0 <= e < 1).
template <class T>
T mean_from_eccentric(T E, T e) {
  detail::check_elliptic_e("mean_from_eccentric", e);
  detail::require_finite("mean_from_eccentric", "E", E);
  return (T(1) - e) * E + e * detail::x_minus_sin_x(E);
}

/// Eccentric anomaly from mean anomaly: solves M = E - e sin E (0 <= e < 1).
///
/// Halley iteration in a bracket; converges for all e < 1 and finite M. The
/// result satisfies |E - M| <= e and is accurate to a few ulp of E (more only
/// where the problem itself is ill-conditioned: dE/dM = 1/(1 - e cos E)).
template <class T>
T eccentric_from_mean(T M, T e) {
  using std::abs, std::sin, std::cos, std::cbrt, std::min;
  constexpr T pi = std::numbers::pi_v<T>;
  detail::check_elliptic_e("eccentric_from_mean", e);
  detail::require_finite("eccentric_from_mean", "M", M);
  if (e == T(0)) return M;
  const T m_red = detail::wrap_pi(M);  // (-pi, pi]
  const T shift = M - m_red;           // the multiple of 2 pi taken off
  const T m = abs(m_red);              // solve on [0, pi]; E(-M) = -E(M)
  if (m == T(0)) return M;
  // Bracket: E - M = e sin E lies in [0, e] for M in [0, pi].
  T lo = m, hi = min(pi, m + e);
  // Start: Danby's M + 0.85 e, or near e = 1 and small M the root of the cubic
  // (1 - e) E + e E^3 / 6 = M, both clipped into the bracket.
  T E = m + T(0.85) * e;
  if (m < T(0.25)) E = min(E, cbrt(T(6) * m / e));
  if (!(E > lo && E < hi)) E = T(0.5) * (lo + hi);
  constexpr T eps = std::numeric_limits<T>::epsilon();
  for (int it = 0; it < 200; ++it) {
    const T s = sin(E), c = cos(E);
    const T f = (T(1) - e) * E + e * detail::x_minus_sin_x(E) - m;
    if (f == T(0)) break;
    if (f > T(0))
      hi = E;
    else
      lo = E;
    const T f1 = T(1) - e * c, f2 = e * s;
    const T newton = -f / f1;
    T E_new = E + newton / (T(1) + T(0.5) * newton * f2 / f1);    // Halley
    if (!(E_new > lo && E_new < hi)) E_new = T(0.5) * (lo + hi);  // bisection
    const T step = E_new - E;
    E = E_new;
    if (abs(step) <= T(2) * eps * E || hi - lo <= T(2) * eps * hi) break;
  }
  return (m_red < T(0) ? -E : E) + shift;
}

/// True anomaly from eccentric anomaly (0 <= e < 1); follows E's revolutions.
template <class T>
T true_from_eccentric(T E, T e) {
  using std::sin, std::cos, std::sqrt, std::atan2;
  detail::check_elliptic_e("true_from_eccentric", e);
  const T b = e / (T(1) + sqrt((T(1) - e) * (T(1) + e)));
  return E + T(2) * atan2(b * sin(E), T(1) - b * cos(E));
}

/// Eccentric anomaly from true anomaly (0 <= e < 1); follows f's revolutions.
template <class T>
T eccentric_from_true(T f, T e) {
  using std::sin, std::cos, std::sqrt, std::atan2;
  detail::check_elliptic_e("eccentric_from_true", e);
  const T b = e / (T(1) + sqrt((T(1) - e) * (T(1) + e)));
  return f - T(2) * atan2(b * sin(f), T(1) + b * cos(f));
}

/// Hyperbolic mean anomaly from hyperbolic anomaly, M = e sinh H - H (e > 1).
template <class T>
T mean_from_hyperbolic(T H, T e) {
  detail::check_hyperbolic_e("mean_from_hyperbolic", e);
  detail::require_finite("mean_from_hyperbolic", "H", H);
  return (e - T(1)) * H + e * detail::sinh_x_minus_x(H);
}

/// Hyperbolic anomaly from mean anomaly: solves M = e sinh H - H (e > 1).
///
/// For M >= 0 the root lies in [asinh(M/e), asinh(M/(e-1))] (from
/// sinh H >= H >= 0); Halley steps inside that bracket, bisection otherwise.
template <class T>
T hyperbolic_from_mean(T M, T e) {
  using std::abs, std::sinh, std::cosh, std::asinh, std::log;
  detail::check_hyperbolic_e("hyperbolic_from_mean", e);
  detail::require_finite("hyperbolic_from_mean", "M", M);
  const T m = abs(M);
  if (m == T(0)) return M;
  T lo = asinh(m / e), hi = asinh(m / (e - T(1)));
  // Start: for large M, e sinh H ~ M + H gives H ~ log(2 M / e + 1.8).
  T H = m > T(6) * e ? log(T(2) * m / e + T(1.8)) : lo;
  if (!(H >= lo && H <= hi)) H = T(0.5) * (lo + hi);
  constexpr T eps = std::numeric_limits<T>::epsilon();
  for (int it = 0; it < 200; ++it) {
    const T f = (e - T(1)) * H + e * detail::sinh_x_minus_x(H) - m;
    if (f == T(0)) break;
    if (f > T(0))
      hi = H;
    else
      lo = H;
    const T f1 = e * cosh(H) - T(1), f2 = e * sinh(H);
    const T newton = -f / f1;
    T H_new = H + newton / (T(1) + T(0.5) * newton * f2 / f1);
    if (!(H_new >= lo && H_new <= hi)) H_new = T(0.5) * (lo + hi);
    const T step = H_new - H;
    H = H_new;
    if (abs(step) <= T(2) * eps * H || hi - lo <= T(2) * eps * hi) break;
  }
  return M < T(0) ? -H : H;
}

/// True anomaly from hyperbolic anomaly (e > 1); |f| < acos(-1/e).
template <class T>
T true_from_hyperbolic(T H, T e) {
  using std::sqrt, std::atan, std::tanh;
  detail::check_hyperbolic_e("true_from_hyperbolic", e);
  return T(2) * atan(sqrt((e + T(1)) / (e - T(1))) * tanh(H / T(2)));
}

/// Hyperbolic anomaly from true anomaly (e > 1); requires |f| < acos(-1/e).
template <class T>
T hyperbolic_from_true(T f, T e) {
  using std::sqrt, std::atanh, std::tan, std::acos, std::abs;
  detail::check_hyperbolic_e("hyperbolic_from_true", e);
  const T fr = detail::wrap_pi(f);
  detail::require(abs(fr) < acos(-T(1) / e), "hyperbolic_from_true", "f", f,
                  "must satisfy |f| < acos(-1/e) (inside the asymptotes)");
  return T(2) * atanh(sqrt((e - T(1)) / (e + T(1))) * tan(fr / T(2)));
}

/// Mean anomaly from true anomaly for any conic: elliptic M, hyperbolic M, or
/// for e = 1 Barker's M = D + D^3/3 with D = tan(f/2) (then M = sqrt(GM/(2q^3)) t).
template <class T>
T mean_from_true(T f, T e) {
  using std::tan;
  detail::require_finite("mean_from_true", "e", e);
  detail::require(e >= T(0), "mean_from_true", "e", e, "must be >= 0");
  if (e < T(1)) return mean_from_eccentric(eccentric_from_true(f, e), e);
  if (e > T(1)) return mean_from_hyperbolic(hyperbolic_from_true(f, e), e);
  const T D = tan(detail::wrap_pi(f) / T(2));
  return D + D * D * D / T(3);
}

/// True anomaly from mean anomaly for any conic (inverse of mean_from_true).
template <class T>
T true_from_mean(T M, T e) {
  using std::atan, std::cbrt, std::sqrt;
  detail::require_finite("true_from_mean", "e", e);
  detail::require(e >= T(0), "true_from_mean", "e", e, "must be >= 0");
  if (e < T(1)) return true_from_eccentric(eccentric_from_mean(M, e), e);
  if (e > T(1)) return true_from_hyperbolic(hyperbolic_from_mean(M, e), e);
  // Barker: D^3 + 3 D - 3 M = 0, Cardano with w = cbrt(3M/2 + sqrt(9M^2/4 + 1)).
  // Solved for |M| (D is odd in M) so that 3M/2 + sqrt(...) never cancels.
  const T m = M < T(0) ? -M : M;
  const T w = cbrt(T(1.5) * m + sqrt(T(2.25) * m * m + T(1)));
  const T f = T(2) * atan(w - T(1) / w);
  return M < T(0) ? -f : f;
}

KEELER_NAMESPACE_END
