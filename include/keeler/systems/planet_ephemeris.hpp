// keeler/systems/planet_ephemeris.hpp — planets that move under their
// mutual gravity, integrated once and tabulated, so that test particles can
// see them at any time (an ephemeris: systems/planetary_system.hpp).
//
// The star and planets (nbody_planets) are integrated as an N-body problem
// of point masses in the barycentric frame,
//   r_i'' = sum_{k != i} G m_k (r_k - r_i) / |r_k - r_i|^3,
// with the 8th-order Runge-Kutta-Fehlberg method (Fehlberg 1968; Boost.Odeint's
// runge_kutta_fehlberg78) at fixed steps. A star with one planet is the
// two-body problem instead: the ephemeris is then the planet's exact Kepler
// orbit about G (M + m) (fixed_orbit_planets, one orbit tabulated), known
// at every time, and nothing is integrated, tabulated in time or extended;
// the rest of this comment is about two or more planets. Time is cut into pieces of equal
// length L anchored at the epoch; on each piece the integration steps exactly
// through the 8 Chebyshev nodes of the piece, where it samples every planet's
// heliocentric position, velocity and 1/r^3, and through 8 check points
// between them; each planet's piece is the degree-7 interpolant at the nodes
// (systems/detail/piecewise_table.hpp, as for fixed orbits). L starts at
// (shortest orbital time scale) / pieces_per_orbit and halves until the
// table matches the integration at the check points to `tolerance` (1e-14
// relative to |r|, |v| and r^-3; 64 pieces suffice for Jupiter-Saturn and
// for the Fomalhaut planets). The integration's own step is at most
// (shortest time scale) / steps_per_orbit, the time scale of planet j being
// P_j (1 - e_j)^(3/2) (its periapsis passage), so that its truncation error
// per step stays below round-off (tests/systems/planet_ephemeris.test.cpp
// measures what that gives: energy and angular momentum, and a run at half
// the step).
//
// The span grows on demand (extend): the integration goes on from the
// state it reached at either end, so a table extended in parts is bitwise the
// table built at once. Memory: 64 doubles per planet per piece for positions
// and velocities (512 bytes), ~32 KB per planet per orbit at 64 pieces.
#pragma once

#include <keeler/core/body_field.hpp>
#include <keeler/core/config.hpp>
#include <keeler/core/detail/lane_select.hpp>
#include <keeler/core/elements.hpp>
#include <keeler/core/error.hpp>
#include <keeler/systems/detail/piecewise_table.hpp>
#include <keeler/systems/fixed_orbits.hpp>
#include <keeler/systems/planetary_system.hpp>

#include <boost/numeric/odeint/stepper/runge_kutta_fehlberg78.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// Options of planet_ephemeris (see the header).
template <class T = double>
struct planet_ephemeris_options {
  T tolerance = T(1e-14);             ///< table vs integration at the check points
  std::size_t pieces_per_orbit = 64;  ///< first try; doubled until tolerance
  std::size_t max_pieces_per_orbit = 4096;
  std::size_t steps_per_orbit = 400;  ///< integration steps per shortest time scale (at least)
};

/// Planets integrated under their mutual gravity and tabulated (see the header).
///
///   keeler::planet_ephemeris<> eph(keeler::nbody_planets<>(gm_sun, {{gm_j, jupiter}, {gm_s, saturn}}),
///                                  0.0, 1e4);
///   keeler::bulirsch_stoer bs(eph, {.eps_rel = 1e-10});
template <class T = double>
class planet_ephemeris {
 public:
  using scalar_type = T;
  using table_t = detail::piecewise_table<T>;

