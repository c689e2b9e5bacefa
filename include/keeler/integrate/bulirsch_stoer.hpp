// keeler/integrate/bulirsch_stoer.hpp — adaptive Gragg-Bulirsch-Stoer for
// test particles under velocity-dependent forces, each particle with its own
// step and order.
//
// References: Bulirsch & Stoer (1966); Deuflhard (1983, 1985), order and
// step-size control; Hairer, Norsett & Wanner (1993), Solving ODEs I,
// sec. II.9 (ODEX), whose controller this follows. swift_bs is what Chiang et
// al. (2009) used for their Step 2 (eps = 1e-8).
//
// Parts (as in ../shared/STYLE.md, after Boost.Odeint):
//  - the modified midpoint: Gragg's rule over a step H with n (even)
//    substeps, whose error expands in even powers of H/n;
//  - the extrapolation tableau: Aitken-Neville in (H/n_j)^2 with the
//    sequence n_j = 2, 4, 6, ... (Deuflhard's);
//  - the error norm: max over the six components of |T_jj - T_j,j-1| / scale,
//    scale = eps_abs + eps_rel |r| for positions and eps_abs + eps_rel |v|
//    for velocities (one scale per vector: a component that passes through
//    zero does not demand absolute accuracy of itself);
//  - the controller (HNW II.9, eqs. 9.25-9.30): a step is accepted at column
//    j in {k-1, k, k+1} once err_j <= 1; each column proposes
//    H_j = H 0.94 (0.65 / err_j)^(1/(2j+1)) (limited to [H/50, 4 H]), and the
//    next column k is the one with the least work per unit time A_j / H_j,
//    A_j the right-hand sides column j costs. A step that fails is retried
//    with the smaller H; the stats count accepted and rejected steps.
//
// The planet's orbit is known (fixed_orbit_planets), so each test particle
// is its own ODE with its own time, step and order. To use the vector units,
// a thread runs `lanes` (8) particles side by side: every arithmetic
// operation of a step (the substeps, the right-hand side with the planets'
// positions at each lane's own time, the tableau, the error norm) is one
// loop over the lanes, which the compiler turns into vector instructions;
// only the controller's decisions are made lane by lane. A lane whose
// particle has decided its step (accepted, or rejected at its last column)
// rides along until every lane has decided; a lane whose particle reaches t1
// (or is removed) takes the next particle not yet taken by any thread, so
// one eccentric grain never holds up the others. Every lane performs the
// same operations on its own data only, so a particle's result does not
// depend on its lane, on the other particles, on their order or on the
// thread count. After each accepted step the removal rules are checked (the
// same rules as the Wisdom-Holman map).
//
// Forces: the gravity of the star and the planets is built in (the
// heliocentric acceleration with the indirect term, as point_mass_gravity
// computes it from fixed_orbit_planets' field); the extra policy is
// evaluated for all lanes in one call if it is star_only (radiation_force
// is), otherwise lane by lane with the full field at that lane's time.
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/particle_batch.hpp>
#include <keeler/core/vector.hpp>
#include <keeler/forces/fixed_orbits.hpp>
#include <keeler/forces/force.hpp>
#include <keeler/forces/point_mass_gravity.hpp>
#include <keeler/integrate/removal.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// Options of the Bulirsch-Stoer integrator.
template <class T = double>
struct bulirsch_stoer_options {
  T eps_rel = T(1e-8);          ///< relative accuracy per step
  T eps_abs = T(1e-16);         ///< absolute floor (au, au/yr)
  unsigned threads = 1;
  int max_columns = 8;          ///< extrapolation columns (order up to 2 max_columns)
  std::uint64_t max_steps = 100000000;  ///< per particle
};

/// Counts over all particles of one integrate() call.
struct bulirsch_stoer_stats {
  std::uint64_t accepted = 0, rejected = 0;
  std::uint64_t rhs = 0;               ///< right-hand sides the particles' steps needed
  std::uint64_t lane_evaluations = 0;  ///< right-hand sides computed, idle lanes included
};

