// keeler/systems/fixed_orbits.hpp — planets on fixed Keplerian orbits,
// evaluated analytically at any time, as the body field seen by test
// particles in the heliocentric frame.
//
// The paper's setup (Chiang et al. 2009, Step 1-2): one planet on a fixed
// ellipse. Each planet moves on its two-body orbit about G (M_star + m)
// (exactly the motion of a lone planet; with several planets their mutual
// perturbations are ignored), evaluated through its mean anomaly from a
// piecewise-polynomial table of the exact solution. The field puts the star
// at the origin, at rest; the frame's acceleration (the star's) is
// sum_j G m_j r_j / r_j^3, whose negative is the indirect term; there is no
// drift Kepler term (kepler_gm = 0), so point_mass_gravity gives the full
// heliocentric acceleration. Hill radii (m / 3 M_star)^(1/3) a_j use the
// planets' fixed semimajor axes.
//
// The table (systems/detail/piecewise_table.hpp): the orbit's period is cut
// into S equal pieces of mean anomaly; on each, every component (x, y, z,
// 1/r^3 and vx, vy, vz) is the degree-7 Chebyshev interpolant at the
// Chebyshev nodes of the exact Kepler solution, stored in the power basis of
// the piece's variable u in [-1, 1], so that an evaluation is one Horner sum
// of fused multiply-adds and no trigonometry.
// S starts at 64 and doubles until the table matches the exact solution
// between the nodes to table_tolerance (1e-14, relative to |r|, |v| and
// r^-3) at every piece (64 pieces at e = 0.123, 256 at 0.5, 2048 at 0.8,
// 4096 at 0.9; at most max_segments = 2^14, enough for e = 0.95;
// table_error() says what was reached). The exact samples are computed in
// long double, from a root of Kepler's equation found in double and refined
// (see exact_state).
#pragma once

#include <keeler/core/anomaly.hpp>
#include <keeler/core/body_field.hpp>
#include <keeler/core/config.hpp>
#include <keeler/core/detail/lane_select.hpp>
#include <keeler/core/elements.hpp>
#include <keeler/core/error.hpp>
#include <keeler/systems/detail/piecewise_table.hpp>
#include <keeler/systems/planetary_system.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

KEELER_NAMESPACE_BEGIN

namespace detail {
/// The revision of the planets' tables (fixed orbits, and planet_ephemeris,
/// whose lone planet is a fixed orbit), part of the checkpoint fingerprint
/// of an integrator that reads planets from a table: 2 since the exact
/// samples solve Kepler's equation in double and refine it in long double,
/// and a lone planet_ephemeris planet is its exact orbit (values differ
/// from revision 1 by round-off; CHANGELOG.md).
inline constexpr int planet_table_revision = 2;
}  // namespace detail

/// A star and planets on fixed Keplerian orbits (heliocentric); a planetary
/// system that gives the bodies at any time (concept ephemeris).
template <class T = double>
class fixed_orbit_planets {
 public:
  using scalar_type = T;
  static constexpr std::size_t table_degree = detail::piecewise_table<T>::degree;
  static constexpr std::size_t max_segments = std::size_t(1) << 14;
  static constexpr double table_tolerance = 1e-14;

  /// The planets' heliocentric states are theirs at time t0.
  fixed_orbit_planets(T gm_star, std::vector<massive_body<T>> planets, T t0 = T(0))
      : gm_star_(gm_star), planets_(std::move(planets)), t0_(t0) {
    constexpr const char* where = "fixed_orbit_planets";
    detail::check_system_args(where, gm_star, planets_);
    detail::require_finite(where, "t0", t0);
    for (const auto& p : planets_) {
      const auto el = elements_from_state(p.heliocentric, gm_star + p.gm);
      detail::require(el.e < T(1), where, "planet e", el.e, "must be < 1 (a bound orbit)");
      hill_.push_back(el.a * std::cbrt(p.gm / (T(3) * gm_star)));
      // The orbit in the perifocal frame: r = a (cos E - e) P + a sqrt(1-e^2) sin E Q.
      orbit o;
      o.a = el.a, o.e = el.e, o.s = std::sqrt((T(1) - el.e) * (T(1) + el.e));
      o.n = std::sqrt((gm_star + p.gm) / (el.a * el.a * el.a));
      o.m0 = el.mean_anomaly();
      const perifocal_basis<T> pq(el);
      o.P = pq.P, o.Q = pq.Q;
      for (o.segments = 64;; o.segments *= 2) {
        build_table(o);
        if (o.error <= T(table_tolerance) || o.segments >= max_segments) break;
      }
      orbits_.push_back(std::move(o));
    }
  }