  planet_ephemeris(nbody_planets<T> system, T t_begin, T t_end, planet_ephemeris_options<T> options = {})
      : system_(std::move(system)), opt_(options) {
    constexpr const char* where = "planet_ephemeris";
    detail::require_finite(where, "t_begin", t_begin);
    detail::require_finite(where, "t_end", t_end);
    detail::require(t_end >= t_begin, where, "t_end", t_end, "must be >= t_begin");
    detail::require(options.tolerance > T(0), where, "tolerance", options.tolerance, "must be > 0");
    detail::require(options.pieces_per_orbit >= 1, where, "pieces_per_orbit", options.pieces_per_orbit, "must be >= 1");
    detail::require(options.steps_per_orbit >= 1, where, "steps_per_orbit", options.steps_per_orbit, "must be >= 1");
    // The shortest time scale: each planet's period about G (M + m) times
    // (1 - e)^(3/2), the duration of its periapsis passage.
    tau_ = std::numeric_limits<T>::infinity();
    for (std::size_t j = 0; j < system_.planets(); ++j) {
      const auto& p = system_.planet(j);
      const auto el = elements_from_state(p.heliocentric, system_.gm_star() + p.gm);
      detail::require(el.e < T(1), where, "planet e", el.e,
                      "must be < 1 (planet " + std::to_string(j + 1) + " is not bound to the star)");
      const T period = T(2) * std::numbers::pi_v<T> * std::sqrt(el.a * el.a * el.a / (system_.gm_star() + p.gm));
      tau_ = std::min(tau_, period * std::pow((T(1) - el.e), T(1.5)));
    }
    if (system_.planets() == 0) tau_ = T(1);  // nothing moves; any piece length will do
    if (system_.planets() == 1) {
      const auto& p = system_.planet(0);
      exact_.emplace(system_.gm_star(), std::vector<massive_body<T>>{{p.gm, p.heliocentric}}, system_.epoch());
      return;
    }
    for (std::size_t per = opt_.pieces_per_orbit;; per *= 2) {
      build(per, t_begin, t_end);
      if (error_ <= opt_.tolerance || per >= opt_.max_pieces_per_orbit) break;
    }
  }

  // ---- the ephemeris interface (systems/planetary_system.hpp) ----
  T gm_star() const noexcept { return system_.gm_star(); }
  std::size_t planets() const noexcept { return system_.planets(); }
  T planet_gm(std::size_t j) const { return system_.planet_gm(j); }
  /// Whether [min(t0, t1), max(t0, t1)] lies within the tabulated span
  /// (one planet: always).
  bool covers(T t0, T t1) const noexcept { return std::min(t0, t1) >= t_begin() && std::max(t0, t1) <= t_end(); }
  /// Whether this is the exact two-body orbit of a lone planet.
  bool exact_two_body() const noexcept { return exact_.has_value(); }

  /// The bodies at t, heliocentric (star = body 0 at the origin); Hill
  /// radii from each planet's osculating semimajor axis at t.
  void field_at(T t, body_field_storage<T>& out) const {
    if (exact_) return exact_->field_at(t, out);
    const std::size_t nb = planets() + 1;
    out.position.resize(nb), out.velocity.resize(nb), out.gm.resize(nb), out.hill.resize(nb);
    out.position[0] = out.velocity[0] = vec3<T>::Zero();
    out.gm[0] = gm_star();
    out.hill[0] = T(0);
    out.kepler_gm = T(0);
    out.frame_acceleration = vec3<T>::Zero();
    T u;
    const std::size_t piece = locate(t, u);
    for (std::size_t j = 0; j < planets(); ++j) {
      const auto r = tables_[j].position(piece, u), v = tables_[j].velocity(piece, u);
      out.position[j + 1] = vec3<T>(r[0], r[1], r[2]);
      out.velocity[j + 1] = vec3<T>(v[0], v[1], v[2]);
      out.gm[j + 1] = planet_gm(j);
      out.hill[j + 1] = detail::hill_radius(gm_star(), planet_gm(j), out.position[j + 1], out.velocity[j + 1]);
      out.frame_acceleration += (planet_gm(j) * r[3]) * out.position[j + 1];
    }
  }

