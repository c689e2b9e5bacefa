// keeler/integrate/wisdom_holman.hpp — the Wisdom-Holman map for massless
// test particles in a planetary system.
//
// References: Wisdom & Holman (1991), AJ 102, 1528 (the map); Rein & Tamayo
// (2015), MNRAS 452, 376 (WHFast: Jacobi coordinates, the Kepler drift as a
// solver call, the interaction kick written as inertial accelerations minus
// the Kepler terms). swift_whm (Levison & Duncan 1994) is the code Chiang et
// al. (2009) used for their Step 1.
//
// The planetary system (systems/planetary_system.hpp) decides the frame:
//  - nbody_planets: the map integrates the star and planets itself, in
//    Jacobi coordinates (planet i relative to the barycentre of bodies
//    0..i-1, eta_i = G (m_0 + ... + m_i)). A massless test particle is the
//    outermost Jacobi body of its own system: it is integrated in the
//    barycentric (inertial) frame with a Kepler drift about GM = eta_N;
//  - an ephemeris (fixed_orbit_planets, planet_ephemeris): the planets are
//    known at every step end; the particles are integrated in the
//    heliocentric frame with a Kepler drift about GM_star, and the kick
//    carries the planets' direct terms and the indirect term.
// Splitting H = H_Kepler + H_interaction (Wisdom & Holman 1991, eqs. 8-13):
// the Kepler part is advanced exactly (keeler::kepler_drift, batched); the
// interaction is a kick: on planet i, a'_i + eta_i r'_i / |r'_i|^3 (a'_i the
// Jacobi acceleration of full N-body gravity; Rein & Tamayo 2015, eq. 15);
// on a test particle, the gravity of every massive body minus the Kepler
// term the drift carries (forces/point_mass_gravity.hpp), plus the force
// policy. A policy's central fraction phi (radiation pressure: beta) moves
// into the particle's drift, GM - phi G M_star, and out of the kick: each
// grain's drift carries its own reduced GM.
//
// The map is kick-drift-kick (second order) over the steps from t0 to t1:
// whole steps of dt, and a last, shorter step if t1 - t0 is not a multiple
// of dt. Consecutive half kicks are merged into one kick per step end (one
// force evaluation per step); the last half kick ends the call
// synchronized. A velocity-dependent force makes the kick the flow of
// dv/dt = a(r, v) at fixed r; with the opt-in midpoint_kick<F> it is applied
// by the explicit midpoint rule, the velocity-dependent terms evaluated twice
// (second order, not symplectic); without the opt-in the map refuses such a
// policy at compile time.
//
// Work and threads. The planets do not feel the test particles, so their
// evolution is computed first for a segment of steps, storing the massive
// bodies at each step end; then the test particles are split into
// contiguous chunks of at most options.chunk_particles, a multiple of the
// thread count of them, and each chunk runs the whole segment on its own,
// on whichever thread is free next: a slower core, or a chunk that lost
// particles, holds up no thread (docs/wisdom_holman.md, "Threads and
// determinism"). A particle's result does not depend on the chunk it is
// in, so results are bitwise the same for any thread count and chunk size;
// removed particles are compacted out in order, so survivors keep the
// input order.
//
// Observers see the particles synchronized at the requested times: at a
// step end the state is the drifted one plus the half kick; a time between
// two step ends is reached by a partial step (kick, drift, kick) on a copy
// of the particles from the step end before it, the planets taken there by
// the same partial step, so the run itself is untouched.
//
// A symplectic corrector (options.corrector, integrate/symplectic_corrector.hpp)
// moves the state into the map's coordinates at the start of a call and
// out of them wherever it is read out: at the observer's times and at the
// end. The map's steps are the same; the mapping state runs half a step
// ahead (an ephemeris is read at t0 + (k + 1/2) h), so the call must be a
// whole number of steps and observations fall on step ends.
//
// Removal: after each drift the removal rules flag particles (inside a Hill
// sphere, beyond r_max); a flagged particle is recorded with its id, time,
// cause and heliocentric state (velocity synchronized) and dropped. A
// particle whose Kepler solve fails is removed with cause solver_failure.
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/kepler_drift.hpp>
#include <keeler/core/particle_batch.hpp>
#include <keeler/core/vector.hpp>
#include <keeler/forces/force.hpp>
#include <keeler/forces/point_mass_gravity.hpp>
#include <keeler/integrate/driver.hpp>
#include <keeler/integrate/observer.hpp>
#include <keeler/integrate/removal.hpp>
#include <keeler/integrate/symplectic_corrector.hpp>
#include <keeler/parallel/thread_pool.hpp>
#include <keeler/systems/fixed_orbits.hpp>
#include <keeler/systems/planetary_system.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <span>
#include <string>
#include <utility>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// Options of the Wisdom-Holman map (designated initializers: {.dt = 41.07, .threads = 2}).
template <class T = double>
struct wisdom_holman_options {
  T dt = T(0);                         ///< the step (yr), > 0; the direction is that of t1 - t0
  unsigned threads = 1;                ///< threads for the test particles (>= 1)
  std::size_t segment_steps = 1024;    ///< steps the planets run ahead of the particles
  std::size_t chunk_particles = 1024;  ///< particles per piece of the threads' work (>= 1; see "Work and threads")
  unsigned corrector = 0;              ///< symplectic corrector order: 0 (none), 3, 5, 7, 11 or 17
};

namespace detail {
/// The chunks n particles are split into: a multiple of the thread count
/// (equal cores then finish together), of at most per_chunk particles each
/// where n allows, none empty.
inline std::size_t wh_chunk_count(std::size_t n, std::size_t threads, std::size_t per_chunk) {
  const std::size_t th = std::max<std::size_t>(1, threads);
  const std::size_t by_size = n / per_chunk + (n % per_chunk != 0);  // <= n: no overflow below
  const std::size_t rounds = by_size / th + (by_size % th != 0);
  return std::max<std::size_t>(1, std::min(n, std::max<std::size_t>(1, rounds) * th));
}
}  // namespace detail

/// Counts of one integrate() call.
struct wisdom_holman_stats {
  std::uint64_t steps = 0;             ///< steps taken (the last may be partial)
  std::uint64_t universal_drifts = 0;  ///< particle drifts in universal variables (vector lanes or the scalar solver)
  std::uint64_t scalar_drifts = 0;     ///< of those, the ones the scalar universal solver took
};