  T gm_star() const noexcept { return gm_star_; }
  std::size_t planets() const noexcept { return planets_.size(); }
  /// GM of planet j and its Hill radius (m / 3 M_star)^(1/3) a.
  T planet_gm(std::size_t j) const { return planets_[j].gm; }
  T planet_hill_radius(std::size_t j) const { return hill_[j]; }
  /// The planets as given (heliocentric at t0).
  const std::vector<massive_body<T>>& initial_planets() const noexcept { return planets_; }
  T t0() const noexcept { return t0_; }
  /// Fixed orbits are defined at every time.
  bool covers(T, T) const noexcept { return true; }
  /// Pieces per orbit of planet j's table, and the table's largest relative
  /// difference from the exact solution between the nodes.
  std::size_t table_segments(std::size_t j) const { return orbits_[j].segments; }
  T table_error(std::size_t j) const { return orbits_[j].error; }

  /// Fills out with the field at time t (star = body 0 at the origin).
  void field_at(T t, body_field_storage<T>& out) const {
    const std::size_t nb = planets_.size() + 1;
    out.position.resize(nb);
    out.velocity.resize(nb);
    out.gm.resize(nb);
    out.hill.resize(nb);
    out.position[0] = out.velocity[0] = vec3<T>::Zero();
    out.gm[0] = gm_star_;
    out.hill[0] = T(0);
    out.kepler_gm = T(0);
    out.frame_acceleration = vec3<T>::Zero();
    for (std::size_t j = 0; j < planets_.size(); ++j) {
      T u;
      const std::size_t seg = locate(orbits_[j], t, u);
      const auto r = orbits_[j].table.position(seg, u);
      const auto v = orbits_[j].table.velocity(seg, u);
      out.position[j + 1] = vec3<T>(r[0], r[1], r[2]);
      out.velocity[j + 1] = vec3<T>(v[0], v[1], v[2]);
      out.gm[j + 1] = planets_[j].gm;
      out.hill[j + 1] = hill_[j];
      // The star's acceleration G m r / r^3, with 1/r^3 from the table.
      out.frame_acceleration += (planets_[j].gm * r[3]) * out.position[j + 1];
    }
  }

  /// Planet j's position and 1/r^3 at n times t[l] (structure of arrays):
  /// field_at for integrators whose particles each keep their own time (the
  /// lanes of Bulirsch-Stoer). The same table and Horner sum as field_at,
  /// positions only, eight times at once so that their Horner chains overlap.
  void planet_positions(std::size_t j, std::size_t n, const T* __restrict t, T* __restrict x, T* __restrict y,
                        T* __restrict z, T* __restrict inv_r3) const {
    constexpr std::size_t B = 8;
    const orbit& o = orbits_[j];
    std::int32_t seg[B];
    T u[B];
    std::size_t l0 = 0;
    for (; l0 + B <= n; l0 += B) {
      locate<B>(o, t + l0, seg, u);
      o.table.template positions<B>(seg, u, x + l0, y + l0, z + l0, inv_r3 + l0);
    }
    for (; l0 < n; ++l0) {
      locate<1>(o, t + l0, seg, u);
      o.table.template positions<1>(seg, u, x + l0, y + l0, z + l0, inv_r3 + l0);
    }
  }

 private:
  struct orbit {
    T a, e, s, n, m0;
    vec3<T> P, Q;
    std::size_t segments = 0;
    T error = T(0);
    detail::piecewise_table<T> table;
  };

  // The pieces of B times t[l] and the variable u in [-1, 1] within each:
  // w = M / (2 pi) mod 1 in piece units (multiplications only). One loop
  // that vectorizes with AVX2 as with AVX-512: the piece is found as a
  // double (lane_floor, not std::floor, and the orbit's numbers in locals,
  // not loads that might alias the outputs) and converted to int32 (AVX2
  // converts doubles to 32-bit integers in vector registers, not to 64-bit
  // ones); segments <= max_segments.
  template <std::size_t B>
  void locate(const orbit& o, const T* __restrict t, std::int32_t* __restrict seg, T* __restrict u) const {
    constexpr T inv_two_pi = T(1) / (T(2) * std::numbers::pi_v<T>);
    const T pieces = T(o.segments), last = T(o.segments - 1), m0 = o.m0, n = o.n, t0 = t0_;
#pragma GCC unroll 1                       // a loop for the vectorizer, not eight scalar copies
    for (std::size_t l = 0; l < B; ++l) {  // vectorizes: x86-64-v3, x86-64-v4
      const T turns = (m0 + n * (t[l] - t0)) * inv_two_pi;
      const T w = (turns - detail::lane_floor(turns)) * pieces;  // in [0, pieces]
      const T f = detail::lane_floor(w);
      const T s = detail::lane_select(f < last, f, last);  // a NaN time: the last piece
      u[l] = T(2) * (w - s) - T(1);
      seg[l] = std::int32_t(s);
    }
  }
  std::size_t locate(const orbit& o, T t, T& u) const {
    std::int32_t seg;
    locate<1>(o, &t, &seg, &u);
    return std::size_t(seg);
  }