  /// Planet j's position and 1/r^3 at n times t[l], eight at a time.
  void planet_positions(std::size_t j, std::size_t n, const T* __restrict t, T* __restrict x, T* __restrict y,
                        T* __restrict z, T* __restrict inv_r3) const {
    if (exact_) return exact_->planet_positions(j, n, t, x, y, z, inv_r3);
    constexpr std::size_t B = 8;
    std::int32_t piece[B];
    T u[B];
    std::size_t l0 = 0;
    for (; l0 + B <= n; l0 += B) {
      locate<B>(t + l0, piece, u);
      tables_[j].template positions<B>(piece, u, x + l0, y + l0, z + l0, inv_r3 + l0);
    }
    for (; l0 < n; ++l0) {
      locate<1>(t + l0, piece, u);
      tables_[j].template positions<1>(piece, u, x + l0, y + l0, z + l0, inv_r3 + l0);
    }
  }

  // ---- the table (one planet: none; its orbit's table is fixed_orbit_planets') ----
  T t_begin() const noexcept {
    return exact_ ? -std::numeric_limits<T>::infinity() : system_.epoch() + T(k_min_) * length_;
  }
  T t_end() const noexcept {
    return exact_ ? std::numeric_limits<T>::infinity() : system_.epoch() + T(k_max_) * length_;
  }
  T piece_length() const noexcept { return length_; }
  std::size_t pieces() const noexcept { return std::size_t(k_max_ - k_min_); }
  /// The table's largest relative difference from the integration at the
  /// check points between its nodes.
  T table_error() const noexcept { return exact_ ? exact_->table_error(0) : error_; }
  /// The integration's step bound (yr).
  T max_step() const noexcept { return tau_ / T(opt_.steps_per_orbit); }
  const nbody_planets<T>& initial() const noexcept { return system_; }
  std::size_t bytes() const noexcept {
    std::size_t b = 0;
    for (const auto& t : tables_) b += t.bytes();
    return b;
  }

  /// Grows the span to cover [min(t0, t1), max(t0, t1)], integrating on from
  /// the state reached at either end.
  void extend(T t0, T t1) {
    detail::require_finite("planet_ephemeris::extend", "t0", t0);
    detail::require_finite("planet_ephemeris::extend", "t1", t1);
    if (exact_) return;  // known at every time
    const long lo = piece_index_floor(std::min(t0, t1)), hi = piece_index_ceil(std::max(t0, t1));
    const long count = std::max(hi, k_max_) - std::min(lo, k_min_);
    detail::require(count < 2147483647L, "planet_ephemeris::extend", "pieces", double(count),
                    "must be < 2^31 (the span [t0, t1] over the piece length)");
    if (hi > k_max_) {
      for (long k = k_max_; k < hi; ++k) integrate_piece(forward_, k, +1, tables_);
      k_max_ = hi;
    }
    if (lo < k_min_) {
      std::vector<table_t> fresh(planets());
      for (long k = k_min_ - 1; k >= lo; --k) integrate_piece(backward_, k, -1, fresh);
      // fresh holds pieces k_min - 1, k_min - 2, ..., lo: put them first, in time order.
      for (std::size_t j = 0; j < planets(); ++j) {
        table_t joined;
        joined.reserve(fresh[j].pieces() + tables_[j].pieces());
        for (std::size_t p = fresh[j].pieces(); p-- > 0;) joined.append_piece(fresh[j], p);
        for (std::size_t p = 0; p < tables_[j].pieces(); ++p) joined.append_piece(tables_[j], p);
        tables_[j] = std::move(joined);
      }
      k_min_ = lo;
    }
  }

 private:
  using state = std::vector<T>;  // barycentric r_0..r_N, v_0..v_N
  using stepper = boost::numeric::odeint::runge_kutta_fehlberg78<state>;

  struct integration_end {
    state y;
    T t;
  };

  long piece_index_floor(T t) const { return long(std::floor((t - system_.epoch()) / length_)); }
  long piece_index_ceil(T t) const { return long(std::ceil((t - system_.epoch()) / length_)); }

