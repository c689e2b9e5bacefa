// keeler/integrate/bulirsch_stoer.hpp — adaptive Gragg-Bulirsch-Stoer for
// test particles under velocity-dependent forces, each particle with its own
// step and order, sixteen particles side by side.
//
// References: Bulirsch & Stoer (1966); Deuflhard (1983, 1985); Hairer,
// Norsett & Wanner (1993), Solving ODEs I, sec. II.9 (ODEX). swift_bs is what
// Chiang et al. (2009) used for their Step 2 (eps = 1e-8). The method's parts
// (modified midpoint, extrapolation, error norm, step and order controller)
// are in integrate/bulirsch_stoer_parts.hpp.
//
// The planets' motion is known at any time (an ephemeris: fixed Kepler
// orbits, or planets integrated together and tabulated; nbody_planets are
// tabulated here once, as a planet_ephemeris over the span asked for), so
// each test particle is its own ODE in the heliocentric frame,
//   r'' = -G M_star r / r^3 + sum_j G m_j [(r_j - r)/|r_j - r|^3 - r_j / r_j^3] + a_policy(r, v),
// with its own time, step and order. To use the vector units, a thread runs
// `lanes` (16) particles side by side: every arithmetic operation of a step
// (the substeps, the right-hand side with the planets' positions at each
// lane's own time, the tableau, the error norm) is one loop over the lanes,
// which the compiler turns into vector instructions; only the controller's
// decisions are made lane by lane. A lane whose particle has decided its
// step rides along until every lane has decided; a lane whose particle
// reaches t1 (or is removed) takes the next particle not yet taken by any
// thread. Every lane performs the same operations on its own data only, so a
// particle's result does not depend on its lane, on the other particles, on
// their order or on the thread count. After each accepted step the removal
// rules are checked.
//
// Forces: the gravity of the star and the planets is built in (the
// point-mass kernel of forces/point_mass_gravity.hpp, the planets at each
// lane's time); the force policy is evaluated for all lanes in one call if
// it is star_only (radiation_force is), otherwise lane by lane with the full
// field at that lane's time. Each particle's beta rides in its lane.
//
// Observers: when a requested time falls inside a lane's next step, the lane
// first integrates a copy of its state (same controller, steps clipped at the
// requested time) to that time, records it, and then takes up its own step
// exactly where it left it: the particle's trajectory is bitwise the one
// without the observer, and the recorded state is as accurate as any step
// end (eps). The states are kept per particle and requested time (56 bytes
// each) and handed to the observer, in time order, when every particle is
// done.
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/particle_batch.hpp>
#include <keeler/core/vector.hpp>
#include <keeler/forces/force.hpp>
#include <keeler/forces/point_mass_gravity.hpp>
#include <keeler/integrate/bulirsch_stoer_parts.hpp>
#include <keeler/integrate/driver.hpp>
#include <keeler/integrate/observer.hpp>
#include <keeler/integrate/removal.hpp>
#include <keeler/parallel/thread_pool.hpp>
#include <keeler/systems/planet_ephemeris.hpp>
#include <keeler/systems/planetary_system.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// Options of the Bulirsch-Stoer integrator (designated initializers: {.eps_rel = 1e-10}).
template <class T = double>
struct bulirsch_stoer_options {
  T eps_rel = T(1e-8);   ///< relative accuracy per step
  T eps_abs = T(1e-16);  ///< absolute floor (au, au/yr)
  unsigned threads = 1;
  int max_columns = 5;                  ///< extrapolation columns (order up to 2 max_columns)
  std::uint64_t max_steps = 100000000;  ///< per particle
  /// For nbody_planets: how the planets are tabulated (systems/planet_ephemeris.hpp).
  planet_ephemeris_options<T> ephemeris{};
};

/// Counts over all particles of one integrate() call.
struct bulirsch_stoer_stats {
  std::uint64_t accepted = 0, rejected = 0;
  std::uint64_t rhs = 0;                ///< right-hand sides the particles' steps needed
  std::uint64_t lane_evaluations = 0;   ///< right-hand sides computed, idle lanes included
  std::uint64_t observation_steps = 0;  ///< steps taken to reach observed times
  std::uint64_t observation_rhs = 0;    ///< their right-hand sides

