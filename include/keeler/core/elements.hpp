// keeler/core/elements.hpp — osculating orbital elements <-> Cartesian state.
//
// Elements (a, e, inc, Omega, omega, f) about a central mass with gravitational
// parameter GM (au^3/yr^2), referred to the frame of the state vectors:
//   a      semimajor axis; a > 0 for ellipses, a < 0 for hyperbolas
//          (a = -GM / (2 * specific energy)); infinite for a parabola;
//   e      eccentricity, >= 0;
//   inc    inclination in [0, pi], angle between angular momentum and +z;
//   Omega  longitude of the ascending node in [0, 2 pi), from +x;
//   omega  argument of periapsis in [0, 2 pi), from the node;
//   f      true anomaly in (-pi, pi] (inside the asymptotes for e > 1).
// The mean anomaly is derived (mean_anomaly()), and from_mean_anomaly builds
// elements from it. Elements store the true anomaly because it is defined
// and well conditioned for every conic.
//
// Degenerate cases (documented conventions, see docs/conventions.md):
//   equatorial (h_x = h_y = 0, i.e. inc = 0 or pi exactly): the node is
//     undefined; Omega = 0 and omega is measured from +x (for inc = 0 it is
//     the longitude of periapsis varpi);
//   circular (e = 0 exactly): the periapsis is undefined; omega = 0 and f is
//     the argument of latitude (the true longitude if also equatorial).
// Near-degenerate orbits are not special-cased: the angle between position
// and node (argument of latitude u = omega + f) is computed directly from the
// state, so omega and f may be individually ill-conditioned when e or inc is
// tiny, but the state they rebuild is not.
//
// Accuracy: the semimajor axis is taken as p / ((1 - e)(1 + e)) with
// p = |h|^2 / GM, so the round trip state -> elements -> state recovers the
// semi-latus rectum to a few ulp even for e near 1 (the energy form
// 1/a = 2/r - v^2/GM loses ~ a/r digits there).
#pragma once

#include <keeler/core/anomaly.hpp>
#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/vector.hpp>

#include <cmath>
#include <limits>

KEELER_NAMESPACE_BEGIN

/// Osculating Keplerian elements; see the header comment for conventions.
template <class T = double>
struct orbital_elements {
  T a = T(0);      ///< semimajor axis (au); < 0 for hyperbolas
  T e = T(0);      ///< eccentricity
  T inc = T(0);    ///< inclination (rad)
  T Omega = T(0);  ///< longitude of ascending node (rad)
  T omega = T(0);  ///< argument of periapsis (rad)
  T f = T(0);      ///< true anomaly (rad)

  /// Mean anomaly (elliptic or hyperbolic) for these elements.
  T mean_anomaly() const { return mean_from_true(f, e); }

  /// Elements with the phase given as mean anomaly M.
  static orbital_elements from_mean_anomaly(T a, T e, T inc, T Omega, T omega, T M) {
    return {a, e, inc, Omega, omega, true_from_mean(M, e)};
  }
};

namespace detail {
template <class T>
void check_gm(const char* where, T gm) {
  require_finite(where, "GM", gm);
  require(gm > T(0), where, "GM", gm, "must be > 0");
}
template <class T>
void check_state(const char* where, const vec3<T>& r, const vec3<T>& v) {
  static const char* rn[] = {"r.x", "r.y", "r.z"};
  static const char* vn[] = {"v.x", "v.y", "v.z"};
  for (int k = 0; k < 3; ++k) {
    require_finite(where, rn[k], r[k]);
    require_finite(where, vn[k], v[k]);
  }
  require(r.squaredNorm() > T(0), where, "|r|", r.norm(), "must be > 0");
}
}  // namespace detail

/// The perifocal unit vectors of an orbit: P towards periapsis, Q 90 degrees
/// ahead of it in the direction of motion (Murray & Dermott 1999, eqs.
/// 2.122 with 2.119-2.121); a point at true anomaly f and distance r is
/// r (cos f P + sin f Q).
template <class T = double>
struct perifocal_basis {
  vec3<T> P, Q;

  perifocal_basis(T Omega, T omega, T inc) {
    using std::cos, std::sin;
    const T cO = cos(Omega), sO = sin(Omega), cw = cos(omega), sw = sin(omega), ci = cos(inc), si = sin(inc);
    P = vec3<T>(cO * cw - sO * sw * ci, sO * cw + cO * sw * ci, sw * si);
    Q = vec3<T>(-cO * sw - sO * cw * ci, -sO * sw + cO * cw * ci, cw * si);
  }
  explicit perifocal_basis(const orbital_elements<T>& el) : perifocal_basis(el.Omega, el.omega, el.inc) {}
};