  // The pieces of B times t[l] and u in [-1, 1] within each (clamped to
  // the table). One loop that vectorizes with AVX2 as with AVX-512: the
  // piece is found as a double (lane_floor, not std::floor; exact, an
  // integer) and converted to int32 (AVX2 converts doubles to 32-bit
  // integers in vector registers, not to 64-bit ones; extend() keeps the
  // count of pieces below 2^31).
  template <std::size_t B>
  void locate(const T* __restrict t, std::int32_t* __restrict piece, T* __restrict u) const {
    const T first = T(k_min_), last = T(k_max_ - 1), epoch = system_.epoch(), length = length_;
#pragma GCC unroll 1                       // a loop for the vectorizer, not eight scalar copies
    for (std::size_t l = 0; l < B; ++l) {  // vectorizes: x86-64-v3, x86-64-v4
      const T w = (t[l] - epoch) / length;
      const T f = detail::lane_floor(w);
      const T k = detail::lane_select(f < first, first, detail::lane_select(f < last, f, last));  // NaN: last
      u[l] = T(2) * (w - k) - T(1);
      piece[l] = std::int32_t(k - first);
    }
  }
  std::size_t locate(T t, T& u) const {
    std::int32_t piece;
    locate<1>(&t, &piece, &u);
    return std::size_t(piece);
  }

  // d/dt of the barycentric N-body state.
  struct derivative {
    const std::vector<T>* gm;
    void operator()(const state& y, state& dy, T) const {
      const std::size_t nb = gm->size(), off = 3 * nb;
      for (std::size_t q = 0; q < off; ++q) dy[q] = y[off + q];
      for (std::size_t q = off; q < 2 * off; ++q) dy[q] = T(0);
      for (std::size_t i = 0; i < nb; ++i)
        for (std::size_t k = i + 1; k < nb; ++k) {
          const T dx = y[3 * k] - y[3 * i], dy_ = y[3 * k + 1] - y[3 * i + 1], dz = y[3 * k + 2] - y[3 * i + 2];
          const T d2 = dx * dx + dy_ * dy_ + dz * dz;
          const T f = T(1) / (d2 * std::sqrt(d2));
          dy[off + 3 * i] += (*gm)[k] * f * dx, dy[off + 3 * i + 1] += (*gm)[k] * f * dy_,
              dy[off + 3 * i + 2] += (*gm)[k] * f * dz;
          dy[off + 3 * k] -= (*gm)[i] * f * dx, dy[off + 3 * k + 1] -= (*gm)[i] * f * dy_,
              dy[off + 3 * k + 2] -= (*gm)[i] * f * dz;
        }
    }
  };

  // Each planet's heliocentric x, y, z, 1/r^3, vx, vy, vz from the state.
  void sample(const state& y, std::vector<typename table_t::sample>& out) const {
    const std::size_t nb = planets() + 1, off = 3 * nb;
    out.resize(planets());
    for (std::size_t j = 1; j < nb; ++j) {
      const T x = y[3 * j] - y[0], yy = y[3 * j + 1] - y[1], z = y[3 * j + 2] - y[2];
      const T r = std::sqrt(x * x + yy * yy + z * z);
      out[j - 1] = {x,
                    yy,
                    z,
                    T(1) / (r * r * r),
                    y[off + 3 * j] - y[off],
                    y[off + 3 * j + 1] - y[off + 1],
                    y[off + 3 * j + 2] - y[off + 2],
                    T(0)};
    }
  }

  // By `gap` (yr, signed) in equal steps no longer than max_step(). The
  // N-body problem is autonomous, so the state is advanced by step lengths
  // alone: gaps measured within a piece keep every node's sample at its
  // node to round-off of the piece length (an absolute time would put it
  // off by ~eps t, which grows along the table); end.t is bookkeeping.
  void advance(integration_end& end, T gap, T t_to) {
    if (gap == T(0)) return;
    const std::size_t m = std::max<std::size_t>(1, std::size_t(std::ceil(std::abs(gap) / max_step())));
    const T h = gap / T(m);
    const derivative f{&gm_};
    for (std::size_t s = 0; s < m; ++s) rk_.do_step(f, end.y, T(0), h);
    end.t = t_to;
    for (const T v : end.y)
      if (!std::isfinite(v))
        throw numerical_failure("planet_ephemeris: the N-body integration became non-finite at t = " +
                                detail::format_value(end.t) + " (a close encounter of planets?)");
  }