  bulirsch_stoer_stats& operator+=(const bulirsch_stoer_stats& o) noexcept {
    accepted += o.accepted, rejected += o.rejected, rhs += o.rhs, lane_evaluations += o.lane_evaluations;
    observation_steps += o.observation_steps, observation_rhs += o.observation_rhs;
    return *this;
  }
};

/// Adaptive Bulirsch-Stoer for test particles; see the header comment.
///
///   keeler::fixed_orbit_planets<> planets(gm_star, {{gm_planet, planet_state}});
///   keeler::bulirsch_stoer bs(planets, {.eps_rel = 1e-10, .threads = 2}, keeler::radiation_force<>{},
///                             keeler::hill_or_distance(1e4));
///   bs.integrate(grains, 0.0, 1e5);   // heliocentric batch with each grain's beta, in place
template <planetary_system System, class Force = no_force, class Removal = no_removal>
class bulirsch_stoer
    : public integrator_driver<bulirsch_stoer_options<typename System::scalar_type>, System, Force, Removal> {
  using driver = integrator_driver<bulirsch_stoer_options<typename System::scalar_type>, System, Force, Removal>;

 public:
  using typename driver::options_type;
  using typename driver::scalar_type;
  using stats_type = bulirsch_stoer_stats;
  static constexpr integrator_kind kind = integrator_kind::bulirsch_stoer;
  /// system() stays as it was given: nbody_planets are tabulated from it.
  static constexpr bool carries_planets = false;

  /// Particles run side by side in one vector loop: 16 doubles, two AVX-512
  /// registers or four AVX2 registers per variable, so that each operation
  /// has two (four) independent dependency chains to overlap: with 8 lanes
  /// (one AVX-512 register) a right-hand side is one chain of latencies.
  /// 16 was the fastest of 8, 16, 32 and 64 (docs/bulirsch_stoer.md,
  /// "Lanes"). A particle's result does not depend on the lane count.
  static constexpr std::size_t lanes = 16;

 private:
  using T = scalar_type;
  using driver::force_;
  using driver::opt_;
  using driver::removal_;
  using driver::system_;
  static_assert((detail::check_force_policy<Force, T>(), true));
  static_assert(removal_rule<Removal, T>,
                "keeler::bulirsch_stoer: the Removal parameter is not a removal rule: it needs a default "
                "constructor and flag(const body_field<T>&, const particle_view<T>&, removal_cause*, "
                "std::int32_t*) const (docs/api.md)");
  static constexpr bool tabulate = is_nbody_planets_v<System>;
  using ephemeris_type = std::conditional_t<tabulate, planet_ephemeris<T>, System>;
  static constexpr std::size_t W = lanes;
  using lane6 = bs_parts::lane6<T, W>;

 public:
  /// The planetary system, the tolerances and threads, the force policy
  /// beyond the system's gravity, the removal rules.
  bulirsch_stoer(System system, options_type options = {}, Force force = Force{}, Removal removal = Removal{})
      : driver(std::move(system), options, std::move(force), std::move(removal)) {
    constexpr const char* where = "bulirsch_stoer";
    detail::require_finite(where, "eps_rel", options.eps_rel);
    detail::require(options.eps_rel > T(0), where, "eps_rel", options.eps_rel, "must be > 0");
    detail::require(options.eps_abs >= T(0), where, "eps_abs", options.eps_abs, "must be >= 0");
    detail::check_threads(where, options.threads);
    detail::require(options.max_columns >= 3 && options.max_columns <= bs_parts::max_columns, where, "max_columns",
                    options.max_columns, "must be in [3, 12]");
    control_.last = options.max_columns - 1;
    star_.position = {vec3<T>::Zero()};
    star_.velocity = {vec3<T>::Zero()};
    star_.gm = {system_.gm_star()};
    star_.hill = {T(0)};
  }

  /// The table of nbody_planets built so far (empty before the first call).
  const std::optional<planet_ephemeris<T>>& ephemeris() const noexcept
    requires tabulate
  {
    return table_;
  }

  /// What identifies this integrator's setup in a checkpoint (ensemble.hpp):
  /// its kind, tolerances, columns, the masses and the revision of the
  /// planets' tables (systems/fixed_orbits.hpp).
  std::vector<double> fingerprint() const {
    return this->fingerprint_of(kind, {double(opt_.eps_rel), double(opt_.eps_abs), double(opt_.max_columns),
                                       tabulate ? 1.0 : 0.0, double(detail::planet_table_revision)});
  }

  /// Advances every particle of the batch (heliocentric) from t0 to t1 in
  /// place; removed particles leave the batch and are recorded in
  /// removals(); the observer is called at its times in [t0, t1].
  template <class Observer = no_observer>
    requires observer<std::remove_cvref_t<Observer>, T>
  bulirsch_stoer_stats integrate(particle_batch<T>& batch, T t0, T t1, Observer&& obs = Observer{}) {
    constexpr const char* where = "bulirsch_stoer::integrate";
    detail::check_span(where, t0, t1);
    const std::size_t n = batch.size();
    detail::check_particles_for<Force>(batch, where);
    const ephemeris_type& eph = ephemeris_for(t0, t1);
    run r{*this, eph, batch, t0, t1, detail::observation_times(obs, t0, t1)};
    r.run_threads();
    for (std::size_t o = 0; o < r.obs_times.size(); ++o) {
      particle_batch<T> at;
      for (std::size_t i = 0; i < n; ++i)
        if (r.seen[o * n + i]) at.push_back(batch.id(i), r.obs_state[o * n + i], batch.beta()[i]);
      obs(r.obs_times[o], static_cast<const particle_batch<T>&>(at));
    }
    r.finish();
    return r.stats;
  }

  /// The heliocentric acceleration of a particle with beta at time t,
  /// through the integrator's own right-hand side (for tests).
  vec3<T> acceleration(T t, const cartesian_state<T>& s, T beta = T(0)) {
    const ephemeris_type& eph = ephemeris_for(t, t);
    workspace ws(eph);
    lane6 y, d;
    alignas(64) T tl[W], bl[W];
    for (std::size_t l = 0; l < W; ++l) {
      tl[l] = t, bl[l] = beta;
      for (int q = 0; q < 3; ++q) y.c[q][l] = s.r[q], y.c[q + 3][l] = s.v[q];
    }
    rhs(eph, tl, bl, y, d, ws);
    return vec3<T>(d.c[3][0], d.c[4][0], d.c[5][0]);
  }

 private:
  struct particle_result {
    cartesian_state<T> state;
    removal_cause cause = removal_cause::none;
    std::int32_t body = -1;
    T t = T(0);
  };
  struct workspace {
    explicit workspace(const ephemeris_type& eph) : planet(4 * W * eph.planets()), planets(eph.planets()) {}
    std::vector<T> planet;  // per planet: x, y, z, 1/r^3 of W lanes
    std::size_t planets = 0;
    body_field_storage<T> field;
  };

  // The ephemeris for [t0, t1]: the system itself, or its table (built or
  // extended here, before any thread reads it).
  const ephemeris_type& ephemeris_for(T t0, T t1) {
    if constexpr (tabulate) {
      if (!table_)
        table_.emplace(system_, std::min(t0, t1), std::max(t0, t1), opt_.ephemeris);
      else if (!table_->covers(t0, t1))
        table_->extend(t0, t1);
      return *table_;
    } else {
      detail::require(system_.covers(t0, t1), "bulirsch_stoer::integrate", "t1", t1,
                      "lies outside the span the planetary system covers from t0 = " + detail::format_value(t0));
      return system_;
    }
  }

  // d = (v, a) for the lanes' states y at the lanes' times t, betas beta.
  // Flattened: the table lookup, the gravity kernels and the force policy
  // all inlined, their loops over exactly W lanes.
  KEELER_FLATTEN void rhs(const ephemeris_type& eph, const T* t, const T* beta, const lane6& y, lane6& d,
                          workspace& ws) const {
    for (int q = 0; q < 3; ++q)
      for (std::size_t l = 0; l < W; ++l) d.c[q][l] = y.c[q + 3][l];
    // The star, then each planet at each lane's own time (the point-mass
    // kernel of forces/point_mass_gravity.hpp, lane loops).
    detail::lane_star<W>(eph.gm_star(), y.c[0], y.c[1], y.c[2], d.c[3], d.c[4], d.c[5]);
    for (std::size_t j = 0; j < ws.planets; ++j) {
      T* p = ws.planet.data() + 4 * W * j;
      eph.planet_positions(j, W, t, p, p + W, p + 2 * W, p + 3 * W);
      detail::lane_planet<W>(eph.planet_gm(j), y.c[0], y.c[1], y.c[2], p, p + W, p + 2 * W, p + 3 * W, d.c[3], d.c[4],
                             d.c[5]);
    }
    if constexpr (star_only_v<Force>) {
      // One call for all lanes: the policy reads the star alone, which sits
      // at the origin at rest at every time in this frame.
      const particle_view<T> pv{y.c[0], y.c[1], y.c[2], y.c[3], y.c[4], y.c[5], beta, W};
      force_.add_acceleration(star_.view(std::numeric_limits<T>::quiet_NaN()), pv,
                              acceleration_view<T>{d.c[3], d.c[4], d.c[5], W});
    } else if constexpr (!std::is_same_v<Force, no_force>) {
      for (std::size_t l = 0; l < W; ++l) {
        eph.field_at(t[l], ws.field);
        const particle_view<T> pv{&y.c[0][l], &y.c[1][l], &y.c[2][l], &y.c[3][l], &y.c[4][l], &y.c[5][l], &beta[l], 1};
        force_.add_acceleration(ws.field.view(t[l]), pv, acceleration_view<T>{&d.c[3][l], &d.c[4][l], &d.c[5][l], 1});
      }
    }
  }

  struct run;

  bs_parts::step_controller<T> control_;
  body_field_storage<T> star_;  // the star alone, for star_only policies
  std::optional<planet_ephemeris<T>> table_;
};