namespace detail {

// The lane kernels: fixed trip count W over restrict pointers, so that each
// is one vector loop.
template <std::size_t W, class T>
void lane_star_gravity(T gm, const T* __restrict x, const T* __restrict y, const T* __restrict z,
                       T* __restrict ax, T* __restrict ay, T* __restrict az) {
  for (std::size_t l = 0; l < W; ++l) {
    const T r2 = x[l] * x[l] + y[l] * y[l] + z[l] * z[l];
    const T f = -gm / (r2 * std::sqrt(r2));
    ax[l] = f * x[l], ay[l] = f * y[l], az[l] = f * z[l];
  }
}

// Direct and indirect term of one planet at (px, py, pz) with 1/|r_p|^3 = pr3:
// gm (r_p - r) / |r_p - r|^3 - gm r_p / r_p^3.
template <std::size_t W, class T>
void lane_planet_gravity(T gm, const T* __restrict x, const T* __restrict y, const T* __restrict z,
                         const T* __restrict px, const T* __restrict py, const T* __restrict pz,
                         const T* __restrict pr3, T* __restrict ax, T* __restrict ay, T* __restrict az) {
  for (std::size_t l = 0; l < W; ++l) {
    const T dx = px[l] - x[l], dy = py[l] - y[l], dz = pz[l] - z[l];
    const T d2 = dx * dx + dy * dy + dz * dz;
    const T f = gm / (d2 * std::sqrt(d2)), g = gm * pr3[l];
    ax[l] += f * dx - g * px[l];
    ay[l] += f * dy - g * py[l];
    az[l] += f * dz - g * pz[l];
  }
}

// out = a + s * b over 6 x W values, s per lane (the substeps' updates).
template <std::size_t W, class T>
void lane_axpy(T* __restrict out, const T* __restrict a, const T* __restrict s, const T* __restrict b) {
  for (std::size_t q = 0; q < 6; ++q)
    for (std::size_t l = 0; l < W; ++l) out[q * W + l] = a[q * W + l] + s[l] * b[q * W + l];
}

// a += s * b, in place.
template <std::size_t W, class T>
void lane_axpy(T* __restrict a, const T* __restrict s, const T* __restrict b) {
  for (std::size_t q = 0; q < 6; ++q)
    for (std::size_t l = 0; l < W; ++l) a[q * W + l] += s[l] * b[q * W + l];
}

// Aitken-Neville: out = c + (c - p) * w.
template <std::size_t W, class T>
void lane_extrapolate(T* __restrict out, const T* __restrict c, const T* __restrict p, T w) {
  for (std::size_t i = 0; i < 6 * W; ++i) out[i] = c[i] + (c[i] - p[i]) * w;
}

// The error norm of the tableau's last two entries hi, lo against the step's
// start y0 (see the header comment).
template <std::size_t W, class T>
void lane_error(T eps_rel, T eps_abs, const T* __restrict y0, const T* __restrict hi,
                const T* __restrict lo, T* __restrict err) {
  for (std::size_t l = 0; l < W; ++l) {
    T n[4];
    for (std::size_t v = 0; v < 2; ++v) {
      const T* a = y0 + 3 * v * W;
      const T* b = hi + 3 * v * W;
      n[2 * v] = a[l] * a[l] + a[W + l] * a[W + l] + a[2 * W + l] * a[2 * W + l];
      n[2 * v + 1] = b[l] * b[l] + b[W + l] * b[W + l] + b[2 * W + l] * b[2 * W + l];
    }
    const T sr = eps_abs + eps_rel * std::sqrt(std::max(n[0], n[1]));
    const T sv = eps_abs + eps_rel * std::sqrt(std::max(n[2], n[3]));
    T e = T(0);
    for (std::size_t q = 0; q < 3; ++q) e = std::max(e, std::abs(hi[q * W + l] - lo[q * W + l]));
    T ev = T(0);
    for (std::size_t q = 3; q < 6; ++q) ev = std::max(ev, std::abs(hi[q * W + l] - lo[q * W + l]));
    err[l] = std::max(e / sr, ev / sv);
  }
}

}  // namespace detail

/// Adaptive Bulirsch-Stoer for test particles; see the header comment.
///
///   keeler::bulirsch_stoer<double, keeler::radiation_force<>> bs(
///       planets, keeler::radiation_force<>{0.1}, keeler::wh_default_removal(1000.0), opts);
///   bs.integrate(batch, 0.0, 1e5);   // batch heliocentric, in place
template <class T = double, class Force = force_sum<>,
          class Removal = removal_rules<hill_sphere_rule<T>, beyond_distance_rule<T>>>
class bulirsch_stoer {
 public:
  /// Particles run side by side in one vector loop (8 doubles: one AVX-512
  /// register, two AVX2 registers).
  static constexpr std::size_t lanes = 8;

