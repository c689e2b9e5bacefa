// keeler/secular/forced_orbit.hpp — the exact forced eccentricity of a test
// particle outside a planet on a fixed ellipse, without expanding in e.
//
// Beyond the paper (its footnote to eq. ll): Laplace-Lagrange truncates the
// secular disturbing function at O(e^2). Averaged over both orbits, the
// planet acts as a Gaussian wire (Murray & Dermott 1999, sec. 7.2), and the
// doubly averaged disturbing function of a coplanar particle is
//   R(a, e, varpi) = G m_pl < < 1 / |r - r_pl| >_{M_pl} >_M
// (the indirect term averages to zero over the planet's orbit). A particle
// apsidally aligned with the planet (varpi = varpi_pl) has de/dt = 0 by
// symmetry (dR/dvarpi = 0 there), and its apsidal drift
//   dvarpi/dt = sqrt(1 - e^2) / (n a^2 e) dR/de
// (Lagrange's equations, M&D eq. 6.146) vanishes where dR/de = 0: that e is
// the exact forced eccentricity. It is found with Boost's toms748_solve
// between e = 0 (where dR/de has the sign of the L-L forcing term) and the
// eccentricity at which the two aligned, confocal orbits would touch.
//
// dR/de is computed without finite differences: each average is taken over
// eccentric anomaly, <F>_M = (1/2 pi) Int F(r(E)) (1 - e cos E) dE, whose
// limits do not depend on e, so
//   dR/de = (1/2 pi) Int [ grad f . dr/de|_E (1 - e cos E) - f cos E ] dE,
//   dr/de|_E = a (-1, -e sin E / sqrt(1 - e^2)),
// with f(r) = < 1/|r - r_pl| >_{M_pl} and its gradient from the same sum.
// Both averages use the trapezoidal rule (geometric convergence for these
// smooth periodic integrands), doubling the points until dR/de changes by
// less than 1e-13 of its scale.
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>
#include <keeler/secular/laplace_lagrange.hpp>

#include <boost/math/tools/roots.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// Result of exact_forced_eccentricity.
template <class T = double>
struct forced_orbit_result {
  T e = T(0);                   ///< the exact forced eccentricity (aligned with the planet)
  T e_laplace_lagrange = T(0);  ///< the L-L value, for comparison
  int quadrature_points = 0;    ///< points per orbit in the converged averages
  int root_iterations = 0;
};

namespace detail {

/// dR/de / (G m_pl) for a coplanar particle (a, e) aligned with the planet
/// (a_pl, e_pl), both averages with n points per orbit.
template <class T>
T forced_orbit_dr_de(T a_pl, T e_pl, T a, T e, int n) {
  constexpr T two_pi = T(2) * std::numbers::pi_v<T>;
  // The planet's orbit sampled in eccentric anomaly with weights (1 - e cos E)/n.
  const std::size_t count = static_cast<std::size_t>(n);
  std::vector<T> px(count), py(count), pw(count);
  const T sp = std::sqrt((T(1) - e_pl) * (T(1) + e_pl));
  for (int k = 0; k < n; ++k) {
    const T E = two_pi * T(k) / T(n);
    px[std::size_t(k)] = a_pl * (std::cos(E) - e_pl);
    py[std::size_t(k)] = a_pl * sp * std::sin(E);
    pw[std::size_t(k)] = (T(1) - e_pl * std::cos(E)) / T(n);
  }
  const T s = std::sqrt((T(1) - e) * (T(1) + e));
  T sum = T(0);
  for (int m = 0; m < n; ++m) {
    const T E = two_pi * T(m) / T(n);
    const T cE = std::cos(E), sE = std::sin(E);
    const T x = a * (cE - e), y = a * s * sE;
    T f = T(0), gx = T(0), gy = T(0);
    for (std::size_t k = 0; k < px.size(); ++k) {
      const T dx = x - px[k], dy = y - py[k];
      const T inv = T(1) / std::sqrt(dx * dx + dy * dy);
      f += pw[k] * inv;
      const T w3 = pw[k] * inv * inv * inv;
      gx -= w3 * dx, gy -= w3 * dy;
    }
    const T drx = -a, dry = -a * e * sE / s;
    sum += (gx * drx + gy * dry) * (T(1) - e * cE) - f * cE;
  }
  return sum / T(n);
}

/// dR/de with the number of points doubled until converged; n_used reports it.
template <class T>
T forced_orbit_dr_de_converged(T a_pl, T e_pl, T a, T e, int& n_used) {
  int n = 64;
  T prev = forced_orbit_dr_de(a_pl, e_pl, a, e, n);
  const T scale = T(1) / (a * a);  // |dR/de| ~ a_pl / a^2 for alpha ~ 1
  while (n < (1 << 14)) {
    n *= 2;
    const T next = forced_orbit_dr_de(a_pl, e_pl, a, e, n);
    const bool done = std::abs(next - prev) <= T(1e-13) * scale * a_pl;
    prev = next;
    if (done) break;
  }
  n_used = n;
  return prev;
}

}  // namespace detail