// One integrate() call: the particles' results, the observed states, and the
// lanes of each thread.
template <planetary_system System, class Force, class Removal>
struct bulirsch_stoer<System, Force, Removal>::run {
  bulirsch_stoer& bs;
  const ephemeris_type& eph;
  particle_batch<T>& batch;
  T t0, t1;
  std::vector<T> obs_times;
  std::vector<particle_result> res{};
  std::vector<cartesian_state<T>> obs_state{};
  std::vector<unsigned char> seen{};
  bulirsch_stoer_stats stats{};

  void run_threads() {
    const std::size_t n = batch.size();
    res.assign(n, {});
    obs_state.assign(obs_times.size() * n, {});
    seen.assign(obs_times.size() * n, 0);
    const std::size_t nth = std::max<std::size_t>(1, std::min<std::size_t>(bs.opt_.threads, n));
    std::vector<bulirsch_stoer_stats> st(nth);
    std::atomic<std::size_t> next{0};  // the next particle for any thread's free lane
    detail::run_parallel(nth, [&](std::size_t c) { lanes_of_one_thread(next, st[c]); });
    stats = detail::sum_stats<bulirsch_stoer_stats>(st);
  }

  // The batch and the records from the results.
  void finish() {
    const std::size_t n = batch.size();
    std::vector<removal_record<T>> fresh;
    for (std::size_t i = 0; i < n; ++i) {
      batch.assign(i, res[i].state);
      if (res[i].cause != removal_cause::none)
        fresh.push_back({batch.id(i), res[i].t, res[i].cause, res[i].body, res[i].state, batch.beta()[i]});
    }
    batch.remove_if([&](std::size_t i) { return res[i].cause != removal_cause::none; });
    bs.record_removals(std::move(fresh), t1 >= t0 ? T(1) : T(-1));
  }