namespace detail {

/// The revision of the map's own arithmetic (beside kepler_drift_revision),
/// part of its checkpoint fingerprint: 2 since the kick's Kepler term takes
/// 1/r^3 from the drift (results differ from revision 1 by round-off;
/// CHANGELOG.md lists the revisions).
inline constexpr int wisdom_holman_revision = 2;

/// Jacobi coordinates of bodies 0..N from inertial ones (index 0 of the
/// result: the barycentre). The same linear map transforms velocities and
/// accelerations.
template <class T>
void inertial_to_jacobi(std::span<const T> gm, std::span<const vec3<T>> in, std::span<vec3<T>> out) {
  vec3<T> weighted = gm[0] * in[0];
  T mass = gm[0];
  out[0] = vec3<T>::Zero();
  for (std::size_t i = 1; i < gm.size(); ++i) {
    out[i] = in[i] - weighted / mass;
    weighted += gm[i] * in[i];
    mass += gm[i];
  }
  out[0] = weighted / mass;
}

/// Inertial coordinates from Jacobi ones, with the barycentre at jac[0].
template <class T>
void jacobi_to_inertial(std::span<const T> gm, std::span<const T> eta, std::span<const vec3<T>> jac,
                        std::span<vec3<T>> out) {
  vec3<T> centre = jac[0];  // barycentre of bodies 0..i
  for (std::size_t i = gm.size() - 1; i >= 1; --i) {
    const vec3<T> inner = centre - (gm[i] / eta[i]) * jac[i];  // barycentre of 0..i-1
    out[i] = inner + jac[i];
    centre = inner;
  }
  out[0] = centre;
}

/// How many of the n causes are not removal_cause::none (a vectorized count).
inline std::size_t count_flagged(std::size_t n, const removal_cause* __restrict c) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) k += c[i] != removal_cause::none;
  return k;
}

/// out[i] = v[i] + h a[i] (restrict parameters: the loop vectorizes).
template <class T>
[[gnu::always_inline]] inline void add_scaled_here(std::size_t n, T* __restrict out, const T* __restrict v,
                                                   const T* __restrict a, T h) {
  for (std::size_t i = 0; i < n; ++i) out[i] = v[i] + h * a[i];  // vectorizes: kick's update (tests/vectorize)
}
template <class T>
void add_scaled(std::size_t n, T* out, const T* v, const T* a, T h) {
  dispatch([&] { add_scaled_here(n, out, v, a, h); });
}

/// The star and planets integrated by the map itself (nbody_planets), in
/// Jacobi coordinates.
template <class T>
class wh_jacobi_planets {
 public:
  explicit wh_jacobi_planets(const nbody_planets<T>& s) {
    const std::size_t nb = s.planets() + 1;
    gm_.resize(nb), eta_.resize(nb);
    gm_[0] = s.gm_star();
    for (std::size_t j = 0; j < s.planets(); ++j) gm_[j + 1] = s.planet_gm(j);
    std::partial_sum(gm_.begin(), gm_.end(), eta_.begin());
    std::vector<vec3<T>> r, v;
    std::vector<T> m;
    s.barycentric(r, v, m);
    rj_.resize(nb), vj_.resize(nb);
    inertial_to_jacobi<T>(gm_, r, rj_);
    inertial_to_jacobi<T>(gm_, v, vj_);
    rj_[0] = vj_[0] = vec3<T>::Zero();
  }

  std::size_t bodies() const noexcept { return gm_.size(); }
  T total_gm() const noexcept { return eta_.back(); }

  /// The half kick that opens a step of length h (positions at a step end).
  void open(T h) { kick(h / T(2), rate(rj_)); }
  /// A Kepler drift of every planet by h alone (a corrector's drift).
  void drift_by(T h) { drift(h, 0); }
  /// An interaction kick of length h alone (a corrector's kick).
  void kick_by(T h) { kick(h, rate(rj_)); }
  /// A step of length h ending at time t: drift; then the state at its end,
  /// synchronized, into `field`; then the half kick h_next / 2 that opens
  /// the next step (h_next = 0: none, the state stays synchronized).
  void step(T h, T h_next, std::uint64_t step_number, body_field_storage<T>& field) {
    drift(h, step_number);
    const auto r = rate(rj_);
    kick(h / T(2), r);
    field_now(field);
    if (h_next != T(0)) kick(h_next / T(2), r);
  }
  /// The bodies after a partial step h from the synchronized state now (for
  /// an observation between step ends), leaving this state as it is.
  void partial_step_field(T h, body_field_storage<T>& field) const {
    wh_jacobi_planets c = *this;
    c.open(h);
    c.step(h, T(0), 0, field);
  }
  /// The bodies now (velocities as they are: call when synchronized).
  void field_now(body_field_storage<T>& f) const {
    f.position.resize(gm_.size()), f.velocity.resize(gm_.size());
    jacobi_to_inertial<T>(gm_, eta_, rj_, f.position);
    auto vj = vj_;
    vj[0] = vec3<T>::Zero();  // the barycentre is at rest
    jacobi_to_inertial<T>(gm_, eta_, vj, f.velocity);
    f.gm = gm_;
    f.kepler_gm = eta_.back();
    f.frame_acceleration = vec3<T>::Zero();
    f.hill.assign(gm_.size(), T(0));
    for (std::size_t i = 1; i < gm_.size(); ++i)
      f.hill[i] =
          hill_radius(gm_[0], gm_[i], vec3<T>(f.position[i] - f.position[0]), vec3<T>(f.velocity[i] - f.velocity[0]));
  }
  /// The system now (synchronized), heliocentric, at time t.
  nbody_planets<T> system(T t) const {
    body_field_storage<T> f;
    field_now(f);
    std::vector<massive_body<T>> p;
    for (std::size_t i = 1; i < gm_.size(); ++i)
      p.push_back({gm_[i], {f.position[i] - f.position[0], f.velocity[i] - f.velocity[0]}});
    return nbody_planets<T>(gm_[0], std::move(p), t);
  }