/// The largest e for which a particle's orbit at a, aligned with the
/// planet's, stays outside it: min over f of r(f) - r_pl(f) = 0 for confocal
/// ellipses with common periapsis direction (bisection; 0 if they already
/// touch at e = 0).
template <class T>
T aligned_orbit_max_eccentricity(T a_pl, T e_pl, T a) {
  constexpr T pi = std::numbers::pi_v<T>;
  auto gap = [&](T e) {
    T g = std::numeric_limits<T>::infinity();
    for (int k = 0; k <= 720; ++k) {
      const T c = std::cos(pi * T(k) / T(720));
      g = std::min(g, a * (T(1) - e * e) / (T(1) + e * c) - a_pl * (T(1) - e_pl * e_pl) / (T(1) + e_pl * c));
    }
    return g;
  };
  if (!(gap(T(0)) > T(0))) return T(0);
  T lo = T(0), hi = T(1);
  for (int it = 0; it < 60; ++it) {
    const T mid = T(0.5) * (lo + hi);
    (gap(mid) > T(0) ? lo : hi) = mid;
  }
  return lo;
}

/// The exact (orbit-averaged, unexpanded) forced eccentricity of a coplanar
/// test particle at semimajor axis a outside a planet on a fixed orbit
/// (a_pl, e_pl); see the header comment. Requires that a circular orbit at a
/// clears the planet's apoapsis; the root is sought between e = 0 and the
/// eccentricity at which the aligned orbits would touch.
template <class T>
forced_orbit_result<T> exact_forced_eccentricity(T a_pl, T e_pl, T a) {
  constexpr const char* where = "exact_forced_eccentricity";
  detail::require(a_pl > T(0), where, "a_pl", a_pl, "must be > 0");
  detail::require(e_pl >= T(0) && e_pl < T(1), where, "e_pl", e_pl, "must satisfy 0 <= e_pl < 1");
  detail::require(a > a_pl * (T(1) + e_pl), where, "a", a, "must exceed the planet's apoapsis a_pl (1 + e_pl)");
  forced_orbit_result<T> out;
  out.e_laplace_lagrange = forced_eccentricity(a_pl, e_pl, a);
  if (e_pl == T(0)) return out;
  const T e_touch = aligned_orbit_max_eccentricity(a_pl, e_pl, a);
  int n_used = 0;
  auto g = [&](T e) { return detail::forced_orbit_dr_de_converged(a_pl, e_pl, a, e, n_used); };
  // Bracket: start around the L-L value (the root is within a few per cent
  // of it unless e_pl is large) and widen towards 0 and towards the touching
  // orbit only if needed: near touching, the averages need many more points.
  const T e_max = T(0.999) * e_touch;
  T lo = std::min(T(0.8) * out.e_laplace_lagrange, T(0.5) * e_max);
  T hi = std::min(T(1.25) * out.e_laplace_lagrange, e_max);
  T glo = g(lo), ghi = g(hi);
  for (int widen = 0; widen < 8 && !(glo < T(0)); ++widen) lo *= T(0.5), glo = g(lo);
  if (!(glo < T(0))) lo = T(0), glo = g(lo);
  for (int widen = 0; widen < 8 && !(ghi > T(0)) && hi < e_max; ++widen)
    hi = std::min(e_max, hi + T(0.5) * (e_max - hi)), ghi = g(hi);
  if (!(glo < T(0) && ghi > T(0)))
    throw numerical_failure(std::string(where) +
                            ": dR/de does not change sign between e = " + detail::format_value(lo) + " and " +
                            detail::format_value(hi) + " for a_pl = " + detail::format_value(a_pl) +
                            ", e_pl = " + detail::format_value(e_pl) + ", a = " + detail::format_value(a));
  std::uintmax_t iters = 100;
  const auto tol = boost::math::tools::eps_tolerance<T>(std::numeric_limits<T>::digits - 8);
  const auto [r_lo, r_hi] = boost::math::tools::toms748_solve(g, lo, hi, glo, ghi, tol, iters);
  out.e = T(0.5) * (r_lo + r_hi);
  out.quadrature_points = n_used;
  out.root_iterations = int(iters);
  return out;
}

KEELER_NAMESPACE_END