  // A lane's particle, its controller, and what it is doing: its own step,
  // or reaching an observed time on a copy (ghost) of its state.
  struct lane_state {
    bool live = false;
    std::size_t index = 0;  // into the batch
    bs_parts::control<T> ctl;
    bool clipped = false;  // this step ends at the lane's target
    std::uint64_t steps = 0;
    std::size_t next_obs = 0;
    bool ghost = false;
    // The particle's own state while a ghost runs.
    std::array<T, 6> saved_y{}, saved_yc{};
    T saved_t = T(0), saved_H = T(0);
    bs_parts::control<T> saved_ctl;
  };

  struct thread_lanes;

  void lanes_of_one_thread(std::atomic<std::size_t>& next, bulirsch_stoer_stats& out) {
    thread_lanes lanes(*this, next);
    if (lanes.fill()) lanes.integrate();
    out = lanes.st;
  }
};

// One thread's W lanes: each lane's particle, state and controller, and the
// work arrays of a step for all lanes (structure of arrays: every loop over
// the lanes vectorizes). A step is attempted for all lanes at once: column
// j for every lane until every lane has decided; a lane that decided early
// rides along.
template <planetary_system System, class Force, class Removal>
struct bulirsch_stoer<System, Force, Removal>::run::thread_lanes {
  using lane_state = typename run::lane_state;
  run& r;
  std::atomic<std::size_t>& next;
  const std::size_t hi;
  const bs_parts::step_controller<T>& C;
  const T dir;
  const std::size_t nobs;
  // Counted here and stored at the end: the threads' stats sit side by
  // side in memory, and counting into them directly would bounce their
  // cache line between the cores at every column.
  bulirsch_stoer_stats st;
  workspace ws;
  // y: the states; yc: the rounding errors of their compensated sums.
  lane6 y, yc, f0, ynew, start;
  bs_parts::midpoint_work<T, W> mid;
  std::array<std::array<lane6, bs_parts::max_columns + 1>, 2> rows;
  alignas(64) T t[W], H[W], err[W], beta[W];
  std::array<lane_state, W> lanes;
  std::size_t live = 0;

