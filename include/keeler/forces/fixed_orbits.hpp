// keeler/forces/fixed_orbits.hpp — planets on fixed Keplerian orbits,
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
// The table: the orbit's period is cut into S equal pieces of mean anomaly;
// on each, every component (x, y, z, 1/r^3 and vx, vy, vz) is the degree-7
// Chebyshev interpolant at the Chebyshev nodes of the exact Kepler solution,
// stored in the power basis of the piece's variable u in [-1, 1], so that an
// evaluation is one Horner sum of fused multiply-adds and no trigonometry.
// S starts at 64 and doubles until the table matches the exact solution
// between the nodes to table_tolerance (1e-14, relative to |r|, |v| and
// r^-3) at every piece (S = 128 for e <~ 0.3; more pieces for eccentric
// planets: 256 at e = 0.5, 4096 at e = 0.8; at most max_segments = 2^14,
// which leaves ~1e-13 at e = 0.9; table_error() says what was reached).
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/elements.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/anomaly.hpp>
#include <keeler/forces/force.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <type_traits>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// A star and planets on fixed Keplerian orbits (heliocentric).
template <class T = double>
class fixed_orbit_planets {
 public:
  static constexpr std::size_t table_degree = 7;
  static constexpr std::size_t max_segments = std::size_t(1) << 14;
  static constexpr double table_tolerance = 1e-14;