 private:
  void drift(T h, std::uint64_t step_number) {
    for (std::size_t i = 1; i < gm_.size(); ++i)
      if (!kepler_drift(rj_[i], vj_[i], h, eta_[i]).ok())
        throw numerical_failure("wisdom_holman: Kepler drift of planet " + std::to_string(i) +
                                " did not converge at step " + std::to_string(step_number));
  }
  void kick(T h, const std::vector<vec3<T>>& r) {
    for (std::size_t i = 1; i < gm_.size(); ++i) vj_[i] += h * r[i];
  }
  // The Jacobi interaction kick per unit time on each planet,
  // a'_i + eta_i r'_i / r'_i^3 (Rein & Tamayo 2015, eq. 15).
  std::vector<vec3<T>> rate(const std::vector<vec3<T>>& rj) const {
    const std::size_t nb = gm_.size();
    std::vector<vec3<T>> r(nb), a(nb, vec3<T>::Zero()), aj(nb);
    if (nb < 2) return aj;
    jacobi_to_inertial<T>(gm_, eta_, rj, r);
    for (std::size_t i = 0; i < nb; ++i)
      for (std::size_t j = i + 1; j < nb; ++j) {
        const vec3<T> d = r[j] - r[i];
        const T d2 = d.squaredNorm();
        const vec3<T> f = d / (d2 * std::sqrt(d2));
        a[i] += gm_[j] * f;
        a[j] -= gm_[i] * f;
      }
    inertial_to_jacobi<T>(gm_, a, aj);
    for (std::size_t i = 1; i < nb; ++i) {
      const T r2 = rj[i].squaredNorm();
      aj[i] += (eta_[i] / (r2 * std::sqrt(r2))) * rj[i];
    }
    aj[0] = vec3<T>::Zero();
    return aj;
  }

  std::vector<T> gm_, eta_;
  std::vector<vec3<T>> rj_, vj_;
};

}  // namespace detail