  thread_lanes(run& run_, std::atomic<std::size_t>& next_)
      : r(run_),
        next(next_),
        hi(run_.batch.size()),
        C(run_.bs.control_),
        dir(run_.t1 >= run_.t0 ? T(1) : T(-1)),
        nobs(run_.obs_times.size()),
        ws(run_.eph) {}

  std::size_t take() { return next.fetch_add(1, std::memory_order_relaxed); }
  T target(std::size_t l) const { return lanes[l].ghost ? r.obs_times[lanes[l].next_obs] : r.t1; }
  void rhs(const T* times, const lane6& state, lane6& deriv) { r.bs.rhs(r.eph, times, beta, state, deriv, ws); }

  // Lane l is at observed time next_obs: its state recorded.
  void record(std::size_t l) {
    const std::size_t slot = lanes[l].next_obs * hi + lanes[l].index;
    for (int q = 0; q < 3; ++q) r.obs_state[slot].r[q] = y.c[q][l], r.obs_state[slot].v[q] = y.c[q + 3][l];
    r.seen[slot] = 1;
    ++lanes[l].next_obs;
  }

  // Puts particle i into lane l (state, time t0, initial step and order).
  void load(std::size_t l, std::size_t i) {
    const auto s = r.batch.state(i);
    for (int q = 0; q < 3; ++q) start.c[q][l] = s.r[q], start.c[q + 3][l] = s.v[q];
    for (int q = 0; q < 6; ++q) y.c[q][l] = start.c[q][l], yc.c[q][l] = T(0);
    t[l] = r.t0;
    beta[l] = r.batch.beta()[i];
    // Initial step: a small fraction of the local dynamical time r / v.
    H[l] = dir * std::min(std::abs(r.t1 - r.t0), T(0.01) * s.r.norm() / std::max(s.v.norm(), T(1e-300)));
    lanes[l] = lane_state{};
    lanes[l].live = true, lanes[l].index = i, lanes[l].ctl.k = C.first_column();
    while (lanes[l].next_obs < nobs && r.obs_times[lanes[l].next_obs] == r.t0) record(l);
  }