  /// Gravity of the star and the fixed-orbit planets is always included;
  /// extra is any further force policy (radiation, drag).
  bulirsch_stoer(fixed_orbit_planets<T> system, Force extra = Force{}, Removal removal = Removal{},
                 bulirsch_stoer_options<T> options = {})
      : system_(std::move(system)), extra_(std::move(extra)), removal_(std::move(removal)),
        opt_(options) {
    constexpr const char* where = "bulirsch_stoer";
    detail::require_finite(where, "eps_rel", options.eps_rel);
    detail::require(options.eps_rel > T(0), where, "eps_rel", options.eps_rel, "must be > 0");
    detail::require(options.eps_abs >= T(0), where, "eps_abs", options.eps_abs, "must be >= 0");
    detail::require(options.threads >= 1, where, "threads", options.threads, "must be >= 1");
    detail::require(options.max_columns >= 3 && options.max_columns <= max_cols, where, "max_columns",
                    options.max_columns, "must be in [3, 12]");
    for (int j = 0; j <= max_cols; ++j) n_[std::size_t(j)] = 2 * (j + 1);
    work_[0] = T(n_[0]);  // f0 shared, then n_j - 1 per column plus one for f0
    for (int j = 1; j <= max_cols; ++j) work_[std::size_t(j)] = work_[std::size_t(j - 1)] + T(n_[std::size_t(j)] - 1);
    for (int j = 1; j <= max_cols; ++j)
      for (int m = 1; m <= j; ++m) {
        const T r = T(n_[std::size_t(j)]) / T(n_[std::size_t(j - m)]);
        weight_[std::size_t(j)][std::size_t(m)] = T(1) / (r * r - T(1));
      }
    star_.position = {vec3<T>::Zero()};
    star_.velocity = {vec3<T>::Zero()};
    star_.gm = {system_.gm_star()};
    star_.hill = {T(0)};
  }

  /// Advances every particle of the batch (heliocentric) from t0 to t1;
  /// removed particles leave the batch and are recorded in removals().
  bulirsch_stoer_stats integrate(particle_batch<T>& batch, T t0, T t1) {
    detail::require_finite("bulirsch_stoer::integrate", "t0", t0);
    detail::require_finite("bulirsch_stoer::integrate", "t1", t1);
    const std::size_t n = batch.size();
    for (std::size_t i = 0; i < n; ++i)
      detail::check_state("bulirsch_stoer::integrate", batch.position(i), batch.velocity(i));
    const std::size_t nth = std::max<std::size_t>(1, std::min<std::size_t>(opt_.threads, n));
    std::vector<particle_result> res(n);
    std::vector<bulirsch_stoer_stats> st(nth);
    std::vector<std::exception_ptr> err(nth);
    std::atomic<std::size_t> next{0};  // the next particle for any thread's free lane
    auto work = [&](std::size_t c) {
      try {
        run_lanes(batch, next, t0, t1, res, st[c]);
      } catch (...) {
        err[c] = std::current_exception();
      }
    };
    std::vector<std::thread> pool;
    for (std::size_t c = 1; c < nth; ++c) pool.emplace_back(work, c);
    work(0);
    for (auto& th : pool) th.join();
    for (auto& e : err)
      if (e) std::rethrow_exception(e);
    bulirsch_stoer_stats total;
    for (const auto& s : st) {
      total.accepted += s.accepted, total.rejected += s.rejected, total.rhs += s.rhs;
      total.lane_evaluations += s.lane_evaluations;
    }
    std::vector<removal_record<T>> fresh;
    for (std::size_t i = 0; i < n; ++i) {
      batch.assign(i, res[i].state);
      if (res[i].cause != removal_cause::none)
        fresh.push_back({batch.id(i), res[i].t, res[i].cause, res[i].body, res[i].state});
    }
    batch.remove_if([&](std::size_t i) { return res[i].cause != removal_cause::none; });
    std::sort(fresh.begin(), fresh.end(), [](const auto& a, const auto& b) { return a.t != b.t ? a.t < b.t : a.id < b.id; });
    removals_.insert(removals_.end(), fresh.begin(), fresh.end());
    return total;
  }

  const std::vector<removal_record<T>>& removals() const noexcept { return removals_; }