/// The Wisdom-Holman map; see the header comment.
///
///   keeler::nbody_planets<> planets(gm_star, {{gm_planet, planet_state}});
///   keeler::wisdom_holman wh(planets, {.dt = 15000 * keeler::constants::day, .threads = 2},
///                            keeler::no_force{}, keeler::hill_or_distance(1000.0));
///   wh.integrate(belt, 0.0, 1e8);   // heliocentric batch, in place
template <planetary_system System, class Force = no_force, class Removal = no_removal>
class wisdom_holman
    : public integrator_driver<wisdom_holman_options<typename System::scalar_type>, System, Force, Removal> {
  using driver = integrator_driver<wisdom_holman_options<typename System::scalar_type>, System, Force, Removal>;

 public:
  using typename driver::options_type;
  using typename driver::scalar_type;
  using stats_type = wisdom_holman_stats;
  static constexpr integrator_kind kind = integrator_kind::wisdom_holman;
  /// With nbody_planets the map integrates the planets along with the
  /// particles: system() is at the end of the last call.
  static constexpr bool carries_planets = is_nbody_planets_v<System>;

 private:
  using T = scalar_type;
  using driver::force_;
  using driver::opt_;
  using driver::removal_;
  using driver::system_;
  static_assert((detail::check_force_policy<Force, T>(), true));
  static_assert(!Force::velocity_dependent || midpoint_kick_accepted_v<Force>,
                "keeler::wisdom_holman: the force policy is velocity-dependent, and the symplectic map "
                "cannot apply such a force exactly in its kick. Wrap it as keeler::midpoint_kick<F> to "
                "accept a second-order, non-symplectic midpoint kick (docs/api.md)");
  static_assert(removal_rule<Removal, T>,
                "keeler::wisdom_holman: the Removal parameter is not a removal rule: it needs a default "
                "constructor and flag(const body_field<T>&, const particle_view<T>&, removal_cause*, "
                "std::int32_t*) const (docs/api.md)");
  static constexpr bool own_planets = carries_planets;
  static constexpr bool central = has_central_part_v<Force, T>;
  static constexpr bool velocity_dependent = Force::velocity_dependent;
  // Whether the kick takes a Kepler term out (own planets: the drift's GM;
  // a central policy: its phi G M_star): then the drift hands it 1/r^3.
  static constexpr bool kepler_term = own_planets || central;

 public:
  /// The planetary system, the step and threads, the force policy beyond
  /// the system's gravity, the removal rules.
  wisdom_holman(System system, options_type options, Force force = Force{}, Removal removal = Removal{})
      : driver(std::move(system), options, std::move(force), std::move(removal)) {
    constexpr const char* where = "wisdom_holman";
    detail::require_finite(where, "options.dt", options.dt);
    detail::require(options.dt > T(0), where, "options.dt", options.dt,
                    "must be > 0 (yr; the direction is that of t1 - t0)");
    detail::check_threads(where, options.threads);
    detail::require(options.segment_steps >= 1, where, "options.segment_steps", options.segment_steps, "must be >= 1");
    detail::require(options.chunk_particles >= 1, where, "options.chunk_particles", options.chunk_particles,
                    "must be >= 1");
    detail::require(is_symplectic_corrector_order(options.corrector), where, "options.corrector", options.corrector,
                    "must be 0 (none), 3, 5, 7, 11 or 17 (the orders of Wisdom, Holman & Touma 1996)");
  }

  /// Replaces the planets the map carries (e.g. read from a checkpoint).
  void reset_system(System s)
    requires carries_planets
  {
    system_ = std::move(s);
  }

  /// What identifies this integrator's setup in a checkpoint (ensemble.hpp):
  /// its kind, its step, whether it carries its planets, the masses, and the
  /// revisions of the Kepler drift's and the map's arithmetic (a run resumed
  /// with others would not be bitwise the run it continues), with planets
  /// from an ephemeris the revision of their tables, and the corrector's
  /// order if there is one.
  std::vector<double> fingerprint() const {
    std::vector<double> settings = {double(opt_.dt), own_planets ? 1.0 : 0.0, double(detail::kepler_drift_revision),
                                    double(detail::wisdom_holman_revision)};
    if constexpr (!own_planets) settings.push_back(double(detail::planet_table_revision));
    if (opt_.corrector != 0) settings.push_back(double(opt_.corrector));
    return this->fingerprint_of(kind, settings);
  }

  /// Advances the heliocentric particles from t0 to t1 in place (removed
  /// particles leave the batch and are recorded in removals()); calls the
  /// observer at its times in [t0, t1]. With nbody_planets, t0 must be the
  /// planets' epoch (the map carries them along; system() has them after).
  template <class Observer = no_observer>
    requires observer<std::remove_cvref_t<Observer>, T>
  wisdom_holman_stats integrate(particle_batch<T>& particles, T t0, T t1, Observer&& obs = Observer{}) {
    constexpr const char* where = "wisdom_holman::integrate";
    detail::check_span(where, t0, t1);
    if constexpr (own_planets) {
      const T tol = T(1e-9) * opt_.dt;
      detail::require(std::abs(t0 - system_.epoch()) <= tol, where, "t0", t0,
                      "must be the planets' epoch " + detail::format_value(system_.epoch()) +
                          " (the map integrates its planets along with the particles)");
    } else {
      detail::require(system_.covers(t0, t1), where, "t1", t1,
                      "lies outside the span the planetary system covers from t0 = " + detail::format_value(t0));
      if (opt_.corrector != 0) {
        const T dir = t1 >= t0 ? T(1) : T(-1);
        const T reach = (corrector_reach(detail::corrector_ops(opt_.corrector, opt_.dt, 1), opt_.dt) + T(1)) * opt_.dt;
        detail::require(system_.covers(t0 - dir * reach, t1 + dir * reach), where, "t1", t1,
                        "with the corrector of order " + std::to_string(opt_.corrector) +
                            ", the planetary system must also cover " + detail::format_value(reach) +
                            " yr before t0 and after t1 (where the corrector's drifts reach)");
      }
    }
    check_particles(particles, where);
    run r(*this, particles, t0, t1);
    r.integrate(obs);
    return r.stats;
  }

 private:
  using field_storage = body_field_storage<T>;

  // One integrate() call.
  struct run;

  // A chunk of particles in the frame of the run, with its per-particle
  // drift GM (for central policies) and scratch. Each thread writes its own
  // chunk every step: aligned to two cache lines, no two chunks share one.
  struct alignas(128) chunk {
    particle_batch<T> p;
    aligned_vector<T> drift_gm;                // only with a central policy
    aligned_vector<T> inv_r3;                  // 1/r^3 at the positions the last drift ended at (kepler_term only)
    aligned_vector<T> ax, ay, az;              // position-dependent accelerations at the step end
    aligned_vector<T> vx, vy, vz;              // kicked velocities (copies)
    aligned_vector<T> bx, by, bz, mx, my, mz;  // midpoint kick: velocity-dependent part, midpoint velocities
    std::vector<removal_cause> cause;
    std::vector<std::int32_t> body;
    std::vector<removal_record<T>> removed;
    std::uint64_t universal = 0, scalar = 0;
  };

  void check_particles(const particle_batch<T>& b, const char* where) const {
    detail::check_particles_for<Force>(b, where);
    if constexpr (central) {
      const T* beta = b.beta();
      unsigned bad = 0;
      for (std::size_t i = 0; i < b.size(); ++i) bad |= unsigned(!(beta[i] < T(1)));
      if (bad == 0) return;  // the message below, built per particle, only to name the first beta >= 1
      for (std::size_t i = 0; i < b.size(); ++i)
        detail::require(b.beta()[i] < T(1), where, "beta of particle id " + std::to_string(b.id(i)), b.beta()[i],
                        "must be < 1: the map's drift about G M (1 - beta) needs a bound Kepler problem "
                        "(Bulirsch-Stoer follows any beta)");
    }
  }

  // The field's gravity with the drift's Kepler term taken out, plus the
  // force policy's terms (both kinds, or one kind), into the chunk's a.
  // With inv_r3 (the chunk's inv_r3, fresh from a drift to these positions), the
  // Kepler term is k inv_r3 r, with the drift's own 1/r: the square root and
  // division of k r / |r|^3 are the drift's already (docs/wisdom_holman.md,
  // "Operations per particle-step").
  template <int Part>  // 0: all terms; 1: gravity and position-only terms; 2: velocity-dependent terms only
  void accelerations(const body_field<T>& field, const chunk& c, const T* vx, const T* vy, const T* vz, T* ax, T* ay,
                     T* az, const T* inv_r3 = nullptr) const {
    const std::size_t n = c.p.size();
    const particle_view<T> pv{c.p.x(), c.p.y(), c.p.z(), vx, vy, vz, c.p.beta(), n};
    const acceleration_view<T> av{ax, ay, az, n};
    if constexpr (Part != 2) {
      // Barycentric (own planets): every body, central k = the drift GM.
      // Heliocentric: the planets, central k = drift GM - G M_star (the
      // star's pull minus what the drift carries), the indirect term.
      const std::size_t first = own_planets ? 0 : 1;
      const T kgm = own_planets ? field.kepler_gm : T(0);
      const auto gravity = [&](auto k) {
        if (inv_r3)
          detail::add_field_gravity(field, first, n, c.p.x(), c.p.y(), c.p.z(), ax, ay, az,
                                    detail::central_known_cube<decltype(k), T>{k, inv_r3}, field.frame_acceleration,
                                    true);
        else
          detail::add_field_gravity(field, first, n, c.p.x(), c.p.y(), c.p.z(), ax, ay, az, k, field.frame_acceleration,
                                    true);
      };
      if constexpr (central) {
        // drift_gm holds the drift GM (barycentric) or drift GM - G M_star (heliocentric).
        gravity(detail::particle_central<T>{c.drift_gm.data()});
      } else if constexpr (own_planets) {
        gravity(detail::shared_central<T>{kgm});
      } else {
        detail::add_field_gravity(field, first, n, c.p.x(), c.p.y(), c.p.z(), ax, ay, az, detail::no_central{},
                                  field.frame_acceleration, true);
      }
    } else {
      std::fill(ax, ax + n, T(0)), std::fill(ay, ay + n, T(0)), std::fill(az, az + n, T(0));
    }
    if constexpr (Part == 0)
      force_.add_acceleration(field, pv, av);
    else if constexpr (Part == 1)
      detail::add_acceleration_part<false>(force_, field, pv, av);
    else
      detail::add_acceleration_part<true>(force_, field, pv, av);
  }

  // The kick of length tau from the chunk's velocities at positions r in
  // `field`: out = v + tau a(r, v), the velocity-dependent terms by the
  // explicit midpoint rule. With position-only forces a (the chunk's ax..)
  // is computed once per step end and reused; with velocity-dependent ones
  // ax holds the position part and the rest is evaluated here.
  void kick(const body_field<T>& field, chunk& c, T tau, T* ox, T* oy, T* oz) const {
    const std::size_t n = c.p.size();
    if constexpr (!velocity_dependent) {
      detail::add_scaled(n, ox, c.p.vx(), c.ax.data(), tau);
      detail::add_scaled(n, oy, c.p.vy(), c.ay.data(), tau);
      detail::add_scaled(n, oz, c.p.vz(), c.az.data(), tau);
    } else {
      // a0 = a_pos + a_vel(v); v_mid = v + tau/2 a0; v' = v + tau (a_pos + a_vel(v_mid)).
      auto &bx = c.bx, &by = c.by, &bz = c.bz, &mx = c.mx, &my = c.my, &mz = c.mz;
      bx.resize(n), by.resize(n), bz.resize(n), mx.resize(n), my.resize(n), mz.resize(n);
      accelerations<2>(field, c, c.p.vx(), c.p.vy(), c.p.vz(), bx.data(), by.data(), bz.data());
      for (std::size_t i = 0; i < n; ++i) {
        mx[i] = c.p.vx()[i] + T(0.5) * tau * (c.ax[i] + bx[i]);
        my[i] = c.p.vy()[i] + T(0.5) * tau * (c.ay[i] + by[i]);
        mz[i] = c.p.vz()[i] + T(0.5) * tau * (c.az[i] + bz[i]);
      }
      accelerations<2>(field, c, mx.data(), my.data(), mz.data(), bx.data(), by.data(), bz.data());
      for (std::size_t i = 0; i < n; ++i) {
        ox[i] = c.p.vx()[i] + tau * (c.ax[i] + bx[i]);
        oy[i] = c.p.vy()[i] + tau * (c.ay[i] + by[i]);
        oz[i] = c.p.vz()[i] + tau * (c.az[i] + bz[i]);
      }
    }
  }

  // The chunk's position-dependent accelerations at a step end (all of a
  // for position-only forces, the position part otherwise); drifted: the
  // positions are those the chunk's last drift ended at, and its inv_r3 holds
  // their 1/r^3.
  void step_end_accelerations(const body_field<T>& field, chunk& c, bool drifted) const {
    const std::size_t n = c.p.size();
    c.ax.resize(n), c.ay.resize(n), c.az.resize(n);
    const T* inv_r3 = kepler_term && drifted ? c.inv_r3.data() : nullptr;
    if constexpr (velocity_dependent)
      accelerations<1>(field, c, c.p.vx(), c.p.vy(), c.p.vz(), c.ax.data(), c.ay.data(), c.az.data(), inv_r3);
    else
      accelerations<0>(field, c, c.p.vx(), c.p.vy(), c.p.vz(), c.ax.data(), c.ay.data(), c.az.data(), inv_r3);
  }

  // Kicks the chunk's velocities in place by tau.
  void kick_in_place(const body_field<T>& field, chunk& c, T tau) const {
    if constexpr (!velocity_dependent) {
      kick(field, c, tau, c.p.vx(), c.p.vy(), c.p.vz());
    } else {
      const std::size_t n = c.p.size();
      c.vx.resize(n), c.vy.resize(n), c.vz.resize(n);
      kick(field, c, tau, c.vx.data(), c.vy.data(), c.vz.data());
      std::copy(c.vx.begin(), c.vx.end(), c.p.vx());
      std::copy(c.vy.begin(), c.vy.end(), c.p.vy());
      std::copy(c.vz.begin(), c.vz.end(), c.p.vz());
    }
  }

  // The chunk's particles heliocentric with velocities kicked by tau
  // (synchronized at a step end: tau = h / 2), appended to out.
  void heliocentric_kicked(const body_field<T>& field, chunk& c, T tau, particle_batch<T>& out) const {
    const std::size_t n = c.p.size();
    c.vx.resize(n), c.vy.resize(n), c.vz.resize(n);
    kick(field, c, tau, c.vx.data(), c.vy.data(), c.vz.data());
    const vec3<T> rs = field.position[0], vs = field.velocity[0];
    for (std::size_t i = 0; i < n; ++i)
      out.push_back(c.p.id(i), vec3<T>(c.p.position(i) - rs), vec3<T>(vec3<T>(c.vx[i], c.vy[i], c.vz[i]) - vs),
                    c.p.beta()[i]);
  }

  // The Kepler drift of a chunk by h (each particle about its own GM if the
  // policy is central).
  // With a Kepler term in the kick, the drift also leaves 1/r^3 at the
  // new positions in c.inv_r3.
  batch_drift_result drift(chunk& c, T h, T kepler_gm) const {
    T* inv_r3 = nullptr;
    if constexpr (kepler_term) c.inv_r3.resize(c.p.size()), inv_r3 = c.inv_r3.data();
    if constexpr (central) {
      const T* g = c.drift_gm.data();
      const T shift = own_planets ? T(0) : system_.gm_star();  // heliocentric drift_gm holds drift GM - G M_star
      return detail::kepler_drift_range(
          c.p, 0, c.p.size(), h, [g, shift](std::size_t i) { return g[i] + shift; }, inv_r3);
    } else {
      detail::check_drift_args("kepler_drift (batch)", h, kepler_gm);
      return detail::kepler_drift_range(
          c.p, 0, c.p.size(), h, [kepler_gm](std::size_t) { return kepler_gm; }, inv_r3);
    }
  }
};