  fixed_orbit_planets(T gm_star, std::vector<massive_body<T>> planets, T t0 = T(0))
      : gm_star_(gm_star), planets_(std::move(planets)), t0_(t0) {
    detail::require(gm_star > T(0), "fixed_orbit_planets", "gm_star", gm_star, "must be > 0");
    for (const auto& p : planets_) {
      detail::require(p.gm >= T(0), "fixed_orbit_planets", "planet gm", p.gm, "must be >= 0");
      const auto el = elements_from_state(p.heliocentric, gm_star + p.gm);
      detail::require(el.e < T(1), "fixed_orbit_planets", "planet e", el.e, "must be < 1 (a bound orbit)");
      hill_.push_back(el.a * std::cbrt(p.gm / (T(3) * gm_star)));
      // The orbit in the perifocal frame: r = a (cos E - e) P + a sqrt(1-e^2) sin E Q.
      orbit o;
      o.a = el.a, o.e = el.e, o.s = std::sqrt((T(1) - el.e) * (T(1) + el.e));
      o.n = std::sqrt((gm_star + p.gm) / (el.a * el.a * el.a));
      o.m0 = el.mean_anomaly();
      const T cO = std::cos(el.Omega), sO = std::sin(el.Omega), cw = std::cos(el.omega),
              sw = std::sin(el.omega), ci = std::cos(el.inc), si = std::sin(el.inc);
      o.P = vec3<T>(cO * cw - sO * sw * ci, sO * cw + cO * sw * ci, sw * si);
      o.Q = vec3<T>(-cO * sw - sO * cw * ci, -sO * sw + cO * cw * ci, cw * si);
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
      const auto r = horner(&orbits_[j].pos[seg * coefficients * 4], u);
      const auto v = horner(&orbits_[j].vel[seg * coefficients * 4], u);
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
  void planet_positions(std::size_t j, std::size_t n, const T* __restrict t, T* __restrict x,
                        T* __restrict y, T* __restrict z, T* __restrict inv_r3) const {
    constexpr std::size_t B = 8;
    const orbit& o = orbits_[j];
    std::size_t l0 = 0;
    for (; l0 + B <= n; l0 += B) horner_block<B>(o, t + l0, x + l0, y + l0, z + l0, inv_r3 + l0);
    for (; l0 < n; ++l0) horner_block<1>(o, t + l0, x + l0, y + l0, z + l0, inv_r3 + l0);
  }

 private:
  static constexpr std::size_t coefficients = table_degree + 1;
  using four = Eigen::Array<T, 4, 1>;

  struct orbit {
    T a, e, s, n, m0;
    vec3<T> P, Q;
    std::size_t segments = 0;
    T error = T(0);
    std::vector<T> pos;  // [segment][power of u][x, y, z, 1/r^3]
    std::vector<T> vel;  // [segment][power of u][vx, vy, vz, 0]
  };

  // The piece of time t and the variable u in [-1, 1] within it:
  // w = M / (2 pi) mod 1 in piece units (multiplications only).
  std::size_t locate(const orbit& o, T t, T& u) const {
    constexpr T inv_two_pi = T(1) / (T(2) * std::numbers::pi_v<T>);
    const T turns = (o.m0 + o.n * (t - t0_)) * inv_two_pi;
    const T w = (turns - std::floor(turns)) * T(o.segments);
    std::size_t seg = std::size_t(w);
    if (seg >= o.segments) seg = o.segments - 1;
    u = T(2) * (w - T(seg)) - T(1);
    return seg;
  }

  static four horner(const T* c, T u) {
    four v = Eigen::Map<const four>(c + table_degree * 4);
    for (std::size_t i = table_degree; i-- > 0;) v = v * u + Eigen::Map<const four>(c + i * 4);
    return v;
  }

  // B times at once, the loops with constant trip counts, so that the B
  // Horner chains stay in registers and overlap.
  template <std::size_t B>
  void horner_block(const orbit& o, const T* t, T* x, T* y, T* z, T* inv_r3) const {
    const T* c[B];
    T u[B];
    four v[B];
    for (std::size_t l = 0; l < B; ++l) {
      c[l] = &o.pos[locate(o, t[l], u[l]) * coefficients * 4];
      v[l] = Eigen::Map<const four>(c[l] + table_degree * 4);
    }
    for (std::size_t i = table_degree; i-- > 0;) {
#pragma GCC unroll 16
      for (std::size_t l = 0; l < B; ++l) v[l] = v[l] * u[l] + Eigen::Map<const four>(c[l] + i * 4);
    }
    for (std::size_t l = 0; l < B; ++l) x[l] = v[l][0], y[l] = v[l][1], z[l] = v[l][2], inv_r3[l] = v[l][3];
  }

  // The exact state at mean anomaly m (Kepler's equation, bracketed solver):
  // x, y, z, 1/r^3, vx, vy, vz, 0.
  static void exact_state(const orbit& o, T m, T (&out)[8]) {
    const T E = eccentric_from_mean(m, o.e);
    const T se = std::sin(E), ce = std::cos(E);
    const T edot = o.n / (T(1) - o.e * ce);
    const vec3<T> r = (o.a * (ce - o.e)) * o.P + (o.a * o.s * se) * o.Q;
    const vec3<T> v = (-o.a * se * edot) * o.P + (o.a * o.s * ce * edot) * o.Q;
    for (int q = 0; q < 3; ++q) out[q] = r[q], out[q + 4] = v[q];
    const T rn = r.norm();
    out[3] = T(1) / (rn * rn * rn);
    out[7] = T(0);
  }

  // Per piece: the Chebyshev coefficients of the interpolant at the
  // Chebyshev nodes (a discrete cosine transform), then its coefficients in
  // the power basis of u, sum_n c_n T_n(u) = sum_k a_k u^k (accumulated in
  // long double; the c_n fall fast enough that the a_k carry no more
  // rounding than the Chebyshev sum would). Then the largest relative
  // difference from the exact solution at points between the nodes.
  static void build_table(orbit& o) {
    constexpr T pi = std::numbers::pi_v<T>;
    constexpr std::size_t N = coefficients;
    // Power-basis coefficients of T_0 .. T_{N-1}: T_{n+1} = 2 u T_n - T_{n-1}.
    std::array<std::array<long double, N>, N> P{};
    P[0][0] = 1;
    P[1][1] = 1;
    for (std::size_t n = 1; n + 1 < N; ++n)
      for (std::size_t k = 0; k < N; ++k) P[n + 1][k] = (k > 0 ? 2 * P[n][k - 1] : 0) - P[n - 1][k];
    const T h = T(2) * pi / T(o.segments);
    o.pos.assign(o.segments * N * 4, T(0));
    o.vel.assign(o.segments * N * 4, T(0));
    std::array<std::array<T, 8>, N> f{};
    std::array<std::array<long double, 8>, N> cheb{};
    std::array<std::array<long double, N>, N> dct{};  // (2 - [i = 0]) / N cos(pi i (k + 1/2) / N)
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t k = 0; k < N; ++k)
        dct[i][k] = (i == 0 ? 1.0L : 2.0L) / (long double)N *
                    std::cos(std::numbers::pi_v<long double> * (long double)i * ((long double)k + 0.5L) / (long double)N);
    o.error = T(0);
    for (std::size_t seg = 0; seg < o.segments; ++seg) {
      for (std::size_t k = 0; k < N; ++k) {
        const T x = std::cos(pi * (T(k) + T(0.5)) / T(N));  // node in [-1, 1]
        T v[8];
        exact_state(o, T(seg) * h + (x + T(1)) * T(0.5) * h, v);
        for (std::size_t q = 0; q < 8; ++q) f[k][q] = v[q];
      }
      for (std::size_t i = 0; i < N; ++i)
        for (std::size_t q = 0; q < 8; ++q) {
          long double sum = 0;
          for (std::size_t k = 0; k < N; ++k) sum += (long double)f[k][q] * dct[i][k];
          cheb[i][q] = sum;
        }
      for (std::size_t k = 0; k < N; ++k)
        for (std::size_t q = 0; q < 8; ++q) {
          long double a = 0;
          for (std::size_t n = 0; n < N; ++n) a += cheb[n][q] * P[n][k];
          (q < 4 ? o.pos : o.vel)[(seg * N + k) * 4 + q % 4] = T(a);
        }
      // Check between the nodes and at the ends.
      for (const T u : {T(-1), T(-0.9), T(-0.5), T(0), T(0.35), T(0.8), T(0.97), T(1)}) {
        T ex[8];
        exact_state(o, T(seg) * h + (u + T(1)) * T(0.5) * h, ex);
        const four r = horner(&o.pos[seg * N * 4], u), v = horner(&o.vel[seg * N * 4], u);
        const T rn = std::sqrt(ex[0] * ex[0] + ex[1] * ex[1] + ex[2] * ex[2]);
        const T vn = std::sqrt(ex[4] * ex[4] + ex[5] * ex[5] + ex[6] * ex[6]);
        for (int q = 0; q < 3; ++q)
          o.error = std::max({o.error, std::abs(r[q] - ex[q]) / rn, std::abs(v[q] - ex[q + 4]) / vn});
        o.error = std::max(o.error, std::abs(r[3] - ex[3]) / ex[3]);
      }
    }
  }

  T gm_star_;
  std::vector<massive_body<T>> planets_;
  std::vector<T> hill_;
  std::vector<orbit> orbits_;
  T t0_;
};

KEELER_NAMESPACE_END