  /// The heliocentric acceleration of a particle at time t, through the
  /// integrator's own right-hand side (for tests).
  vec3<T> acceleration(T t, const cartesian_state<T>& s) const {
    workspace ws(system_.planets());
    lane6 y, d;
    alignas(64) T tl[lanes];
    for (std::size_t l = 0; l < lanes; ++l) {
      tl[l] = t;
      for (int q = 0; q < 3; ++q) y.c[q][l] = s.r[q], y.c[q + 3][l] = s.v[q];
    }
    rhs(tl, y, d, ws);
    return vec3<T>(d.c[3][0], d.c[4][0], d.c[5][0]);
  }

 private:
  static constexpr int max_cols = 12;
  static constexpr std::size_t W = lanes;

  struct particle_result {
    cartesian_state<T> state;
    removal_cause cause = removal_cause::none;
    std::int32_t body = -1;
    T t = T(0);
  };
  // Six components (x, y, z, vx, vy, vz) of W lanes.
  struct lane6 {
    alignas(64) T c[6][W];
  };
  struct workspace {
    explicit workspace(std::size_t planets) : planet(4 * W * planets) {}
    std::vector<T> planet;  // per planet: x, y, z, 1/r^3 of W lanes
    body_field_storage<T> field;
  };
  enum class decision : std::uint8_t { pending, accepted, rejected };
  // A lane's particle and controller state.
  struct lane_state {
    bool live = false;
    std::size_t index = 0;  // into the batch
    int k = 3;              // target column
    int jacc = -1;
    bool clipped = false;
    decision d = decision::pending;
    std::uint64_t steps = 0;
    std::array<T, max_cols + 1> hnew{}, wnew{};
  };

  // d = (v, a) for the lanes' states y at the lanes' times t.
  void rhs(const T* t, const lane6& y, lane6& d, workspace& ws) const {
    for (int q = 0; q < 3; ++q)
      for (std::size_t l = 0; l < W; ++l) d.c[q][l] = y.c[q + 3][l];
    detail::lane_star_gravity<W>(system_.gm_star(), y.c[0], y.c[1], y.c[2], d.c[3], d.c[4], d.c[5]);
    for (std::size_t j = 0; j < system_.planets(); ++j) {
      T* p = ws.planet.data() + 4 * W * j;
      system_.planet_positions(j, W, t, p, p + W, p + 2 * W, p + 3 * W);
      detail::lane_planet_gravity<W>(system_.planet_gm(j), y.c[0], y.c[1], y.c[2], p, p + W, p + 2 * W,
                                     p + 3 * W, d.c[3], d.c[4], d.c[5]);
    }
    if constexpr (star_only_v<Force>) {
      // One call for all lanes: the policy reads the star alone, which sits
      // at the origin at rest at every time in this frame.
      const particle_view<T> pv{y.c[0], y.c[1], y.c[2], y.c[3], y.c[4], y.c[5], W};
      extra_.add_acceleration(star_.view(std::numeric_limits<T>::quiet_NaN()), pv,
                              acceleration_view<T>{d.c[3], d.c[4], d.c[5], W});
    } else {
      for (std::size_t l = 0; l < W; ++l) {
        system_.field_at(t[l], ws.field);
        const particle_view<T> pv{&y.c[0][l], &y.c[1][l], &y.c[2][l], &y.c[3][l], &y.c[4][l], &y.c[5][l], 1};
        extra_.add_acceleration(ws.field.view(t[l]), pv, acceleration_view<T>{&d.c[3][l], &d.c[4][l], &d.c[5][l], 1});
      }
    }
  }