template <planetary_system System, class Force, class Removal>
struct wisdom_holman<System, Force, Removal>::run {
  wisdom_holman& wh;
  particle_batch<T>& out;
  T t0, t1, dir, h;         // h: the signed full step
  std::uint64_t full = 0;   // whole steps
  T last = T(0);            // the signed last step (= h unless partial)
  std::uint64_t steps = 0;  // all steps
  std::vector<chunk> chunks;
  wisdom_holman_stats stats;
  // Own planets (nbody_planets) or the ephemeris' fields.
  std::vector<detail::wh_jacobi_planets<T>> planets;  // 0 or 1 element
  T kepler_gm = T(0);
  // An observation: at step end k, or by a partial step from step end k.
  struct observation {
    T t;
    std::uint64_t k;
    T partial;  // 0: at the step end
  };
  std::vector<observation> requested;  // in time order
  std::size_t next_obs = 0;            // the first not yet taken by a pass
  // The corrector's order (0: none), and how far the mapping state runs
  // ahead of the step grid: h / 2 with a corrector (symplectic_corrector.hpp).
  unsigned corrector = 0;
  T ahead = T(0);

  // A corrector's operations from chain time t, with the bodies at each of
  // its kicks, and where it leaves them: `after` (the frame's origin for the
  // particles' way out) and, for own planets, the planets themselves.
  struct corrector_path {
    std::vector<corrector_op<T>> ops;
    T t = T(0);
    std::vector<field_storage> kick_fields;
    field_storage after;
    std::vector<detail::wh_jacobi_planets<T>> planets;  // own planets: 1 element
  };