  // Ends lane l's particle; the next one takes the lane, or the lane idles
  // on its particle's start state (finite, harmless) until all are done.
  void retire(std::size_t l) {
    particle_result& res = r.res[lanes[l].index];
    for (int q = 0; q < 3; ++q) res.state.r[q] = y.c[q][l], res.state.v[q] = y.c[q + 3][l];
    if (res.cause == removal_cause::none) res.t = t[l];
    if (const std::size_t i = take(); i < hi) {
      load(l, i);
    } else {
      lanes[l].live = false, --live;
      for (int q = 0; q < 6; ++q) y.c[q][l] = start.c[q][l], yc.c[q][l] = T(0);
      t[l] = r.t0;
    }
  }

  // A lane reaching an observed time inside its step first integrates a
  // copy (ghost) of its state there; its own state waits.
  void enter_ghost(std::size_t l) {
    lane_state& s = lanes[l];
    for (int q = 0; q < 6; ++q) s.saved_y[std::size_t(q)] = y.c[q][l], s.saved_yc[std::size_t(q)] = yc.c[q][l];
    s.saved_t = t[l], s.saved_H = H[l], s.saved_ctl = s.ctl;
    s.ghost = true;
  }
  void leave_ghost(std::size_t l) {
    lane_state& s = lanes[l];
    for (int q = 0; q < 6; ++q) y.c[q][l] = s.saved_y[std::size_t(q)], yc.c[q][l] = s.saved_yc[std::size_t(q)];
    t[l] = s.saved_t, H[l] = s.saved_H, s.ctl = s.saved_ctl;
    s.ghost = false;
  }

  // The first particles into the lanes; false if the other threads took
  // every particle. Fewer particles than lanes: the rest idle on copies of lane 0.
  bool fill() {
    for (std::size_t l = 0; l < W; ++l)
      if (const std::size_t i = take(); i < hi) load(l, i), ++live;
    if (live == 0) return false;
    for (std::size_t l = live; l < W; ++l) {
      for (int q = 0; q < 6; ++q) y.c[q][l] = start.c[q][l] = start.c[q][0], yc.c[q][l] = T(0);
      t[l] = t[0], H[l] = H[0], beta[l] = beta[0];
    }
    return true;
  }

  void integrate() {
    while (live > 0) {
      std::size_t pending = 0, pending_ghost = 0;
      prepare_step(pending, pending_ghost);
      st.rhs += pending, st.observation_rhs += pending_ghost, st.lane_evaluations += W;
      columns(pending, pending_ghost);
      for (std::size_t l = 0; l < W; ++l)
        if (lanes[l].live) conclude(l);
    }
  }

  // Before the step: an observed time inside it is reached first by a
  // ghost; steps clipped at each lane's target; the lanes that decide.
  void prepare_step(std::size_t& pending, std::size_t& pending_ghost) {
    for (std::size_t l = 0; l < W; ++l) {
      lane_state& s = lanes[l];
      if (s.live && !s.ghost && s.next_obs < nobs && dir * (t[l] + H[l] - r.obs_times[s.next_obs]) > T(0) &&
          r.obs_times[s.next_obs] != r.t1)
        enter_ghost(l);
      s.clipped = dir * (t[l] + H[l] - target(l)) >= T(0);
      if (s.clipped) H[l] = target(l) - t[l];
      s.ctl.d = s.live ? bs_parts::decision::pending : bs_parts::decision::rejected;
      pending += s.live && !s.ghost, pending_ghost += s.live && s.ghost;
      if (s.live && ++s.steps > r.bs.opt_.max_steps)
        throw numerical_failure("bulirsch_stoer: more than max_steps steps for particle " +
                                std::to_string(r.batch.id(s.index)));
    }
  }