  // sin x and cos x in long double for |x| below a few turns, reduced here
  // to |r| <= pi/4 by quarter turns: glibc's long double sine and cosine
  // reduce anything larger by their multi-precision path, which took most of
  // the table's time. pi/2 = hi + lo with hi its double value, so that k hi
  // is exact in long double for |k| < 2^11.
  static void sincos_small_turns(long double x, long double& s, long double& c) {
    using L = long double;
    constexpr L hi = L(std::numbers::pi / 2), lo = std::numbers::pi_v<L> / 2 - hi;
    const L k = L(std::nearbyint(double(x) * (2 / std::numbers::pi)));  // in double: nearbyintl is slow
    const L r = (x - k * hi) - k * lo;
    const L sr = std::sin(r), cr = std::cos(r);
    switch (((long(k) % 4) + 4) % 4) {
      case 0:
        s = sr, c = cr;
        break;
      case 1:
        s = cr, c = -sr;
        break;
      case 2:
        s = -sr, c = -cr;
        break;
      default:
        s = -cr, c = sr;
        break;
    }
  }

  // The exact state at mean anomaly m (Kepler's equation, bracketed solver):
  // x, y, z, 1/r^3, vx, vy, vz, 0. In long double, with m formed in long
  // double from the piece and u: near periapsis of an eccentric orbit the
  // state amplifies an error in M by v / (n r) (15 at e = 0.8), and M = 2 pi
  // rounded to double would put every node and check point off by ~2e-14,
  // a floor below which no table could be checked (seen with Clang at e =
  // 0.8; GCC's rounding happened to pass). The runtime conditioning of
  // t -> M is the caller's (fixed_orbits.test.cpp states it).
  static typename detail::piecewise_table<T>::sample exact_state(const orbit& o, long double m) {
    using L = long double;
    const L e = L(o.e), a = L(o.a);
    // The root in double first, then one Newton step in long double from it:
    // it squares the error, ~1e-16 to ~1e-32, below long double's epsilon;
    // sin and cos follow the step to first order (the rest is ~1e-32 too).
    L E = L(eccentric_from_mean<double>(double(m), double(o.e)));
    L se, ce;
    sincos_small_turns(E, se, ce);
    const L e_minus_sin = std::abs(E) < L(0.5) ? detail::x_minus_sin_x(E) : E - se;
    const L step = -((L(1) - e) * E + e * e_minus_sin - m) / (L(1) - e * ce);
    E += step;
    const L s0 = se;
    se += ce * step, ce -= s0 * step;
    const L edot = L(o.n) / (L(1) - e * ce);
    const L s = std::sqrt((L(1) - e) * (L(1) + e));
    L r[3], v[3];
    for (int q = 0; q < 3; ++q) {
      r[q] = a * (ce - e) * L(o.P[q]) + a * s * se * L(o.Q[q]);
      v[q] = -a * se * edot * L(o.P[q]) + a * s * ce * edot * L(o.Q[q]);
    }
    const L rn = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    return {T(r[0]), T(r[1]), T(r[2]), T(L(1) / (rn * rn * rn)), T(v[0]), T(v[1]), T(v[2]), T(0)};
  }

  // Every piece from the exact solution at its nodes; then the largest
  // relative difference from the exact solution at points between the nodes.
  static void build_table(orbit& o) {
    using table_t = detail::piecewise_table<T>;
    const long double h = 2 * std::numbers::pi_v<long double> / (long double)o.segments;
    auto mean_anomaly = [&](std::size_t seg, T u) { return ((long double)seg + ((long double)u + 1) / 2) * h; };
    o.table.clear();
    o.table.reserve(o.segments);
    o.error = T(0);
    for (std::size_t seg = 0; seg < o.segments; ++seg) {
      std::array<typename table_t::sample, table_t::coefficients> at;
      for (std::size_t k = 0; k < table_t::coefficients; ++k)
        at[k] = exact_state(o, mean_anomaly(seg, table_t::node(k)));
      o.table.append(at);
      for (const double u : table_t::check_points)
        o.error = std::max(o.error, o.table.difference(seg, T(u), exact_state(o, mean_anomaly(seg, T(u)))));
    }
  }

  T gm_star_;
  std::vector<massive_body<T>> planets_;
  std::vector<T> hill_;
  std::vector<orbit> orbits_;
  T t0_;
};

KEELER_NAMESPACE_END