  run(wisdom_holman& w, particle_batch<T>& b, T a, T z) : wh(w), out(b), t0(a), t1(z) {
    dir = t1 >= t0 ? T(1) : T(-1);
    h = dir * wh.opt_.dt;
    const T span = std::abs(t1 - t0), dt = wh.opt_.dt;
    full = std::uint64_t(std::floor(span / dt));
    T rem = span - T(full) * dt;
    if (rem <= T(1e-9) * dt)
      rem = T(0);  // t1 on the grid (to within 1e-9 of a step)
    else if (dt - rem <= T(1e-9) * dt)
      ++full, rem = T(0);
    steps = full + (rem > T(0) ? 1 : 0);
    last = rem > T(0) ? dir * rem : h;
    corrector = wh.opt_.corrector;
    if (corrector != 0) {
      detail::require(rem == T(0), where_, "t1", t1,
                      "must lie a whole number of steps dt = " + detail::format_value(dt) + " from t0 = " +
                          detail::format_value(t0) + " with a symplectic corrector (its steps must all be equal)");
      ahead = h / T(2);
    }
  }

  T step_length(std::uint64_t k) const { return k == steps ? last : h; }  // k = 1..steps
  T time_at(std::uint64_t k) const { return k == steps ? t1 : t0 + T(k) * h; }
  // The time of the mapping state at step end k (see `ahead`).
  T chain_time(std::uint64_t k) const { return time_at(k) + ahead; }

  void field_at_step(std::uint64_t k, field_storage& f) const {
    if constexpr (own_planets) {
      (void)k, (void)f;
    } else {
      wh.system_.field_at(chain_time(k), f);
      f.kepler_gm = wh.system_.gm_star();
    }
  }

  // The bodies of a corrector path at chain time t.
  void path_bodies(const corrector_path& p, T t, field_storage& f) const {
    if constexpr (own_planets) {
      (void)t;
      p.planets[0].field_now(f);
    } else {
      wh.system_.field_at(t, f);
      f.kepler_gm = wh.system_.gm_star();
    }
  }

  // The path of `ops` from chain time t, the own planets starting at `from`.
  corrector_path make_path(std::vector<corrector_op<T>> ops, T t, const detail::wh_jacobi_planets<T>* from) const {
    corrector_path p;
    p.ops = std::move(ops), p.t = t;
    if constexpr (own_planets) p.planets.push_back(*from);
    T tau = T(0);
    for (const auto& o : p.ops) {
      if (o.what == corrector_op<T>::kind::drift) {
        tau += o.length;
        if constexpr (own_planets) p.planets[0].drift_by(o.length);
      } else {
        path_bodies(p, t + tau, p.kick_fields.emplace_back());
        if constexpr (own_planets) p.planets[0].kick_by(o.length);
      }
    }
    path_bodies(p, t + tau, p.after);
    return p;
  }

  // The way out of the mapping coordinates at step end k (synchronized).
  corrector_path exit_path(std::uint64_t k, const detail::wh_jacobi_planets<T>* planets_there) const {
    return make_path(corrector_exit(corrector, h), chain_time(k), planets_there);
  }

  // A chunk along a corrector path (its drift failures, if any, leave those
  // particles where they were; the run's next drift removes them).
  void follow(const corrector_path& p, chunk& c) const {
    T tau = T(0);
    std::size_t j = 0;
    bool drifted = false;
    for (const auto& o : p.ops) {
      if (o.what == corrector_op<T>::kind::drift) {
        (void)wh.drift(c, o.length, kepler_gm);
        tau += o.length, drifted = true;
      } else {
        const auto f = p.kick_fields[j++].view(p.t + tau);
        wh.step_end_accelerations(f, c, drifted);
        wh.kick_in_place(f, c, o.length);
        drifted = false;
      }
    }
  }

  // The observations of one pass of the threads: the requested ones up to
  // step end k_last, the bodies at each partial step's time (ghost), and
  // each one's parts from the chunks (snaps[o][c]).
  struct pass_observations {
    std::size_t first = 0;
    std::vector<const observation*> list;
    std::vector<field_storage> ghost;
    std::vector<corrector_path> exits;  // with a corrector: the way out at each observation's step end
    std::vector<std::vector<particle_batch<T>>> snaps;
  };

  void integrate(auto& obs) {
    const field_storage start = start_frame();
    const std::size_t n = out.size();
    chunks.resize(detail::wh_chunk_count(n, wh.opt_.threads, wh.opt_.chunk_particles));
    schedule(obs);
    if (steps == 0) {  // t1 = t0: the particles as they are
      for (; next_obs < requested.size(); ++next_obs)
        obs(requested[next_obs].t, static_cast<const particle_batch<T>&>(out));
      return;
    }
    // The opening half kick, and the observations at t0: done by each chunk
    // at the start of the first segment's pass (one pass of the threads
    // fewer per call: each pass wakes the pool's workers).
    const T h1 = step_length(1);
    auto at0 = take_observations(0, [&](std::uint64_t) -> const field_storage& { return start; });
    // With a corrector, the way into the mapping coordinates; the map
    // starts from where it leaves the bodies.
    corrector_path entry;
    if (corrector != 0) {
      entry = make_path(corrector_entry(corrector, h), t0, own_planets ? &planets[0] : nullptr);
      if constexpr (own_planets) planets[0] = entry.planets[0];
    }
    if constexpr (own_planets) planets[0].open(h1);
    const auto f0 = (corrector != 0 ? entry.after : start).view(chain_time(0));
    const vec3<T> rs0 = start.position[0], vs0 = start.velocity[0];
    const auto open_chunk = [&](std::size_t c) {
      fill_chunk(c, rs0, vs0);
      auto& ch = chunks[c];
      // The observations at t0 see the state as given (before a corrector's
      // way in; without one, f0 is the field at t0).
      const auto fs = start.view(t0);
      wh.step_end_accelerations(fs, ch, false);
      for (std::size_t o = 0; o < at0.list.size(); ++o)
        observe_chunk(fs, ch, T(0), *at0.list[o], at0.ghost[o], at0.snaps[o][c]);
      if (corrector != 0) {
        follow(entry, ch);
        wh.step_end_accelerations(f0, ch, false);
      }
      wh.kick_in_place(f0, ch, h1 / T(2));
    };
    // Segments: the planets first, then the chunks; after the last step,
    // each chunk back to heliocentric at the end (the planets' last field).
    field_storage end;
    corrector_path way_out;  // with a corrector, at the last step end
    for (std::uint64_t k0 = 0; k0 < steps;) {
      const std::uint64_t k1 = std::min<std::uint64_t>(steps, k0 + wh.opt_.segment_steps);
      std::vector<field_storage> fields = planets_segment(k0, k1, end);  // fields[i]: the step end k0 + 1 + i
      auto seg = take_observations(k1, [&](std::uint64_t k) -> const field_storage& { return fields[k - k0 - 1]; });
      if (corrector != 0 && k1 == steps) {
        way_out = exit_path(steps, own_planets ? &planets[0] : nullptr);
        end = way_out.after;
      }
      detail::run_dynamic(wh.opt_.threads, chunks.size(), [&](std::size_t c) {
        if (k0 == 0) open_chunk(c);
        run_chunk(chunks[c], fields, k0, k1, seg.list, seg.ghost, seg.exits, seg.snaps, c);
        if (k1 != steps) return;
        if (corrector != 0) follow(way_out, chunks[c]);
        shift(chunks[c].p, vec3<T>(-end.position[0]), vec3<T>(-end.velocity[0]));
      });
      if (k0 == 0) deliver(obs, at0);
      deliver(obs, seg);
      k0 = k1;
    }
    finish(n, way_out);
  }