  // Piece k, integrated from `end` (at its start if dir = +1, at its end if
  // dir = -1) through its nodes and check points to its other end; appended
  // to each planet's table in `into`.
  void integrate_piece(integration_end& end, long k, int dir, std::vector<table_t>& into) {
    const T ta = system_.epoch() + T(k) * length_;
    struct point {
      T u;
      int node;  // node index, or -1 for a check point
    };
    std::vector<point> pts;
    for (std::size_t q = 0; q < table_t::coefficients; ++q) pts.push_back({table_t::node(q), int(q)});
    for (const double u : table_t::check_points) pts.push_back({T(u), -1});
    std::sort(pts.begin(), pts.end(),
              [dir](const point& a, const point& b) { return dir > 0 ? a.u < b.u : a.u > b.u; });
    std::array<std::vector<typename table_t::sample>, table_t::coefficients> at_nodes;
    std::vector<std::pair<T, std::vector<typename table_t::sample>>> at_checks;
    std::vector<typename table_t::sample> s;
    T u_now = dir > 0 ? T(-1) : T(1);  // where the integration stands in the piece
    for (const point& p : pts) {
      advance(end, (p.u - u_now) * T(0.5) * length_, ta + (p.u + T(1)) * T(0.5) * length_);
      u_now = p.u;
      sample(end.y, s);
      if (p.node >= 0)
        at_nodes[std::size_t(p.node)] = s;
      else
        at_checks.push_back({p.u, s});
    }
    for (std::size_t j = 0; j < planets(); ++j) {
      std::array<typename table_t::sample, table_t::coefficients> nodes;
      for (std::size_t q = 0; q < table_t::coefficients; ++q) nodes[q] = at_nodes[q][j];
      into[j].append(nodes);
      const std::size_t piece = into[j].pieces() - 1;
      for (const auto& [u, c] : at_checks) error_ = std::max(error_, into[j].difference(piece, u, c[j]));
    }
  }

  void build(std::size_t per_orbit, T t_begin, T t_end) {
    length_ = tau_ / T(per_orbit);
    error_ = T(0);
    gm_.assign(planets() + 1, gm_star());
    for (std::size_t j = 0; j < planets(); ++j) gm_[j + 1] = planet_gm(j);
    std::vector<vec3<T>> r, v;
    std::vector<T> m;
    system_.barycentric(r, v, m);
    state y(6 * m.size());
    for (std::size_t i = 0; i < m.size(); ++i)
      for (int q = 0; q < 3; ++q) y[3 * i + q] = r[i][q], y[3 * m.size() + 3 * i + q] = v[i][q];
    forward_ = {y, system_.epoch()};
    backward_ = {y, system_.epoch()};
    tables_.assign(planets(), table_t{});
    k_min_ = k_max_ = 0;
    extend(t_begin, t_end);
    if (k_max_ == k_min_) extend(system_.epoch(), system_.epoch() + length_);  // at least one piece
  }

  nbody_planets<T> system_;
  planet_ephemeris_options<T> opt_;
  std::vector<T> gm_;
  T tau_ = T(1), length_ = T(1), error_ = T(0);
  long k_min_ = 0, k_max_ = 0;  // pieces k_min .. k_max - 1
  integration_end forward_, backward_;
  std::vector<table_t> tables_;                  // per planet, pieces in time order
  stepper rk_;                                   // its scratch states are kept between steps
  std::optional<fixed_orbit_planets<T>> exact_;  // one planet: its exact orbit
};

KEELER_NAMESPACE_END