/// Cartesian state from osculating elements about GM.
///
/// Throws invalid_input for GM <= 0, e < 0, e = 1 (a parabola has no finite
/// a; give its state instead), a <= 0 with e < 1, a >= 0 with e > 1, a true
/// anomaly beyond a hyperbola's asymptotes, or any non-finite element.
template <class T>
cartesian_state<T> state_from_elements(const orbital_elements<T>& el, T GM) {
  using std::sin, std::cos, std::sqrt;
  constexpr const char* where = "state_from_elements";
  detail::check_gm(where, GM);
  detail::require_finite(where, "a", el.a);
  detail::require_finite(where, "e", el.e);
  detail::require_finite(where, "inc", el.inc);
  detail::require_finite(where, "Omega", el.Omega);
  detail::require_finite(where, "omega", el.omega);
  detail::require_finite(where, "f", el.f);
  detail::require(el.e >= T(0), where, "e", el.e, "must be >= 0");
  detail::require(el.e != T(1), where, "e", el.e,
                  "is a parabola, which has no finite a: give its state vectors instead");
  if (el.e < T(1))
    detail::require(el.a > T(0), where, "a", el.a, "must be > 0 for an ellipse (e < 1)");
  else
    detail::require(el.a < T(0), where, "a", el.a, "must be < 0 for a hyperbola (e > 1; a = -GM / (2 energy))");
  const T p = el.a * (T(1) - el.e) * (T(1) + el.e);  // semi-latus rectum, > 0
  const T cf = cos(el.f);
  const T denom = T(1) + el.e * cf;
  detail::require(denom > T(0), where, "f", el.f,
                  "lies beyond the asymptotes of the hyperbola (needs 1 + e cos f > 0)");
  const T r = p / denom;
  const perifocal_basis<T> pq(el);
  const T sf = sin(el.f), vfac = sqrt(GM / p);
  cartesian_state<T> s;
  s.r = (r * cf) * pq.P + (r * sf) * pq.Q;
  s.v = (-vfac * sf) * pq.P + (vfac * (el.e + cf)) * pq.Q;
  return s;
}

/// Osculating elements of a state about GM (see the header for conventions).
///
/// Throws invalid_input for GM <= 0, a non-finite state, or r = 0; an orbit
/// with zero angular momentum (radial motion) has no plane and also throws.
template <class T>
orbital_elements<T> elements_from_state(const vec3<T>& r, const vec3<T>& v, T GM) {
  using std::sqrt, std::atan2, std::hypot;
  constexpr const char* where = "elements_from_state";
  detail::check_gm(where, GM);
  detail::check_state(where, r, v);
  const vec3<T> h = r.cross(v);
  const T h2 = h.squaredNorm();
  detail::require(h2 > T(0), where, "|r x v|", sqrt(h2), "must be > 0 (radial orbits have no orbital plane)");
  const T hn = sqrt(h2);
  const T rn = r.norm();
  const vec3<T> e_vec = v.cross(h) / GM - r / rn;
  orbital_elements<T> el;
  el.e = e_vec.norm();
  const T p = h2 / GM;
  el.a = p / ((T(1) - el.e) * (T(1) + el.e));  // +-inf for an exact parabola
  const T hxy = hypot(h.x(), h.y());
  el.inc = atan2(hxy, h.z());
  vec3<T> n(T(1), T(0), T(0));
  if (hxy > T(0)) {
    n = vec3<T>(-h.y(), h.x(), T(0)) / hxy;
    el.Omega = detail::wrap_two_pi(atan2(n.y(), n.x()));
  }
  const vec3<T> m = (h / hn).cross(n);
  const T u = atan2(r.dot(m), r.dot(n));  // argument of latitude
  if (el.e > T(0)) el.omega = detail::wrap_two_pi(atan2(e_vec.dot(m), e_vec.dot(n)));
  el.f = detail::wrap_pi(u - el.omega);
  return el;
}

/// Overload taking a cartesian_state.
template <class T>
orbital_elements<T> elements_from_state(const cartesian_state<T>& s, T GM) {
  return elements_from_state(s.r, s.v, GM);
}

KEELER_NAMESPACE_END