  // The frame: barycentric for own planets (the star's barycentric state),
  // heliocentric otherwise; the bodies at t0 in it.
  field_storage start_frame() {
    field_storage start;
    if constexpr (own_planets) {
      planets.emplace_back(wh.system_);
      planets[0].field_now(start);
      kepler_gm = planets[0].total_gm();
    } else {
      wh.system_.field_at(t0, start);
      start.kepler_gm = wh.system_.gm_star();
      kepler_gm = wh.system_.gm_star();
    }
    return start;
  }

  // Chunk c: its particles of the batch, moved into the map's frame by
  // (rs0, vs0) (filled by the threads, in the first segment's pass).
  void fill_chunk(std::size_t c, const vec3<T>& rs0, const vec3<T>& vs0) {
    const std::size_t n = out.size(), nchunks = chunks.size();
    auto& ch = chunks[c];
    ch.p = out.slice(n * c / nchunks, n * (c + 1) / nchunks);
    shift(ch.p, rs0, vs0);
    if constexpr (central) {
      // Each particle's drift GM: kepler_gm - phi G M_star; stored for the
      // heliocentric frame as (drift GM - G M_star), the kick's central k.
      aligned_vector<T> phi(ch.p.size(), T(0));
      wh.force_.add_central_fraction(particle_view<T>::of(ch.p), phi.data());
      ch.drift_gm.resize(ch.p.size());
      const T gs = wh.system_.gm_star();
      for (std::size_t i = 0; i < ch.p.size(); ++i)
        ch.drift_gm[i] = own_planets ? kepler_gm - phi[i] * gs : -phi[i] * gs;
    }
  }

  // The observer's times as observations: the step end k at or before each,
  // and the partial step from there.
  void schedule(auto& obs) {
    for (const T t : detail::observation_times(obs, t0, t1)) {
      const T x = std::abs(t - t0) / wh.opt_.dt;
      std::uint64_t k = std::min<std::uint64_t>(std::uint64_t(std::floor(x)), steps);
      if (k < steps && std::abs(time_at(k + 1) - t) <= T(1e-9) * wh.opt_.dt) ++k;
      const T rest = t - time_at(k);
      const T partial = std::abs(rest) <= T(1e-9) * wh.opt_.dt ? T(0) : rest;
      detail::require(corrector == 0 || partial == T(0), where_, "observation time", t,
                      "must fall on a step end t0 + k dt with a symplectic corrector (dt = " +
                          detail::format_value(wh.opt_.dt) + ")");
      requested.push_back({t, k, partial});
    }
  }

  // The observations not taken yet up to step end k_last; field_at(k): the
  // bodies at step end k, from which a partial step's bodies are computed.
  template <class FieldAt>
  pass_observations take_observations(std::uint64_t k_last, FieldAt&& field_at) {
    pass_observations p;
    p.first = next_obs;
    while (next_obs < requested.size() && requested[next_obs].k <= k_last) p.list.push_back(&requested[next_obs++]);
    p.ghost.resize(p.list.size());
    for (std::size_t o = 0; o < p.list.size(); ++o)
      if (p.list[o]->partial != T(0)) ghost_field(field_at(p.list[o]->k), p.list[o]->k, p.list[o]->partial, p.ghost[o]);
    if (corrector != 0)
      for (const observation* o : p.list) {
        if (o->k == 0) {  // at t0: the state as given
          p.exits.emplace_back();
        } else if constexpr (own_planets) {
          const detail::wh_jacobi_planets<T> there(nbody_at(field_at(o->k), o->k));
          p.exits.push_back(exit_path(o->k, &there));
        } else {
          p.exits.push_back(exit_path(o->k, nullptr));
        }
      }
    p.snaps.assign(p.list.size(), std::vector<particle_batch<T>>(chunks.size()));
    return p;
  }

  // A pass's observations, each from its chunks' parts, to the observer.
  void deliver(auto& obs, pass_observations& p) {
    for (std::size_t o = 0; o < p.snaps.size(); ++o) {
      particle_batch<T> all;
      for (auto& part : p.snaps[o]) all.append(part);
      obs(requested[p.first + o].t, static_cast<const particle_batch<T>&>(all));
    }
  }

  // The bodies at step ends k0 + 1 .. k1 (the map's own planets stepped,
  // or the ephemeris read); after the last step, their field in `end`.
  std::vector<field_storage> planets_segment(std::uint64_t k0, std::uint64_t k1, field_storage& end) {
    std::vector<field_storage> fields(k1 - k0);
    for (std::uint64_t k = k0 + 1; k <= k1; ++k) {
      auto& f = fields[k - k0 - 1];
      if constexpr (own_planets)
        planets[0].step(step_length(k), k < steps ? step_length(k + 1) : T(0), k, f);
      else
        field_at_step(k, f);
    }
    if (k1 == steps) {
      if constexpr (own_planets)
        planets[0].field_now(end);
      else
        end.position = {vec3<T>::Zero()}, end.velocity = {vec3<T>::Zero()};
    }
    return fields;
  }

  // Back to the caller's batch, in input order; the removals and counts.
  void finish(std::size_t n, const corrector_path& way_out) {
    particle_batch<T> result;
    result.reserve(n);
    std::vector<removal_record<T>> fresh;
    for (auto& ch : chunks) {
      result.append(ch.p);
      stats.universal_drifts += ch.universal, stats.scalar_drifts += ch.scalar;
      fresh.insert(fresh.end(), ch.removed.begin(), ch.removed.end());
    }
    out = std::move(result);
    wh.record_removals(std::move(fresh), dir);
    stats.steps = steps;
    if constexpr (own_planets) wh.system_ = (corrector != 0 ? way_out.planets[0] : planets[0]).system(t1);
  }

  static constexpr const char* where_ = "wisdom_holman::integrate";