  // The derivative at the step's start, then columns j = 0, 1, ...: the
  // modified midpoint with n_j substeps, the tableau, the error norm, and
  // the controller lane by lane, until every lane has decided (accepted
  // lanes' values into ynew).
  void columns(std::size_t pending, std::size_t pending_ghost) {
    // Compiled for the CPU's instruction set (core/instruction_set.hpp):
    // the midpoint rule, the right-hand side and the tableau inlined into it.
    detail::dispatch([&] {
      rhs(t, y, f0);
      columns_here(pending, pending_ghost);
    });
  }
  [[gnu::always_inline]] void columns_here(std::size_t pending, std::size_t pending_ghost) {
    std::size_t undecided = pending + pending_ghost;
    auto derivative = [this](const T* times, const lane6& state, lane6& deriv) { rhs(times, state, deriv); };
    for (int j = 0; undecided > 0; ++j) {
      const int nj = C.seq.n[std::size_t(j)];
      auto& cur = rows[std::size_t(j & 1)];
      const auto& prev = rows[std::size_t((j + 1) & 1)];
      cur[0] = bs_parts::modified_midpoint<W>(t, H, nj, y, f0, derivative, mid);
      st.rhs += pending * std::uint64_t(nj - 1), st.observation_rhs += pending_ghost * std::uint64_t(nj - 1);
      st.lane_evaluations += W * std::uint64_t(nj - 1);
      bs_parts::extrapolate<W>(j, C.seq, cur, prev);
      if (j == 0) continue;
      bs_parts::error_norm<W>(r.bs.opt_.eps_rel, r.bs.opt_.eps_abs, y.data(), cur[std::size_t(j)].data(),
                              cur[std::size_t(j - 1)].data(), err);
      for (std::size_t l = 0; l < W; ++l) {
        lane_state& s = lanes[l];
        if (s.ctl.d != bs_parts::decision::pending) continue;
        C.observe(s.ctl, j, err[l]);
        if (s.ctl.d == bs_parts::decision::pending) continue;
        --undecided;
        (s.ghost ? pending_ghost : pending) -= 1;
        if (s.ctl.d == bs_parts::decision::accepted)
          for (int q = 0; q < 6; ++q) ynew.c[q][l] = cur[std::size_t(j)].c[q][l];
      }
    }
  }

  // Live lane l's outcome: the retry of a rejected step, or the new time,
  // state, step and order; then the observations, removal and end.
  void conclude(std::size_t l) {
    lane_state& s = lanes[l];
    if (s.ctl.d == bs_parts::decision::rejected) {
      ++(s.ghost ? st.observation_steps : st.rejected);
      H[l] = C.retry_step(s.ctl, H[l]);
      if (std::abs(H[l]) < T(1e-14) * std::max(std::abs(t[l]), T(1)))
        throw numerical_failure("bulirsch_stoer: step size underflow for particle " +
                                std::to_string(r.batch.id(s.index)) + " at t = " + detail::format_value(t[l]));
      return;
    }
    ++(s.ghost ? st.observation_steps : st.accepted);
    t[l] = s.clipped ? target(l) : t[l] + H[l];
    for (int q = 0; q < 6; ++q) bs_parts::compensated_add(y.c[q][l], yc.c[q][l], ynew.c[q][l]);
    H[l] = C.next_step(s.ctl, H[l]);
    if (s.ghost) {
      if (s.clipped) {  // at the observed time: record, then back to the particle's own step
        record(l);
        leave_ghost(l);
      }
      return;
    }
    while (s.next_obs < nobs && r.obs_times[s.next_obs] == t[l]) record(l);
    if (removed(l)) return;
    if (s.clipped) retire(l);
  }

  // The removal rules for lane l after its accepted step; a removed
  // particle is recorded and retired.
  bool removed(std::size_t l) {
    if constexpr (std::is_same_v<Removal, no_removal>) {
      (void)l;
      return false;
    } else {
      r.eph.field_at(t[l], ws.field);
      removal_cause cause = removal_cause::none;
      std::int32_t body = -1;
      r.bs.removal_.flag(
          ws.field.view(t[l]),
          particle_view<T>{&y.c[0][l], &y.c[1][l], &y.c[2][l], &y.c[3][l], &y.c[4][l], &y.c[5][l], &beta[l], 1}, &cause,
          &body);
      if (cause == removal_cause::none) return false;
      particle_result& res = r.res[lanes[l].index];
      res.cause = cause, res.body = body, res.t = t[l];
      retire(l);
      return true;
    }
  }
};

KEELER_NAMESPACE_END