  // Particles of the batch W at a time (see the header comment), each taken
  // from the shared counter `next` when a lane is free, so that the threads
  // stay busy until the last particles.
  void run_lanes(const particle_batch<T>& batch, std::atomic<std::size_t>& next, T t0, T t1,
                 std::vector<particle_result>& res, bulirsch_stoer_stats& out) const {
    const std::size_t hi = batch.size();
    auto take = [&]() { return next.fetch_add(1, std::memory_order_relaxed); };
    // Counted here and stored at the end: the threads' stats sit side by
    // side in memory, and counting into them directly would bounce their
    // cache line between the cores at every column.
    bulirsch_stoer_stats st;
    struct store {
      bulirsch_stoer_stats& to;
      const bulirsch_stoer_stats& from;
      ~store() { to = from; }
    } store_at_exit{out, st};
    workspace ws(system_.planets());
    lane6 y, f0, za, zb, f, ynew, start;
    std::array<std::array<lane6, max_cols + 1>, 2> rows;
    alignas(64) T t[W], H[W], h[W], tm[W], h2[W], err[W];
    std::array<lane_state, W> ls;
    const T dir = t1 >= t0 ? T(1) : T(-1);
    std::size_t live = 0;

    // Puts particle i into lane l (state, time t0, initial step and order).
    auto load = [&](std::size_t l, std::size_t i) {
      const auto s = batch.state(i);
      for (int q = 0; q < 3; ++q) start.c[q][l] = s.r[q], start.c[q + 3][l] = s.v[q];
      for (int q = 0; q < 6; ++q) y.c[q][l] = start.c[q][l];
      t[l] = t0;
      // Initial step: a small fraction of the local dynamical time r / v.
      H[l] = dir * std::min(std::abs(t1 - t0), T(0.01) * s.r.norm() / std::max(s.v.norm(), T(1e-300)));
      ls[l] = lane_state{};
      ls[l].live = true, ls[l].index = i, ls[l].k = std::max(3, std::min(4, opt_.max_columns - 1));
    };
    // Ends lane l's particle; the next one takes the lane, or the lane idles
    // on its particle's start state (finite, harmless) until all are done.
    auto retire = [&](std::size_t l) {
      particle_result& r = res[ls[l].index];
      for (int q = 0; q < 3; ++q) r.state.r[q] = y.c[q][l], r.state.v[q] = y.c[q + 3][l];
      if (r.cause == removal_cause::none) r.t = t[l];
      if (const std::size_t i = take(); i < hi) {
        load(l, i);
      } else {
        ls[l].live = false, --live;
        for (int q = 0; q < 6; ++q) y.c[q][l] = start.c[q][l];
        t[l] = t0;
      }
    };
    for (std::size_t l = 0; l < W; ++l) {
      if (const std::size_t i = take(); i < hi) load(l, i), ++live;
    }
    if (live == 0) return;  // the other threads took every particle
    for (std::size_t l = live; l < W; ++l) {  // fewer particles than lanes: idle copies of lane 0
      for (int q = 0; q < 6; ++q) y.c[q][l] = start.c[q][l] = start.c[q][0];
      t[l] = t[0], H[l] = H[0];
    }
    const int last_col = opt_.max_columns - 1;
    while (live > 0) {
      std::size_t pending = 0;
      for (std::size_t l = 0; l < W; ++l) {
        lane_state& s = ls[l];
        s.clipped = dir * (t[l] + H[l] - t1) >= T(0);
        if (s.clipped) H[l] = t1 - t[l];
        s.d = s.live ? decision::pending : decision::rejected;
        pending += s.live;
        if (s.live && ++s.steps > opt_.max_steps)
          throw numerical_failure("bulirsch_stoer: more than max_steps steps for particle " +
                                  std::to_string(batch.id(s.index)));
      }
      rhs(t, y, f0, ws);
      st.rhs += pending, st.lane_evaluations += W;
      for (int j = 0; pending > 0; ++j) {
        // Column j: the modified midpoint with n_j substeps (Gragg), z_b the
        // newest point.
        const int nj = n_[std::size_t(j)];
        for (std::size_t l = 0; l < W; ++l) h[l] = H[l] / T(nj), h2[l] = T(2) * h[l];
        lane6* pa = &za;
        lane6* pb = &zb;
        za = y;
        detail::lane_axpy<W>(&zb.c[0][0], &y.c[0][0], h, &f0.c[0][0]);
        for (int m = 1; m < nj; ++m) {
          for (std::size_t l = 0; l < W; ++l) tm[l] = t[l] + T(m) * h[l];
          rhs(tm, *pb, f, ws);
          detail::lane_axpy<W>(&pa->c[0][0], h2, &f.c[0][0]);
          std::swap(pa, pb);
        }
        st.rhs += pending * std::uint64_t(nj - 1), st.lane_evaluations += W * std::uint64_t(nj - 1);
        auto& cur = rows[std::size_t(j & 1)];
        const auto& prev = rows[std::size_t((j + 1) & 1)];
        cur[0] = *pb;
        for (int m = 1; m <= j; ++m)
          detail::lane_extrapolate<W>(&cur[std::size_t(m)].c[0][0], &cur[std::size_t(m - 1)].c[0][0],
                                      &prev[std::size_t(m - 1)].c[0][0], weight_[std::size_t(j)][std::size_t(m)]);
        if (j == 0) continue;
        detail::lane_error<W>(opt_.eps_rel, opt_.eps_abs, &y.c[0][0], &cur[std::size_t(j)].c[0][0],
                              &cur[std::size_t(j - 1)].c[0][0], err);
        // The controller, lane by lane.
        for (std::size_t l = 0; l < W; ++l) {
          lane_state& s = ls[l];
          if (s.d != decision::pending) continue;
          if (j >= s.k - 2) {  // the proposals the order and step choice below use
            const T e = err[l];
            T fac = (e > T(0) && std::isfinite(e)) ? T(0.94) * std::pow(T(0.65) / e, T(1) / T(2 * j + 1)) : T(4);
            if (!std::isfinite(e)) fac = T(0.02);
            fac = std::clamp(fac, T(0.02), T(4));
            s.hnew[std::size_t(j)] = H[l] * fac;
            s.wnew[std::size_t(j)] = work_[std::size_t(j)] / std::abs(s.hnew[std::size_t(j)]);
          }
          if (j >= s.k - 1 && err[l] <= T(1)) {
            s.d = decision::accepted, s.jacc = j, --pending;
            for (int q = 0; q < 6; ++q) ynew.c[q][l] = cur[std::size_t(j)].c[q][l];
          } else if (j >= std::min(s.k + 1, last_col)) {
            s.d = decision::rejected, --pending;
            if (!std::isfinite(err[l])) s.hnew[std::size_t(std::min(s.k, j))] = H[l] * T(0.1);
          }
        }
      }
      // Each lane's outcome: the new time, step and order, or the retry.
      for (std::size_t l = 0; l < W; ++l) {
        lane_state& s = ls[l];
        if (!s.live) continue;
        if (s.d == decision::rejected) {
          ++st.rejected;
          H[l] = s.hnew[std::size_t(std::min(s.k, std::min(s.k + 1, last_col)))];
          if (std::abs(H[l]) < T(1e-14) * std::max(std::abs(t[l]), T(1)))
            throw numerical_failure("bulirsch_stoer: step size underflow for particle " +
                                    std::to_string(batch.id(s.index)) + " at t = " + detail::format_value(t[l]));
          continue;
        }
        ++st.accepted;
        t[l] = s.clipped ? t1 : t[l] + H[l];
        for (int q = 0; q < 6; ++q) y.c[q][l] = ynew.c[q][l];
        // Order and step for the next step (HNW II.9).
        const int ja = s.jacc;
        int knew = ja;
        if (ja >= 2 && s.wnew[std::size_t(ja - 1)] < T(0.8) * s.wnew[std::size_t(ja)]) knew = ja - 1;
        else if (ja + 1 < opt_.max_columns && ja >= 1 && s.wnew[std::size_t(ja)] < T(0.9) * s.wnew[std::size_t(ja - 1)])
          knew = ja + 1;
        H[l] = knew > ja ? s.hnew[std::size_t(ja)] * work_[std::size_t(ja + 1)] / work_[std::size_t(ja)]
                         : s.hnew[std::size_t(std::min(knew, ja))];
        s.k = std::max(knew, 3);  // accept no lower than column 2 (order 6): low columns misjudge their error
        if constexpr (!std::is_same_v<Removal, no_removal>) {
          system_.field_at(t[l], ws.field);
          removal_cause cause = removal_cause::none;
          std::int32_t body = -1;
          removal_.flag(ws.field.view(t[l]),
                        particle_view<T>{&y.c[0][l], &y.c[1][l], &y.c[2][l], &y.c[3][l], &y.c[4][l], &y.c[5][l], 1},
                        &cause, &body);
          if (cause != removal_cause::none) {
            particle_result& r = res[s.index];
            r.cause = cause, r.body = body, r.t = t[l];
            retire(l);
            continue;
          }
        }
        if (s.clipped) retire(l);
      }
    }
  }

  fixed_orbit_planets<T> system_;
  Force extra_;
  Removal removal_;
  bulirsch_stoer_options<T> opt_;
  body_field_storage<T> star_;  // the star alone, for star_only policies
  std::array<int, max_cols + 1> n_{};
  std::array<T, max_cols + 1> work_{};
  std::array<std::array<T, max_cols + 1>, max_cols + 1> weight_{};
  std::vector<removal_record<T>> removals_;
};

KEELER_NAMESPACE_END