  // Moves a batch by (dr, dv): frame changes.
  static void shift(particle_batch<T>& b, const vec3<T>& dr, const vec3<T>& dv) {
    T* component[6] = {b.x(), b.y(), b.z(), b.vx(), b.vy(), b.vz()};
    const T d[6] = {dr.x(), dr.y(), dr.z(), dv.x(), dv.y(), dv.z()};
    for (int k = 0; k < 6; ++k)
      for (std::size_t i = 0; i < b.size(); ++i) component[k][i] += d[k];
  }

  // The bodies at the observation time `partial` after step end k (whose field is f).
  void ghost_field(const field_storage& f, std::uint64_t k, T partial, field_storage& g) const {
    if constexpr (own_planets) {
      (void)f, (void)k;
      // The planets are at step end k now only while the segment's pass is
      // at k; the pass is over, so take them from the recorded field.
      detail::wh_jacobi_planets<T> p(nbody_at(f, k));
      p.partial_step_field(partial, g);
    } else {
      (void)f;
      wh.system_.field_at(time_at(k) + partial, g);
      g.kepler_gm = wh.system_.gm_star();
    }
  }
  // The star and planets of a (barycentric, synchronized) field as nbody_planets.
  nbody_planets<T> nbody_at(const field_storage& f, std::uint64_t k) const {
    std::vector<massive_body<T>> p;
    for (std::size_t i = 1; i < f.gm.size(); ++i)
      p.push_back({f.gm[i], {f.position[i] - f.position[0], f.velocity[i] - f.velocity[0]}});
    return nbody_planets<T>(f.gm[0], std::move(p), time_at(k));
  }

  // The chunk at observation o: at its step end (velocities kicked by the
  // half step h_k / 2 from the drifted state), or by a partial step from there.
  // A chunk's particles, drift GMs and accelerations, to observe on.
  static chunk copy_of(const chunk& ch) {
    chunk g;
    g.p = ch.p;
    g.drift_gm = ch.drift_gm;
    g.ax = ch.ax, g.ay = ch.ay, g.az = ch.az;
    return g;
  }

  // With a corrector (`out` given), the synchronized copy leaves the
  // mapping coordinates along `out` first.
  void observe_chunk(const body_field<T>& f, chunk& ch, T half, const observation& o, const field_storage& ghost,
                     particle_batch<T>& snap, const corrector_path* out = nullptr) const {
    if (out != nullptr) {
      chunk g = copy_of(ch);
      wh.kick_in_place(f, g, half);
      follow(*out, g);
      shift(g.p, vec3<T>(-out->after.position[0]), vec3<T>(-out->after.velocity[0]));
      snap.append(g.p);
      return;
    }
    if (o.partial == T(0)) {
      wh.heliocentric_kicked(f, ch, half, snap);
      return;
    }
    chunk g = copy_of(ch);  // synchronized, then kick - drift - kick by the partial step
    if (half != T(0)) wh.kick_in_place(f, g, half);
    wh.kick_in_place(f, g, o.partial / T(2));
    auto drifted = wh.drift(g, o.partial, kepler_gm);
    (void)drifted;  // a failed drift leaves that particle where it was; the run removes it
    const auto gf = ghost.view(o.t);
    wh.step_end_accelerations(gf, g, true);
    wh.heliocentric_kicked(gf, g, o.partial / T(2), snap);
  }

  void run_chunk(chunk& c, const std::vector<field_storage>& fields, std::uint64_t k0, std::uint64_t k1,
                 const std::vector<const observation*>& seg_obs, const std::vector<field_storage>& ghost,
                 const std::vector<corrector_path>& exits, std::vector<std::vector<particle_batch<T>>>& snaps,
                 std::size_t ci) const {
    std::size_t o = 0;
    std::uint64_t universal = 0, scalar = 0;  // counted here, stored once: see chunk
    for (std::uint64_t k = k0 + 1; k <= k1; ++k) {
      const T hk = step_length(k), t = time_at(k);
      const auto field = fields[k - k0 - 1].view(chain_time(k));
      auto drifted = wh.drift(c, hk, kepler_gm);
      universal += drifted.universal, scalar += drifted.universal_scalar;
      wh.step_end_accelerations(field, c, true);
      const std::size_t n = c.p.size();
      c.cause.assign(n, removal_cause::none);
      c.body.assign(n, -1);
      for (std::size_t i : drifted.failed) c.cause[i] = removal_cause::solver_failure;
      wh.removal_.flag(field, particle_view<T>::of(c.p), c.cause.data(), c.body.data());
      const std::size_t nremoved = detail::count_flagged(n, c.cause.data());
      for (; o < seg_obs.size() && seg_obs[o]->k == k; ++o)
        observe_chunk(field, c, hk / T(2), *seg_obs[o], ghost[o], snaps[o][ci], exits.empty() ? nullptr : &exits[o]);
      if (nremoved > 0) {
        // The removed particles only, heliocentric, velocities synchronized.
        chunk gone;
        for (std::size_t i = 0; i < n; ++i) {
          if (c.cause[i] == removal_cause::none) continue;
          gone.p.push_back(c.p, i);
          gone.ax.push_back(c.ax[i]), gone.ay.push_back(c.ay[i]), gone.az.push_back(c.az[i]);
          if constexpr (central) gone.drift_gm.push_back(c.drift_gm[i]);
        }
        particle_batch<T> synced;
        wh.heliocentric_kicked(field, gone, hk / T(2), synced);
        for (std::size_t i = 0, g = 0; i < n; ++i) {
          if (c.cause[i] == removal_cause::none) continue;
          removal_record<T> rec;
          rec.id = c.p.id(i), rec.t = t, rec.cause = c.cause[i], rec.body = c.body[i];
          rec.heliocentric = synced.state(g++);
          rec.beta = c.p.beta()[i];
          c.removed.push_back(rec);
        }
      }
      // The merged kick: the closing half of this step and the opening half of the next.
      wh.kick_in_place(field, c, k < steps ? (hk + step_length(k + 1)) / T(2) : hk / T(2));
      if (nremoved > 0) {
        const auto& cause = c.cause;
        if constexpr (central) {
          std::size_t w = 0;
          for (std::size_t i = 0; i < n; ++i)
            if (cause[i] == removal_cause::none) c.drift_gm[w++] = c.drift_gm[i];
          c.drift_gm.resize(w);
        }
        c.p.remove_if([&](std::size_t i) { return cause[i] != removal_cause::none; });
      }
    }
    c.universal += universal, c.scalar += scalar;
  }
};

KEELER_NAMESPACE_END
