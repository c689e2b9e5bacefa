// keeler/forces/force.hpp — force policies: what they are (a concept), what
// they may declare, and sums of them.
//
// One contract for every integrator. The gravity of the planetary system —
// the star and the planets as point masses, with the indirect term in the
// heliocentric frame — is part of every integrator (the Wisdom-Holman map
// splits it into its Kepler drift and kick, Bulirsch-Stoer evaluates it in
// its vector lanes); a force policy is everything else that acts on the test
// particles: radiation pressure, Poynting-Robertson drag, gas drag. The
// same policy means the same physics in every integrator:
//
//   | expression                          | meaning                                     |
//   |-------------------------------------|---------------------------------------------|
//   | F::velocity_dependent               | constexpr bool: reads the velocities        |
//   | f.add_acceleration(field, p, accel) | accel[i] += a(particle i) for i in [0, p.n) |
//
// with field a body_field<T> (the massive bodies at the particles' time, in
// their frame), p a particle_view<T> (positions, velocities, beta) and accel
// an acceleration_view<T>. Optional declarations, each read by some
// integrator:
//
//   | expression                          | meaning                                     |
//   |-------------------------------------|---------------------------------------------|
//   | F::star_only                        | constexpr bool: reads only body 0 of the    |
//   |                                     | field (not the time, planets or frame)      |
//   | F::uses_beta                        | constexpr bool: reads p.beta                |
//   | f.add_central_fraction(p, phi)      | phi[i] += the fraction of the star's        |
//   |                                     | Newtonian pull that the policy's own        |
//   |                                     | acceleration cancels for particle i         |
//
// A central fraction phi says that a(particle) contains the term
// +phi G M_star (r - r_star) / |r - r_star|^3 (radiation pressure: phi =
// beta). An integrator with a Kepler drift may move that term into the drift
// (GM (1 - phi)) and take it back out of the kick; one without evaluates it
// with the rest. Either way the total force is the same.
//
// Misuses caught at compile time (tests/compile_fail): a type that is not a
// policy; a policy that contains point_mass_gravity (counted twice, the
// integrator has it already); a velocity-dependent policy given to the
// Wisdom-Holman map without the explicit opt-in midpoint_kick<F>.
#pragma once

#include <keeler/core/body_field.hpp>
#include <keeler/core/config.hpp>
#include <keeler/core/elements.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/instruction_set.hpp>
#include <keeler/core/particle_batch.hpp>
#include <keeler/core/vector.hpp>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// What a force policy must provide (see the header's table).
template <class F, class T = double>
concept force_policy =
    std::copy_constructible<F> &&
    requires(const F& f, const body_field<T>& field, const particle_view<T>& p, const acceleration_view<T>& a) {
      typename std::bool_constant<F::velocity_dependent>;
      { f.add_acceleration(field, p, a) } -> std::same_as<void>;
    };

/// Whether policy F declares that it reads only the star (see the header).
template <class F>
inline constexpr bool star_only_v = requires { requires F::star_only; };

/// Whether policy F reads the particles' beta.
template <class F>
inline constexpr bool uses_beta_v = requires { requires F::uses_beta; };

/// Whether F is (or contains) the gravity of the planetary system, which
/// every integrator already includes.
template <class F>
inline constexpr bool system_gravity_v = requires { requires F::system_gravity; };

/// Whether policy F declares a central fraction (see the header).
template <class F, class T = double>
inline constexpr bool has_central_part_v =
    requires(const F& f, const particle_view<T>& p, T* phi) { f.add_central_fraction(p, phi); };

/// The sum of force policies, itself a policy: velocity-dependent,
/// beta-reading or central if any term is; star-only if every term is.
///
///   keeler::force_sum<keeler::radiation_force<>, my_drag> f{keeler::radiation_force<>{}, my_drag{0.1}};
template <class... Forces>
struct force_sum {
  std::tuple<Forces...> terms;

  force_sum() = default;
  explicit force_sum(Forces... fs)
    requires(sizeof...(Forces) > 0)
      : terms(std::move(fs)...) {}

  static constexpr bool velocity_dependent = (Forces::velocity_dependent || ...);
  static constexpr bool star_only = (star_only_v<Forces> && ...);
  static constexpr bool uses_beta = (uses_beta_v<Forces> || ...);
  static constexpr bool system_gravity = (system_gravity_v<Forces> || ...);

  template <class T>
  void add_acceleration(const body_field<T>& field, const particle_view<T>& p, const acceleration_view<T>& a) const {
    std::apply([&](const auto&... f) { (f.add_acceleration(field, p, a), ...); }, terms);
  }

  /// Only the terms whose velocity_dependent equals VelocityDependent (the
  /// Wisdom-Holman midpoint kick evaluates the two kinds differently).
  template <bool VelocityDependent, class T>
  void add_acceleration_part(const body_field<T>& field, const particle_view<T>& p,
                             const acceleration_view<T>& a) const {
    std::apply(
        [&](const auto&... f) {
          (
              [&](const auto& term) {
                if constexpr (std::remove_cvref_t<decltype(term)>::velocity_dependent == VelocityDependent)
                  term.add_acceleration(field, p, a);
              }(f),
              ...);
        },
        terms);
  }

  template <class T>
  void add_central_fraction(const particle_view<T>& p, T* phi) const
    requires(has_central_part_v<Forces, T> || ...)
  {
    std::apply(
        [&](const auto&... f) {
          (
              [&](const auto& term) {
                if constexpr (has_central_part_v<std::remove_cvref_t<decltype(term)>, T>)
                  term.add_central_fraction(p, phi);
              }(f),
              ...);
        },
        terms);
  }
};

/// No force beyond the planetary system's gravity.
using no_force = force_sum<>;

/// The explicit opt-in for a velocity-dependent force in the Wisdom-Holman
/// map. The map's kick is exact for forces that depend on positions only,
/// and then the map is symplectic; a velocity-dependent term (PR drag, gas
/// drag) turns the kick into the flow of dv/dt = a(r, v), which the map then
/// applies with the explicit midpoint rule (two evaluations of the
/// velocity-dependent terms per kick, second order, no longer symplectic).
/// Other integrators treat midpoint_kick<F> exactly as F.
///
///   keeler::wisdom_holman<System, keeler::midpoint_kick<keeler::radiation_force<>>> wh(...);
template <class F>
struct midpoint_kick {
  F force;

  midpoint_kick() = default;
  explicit midpoint_kick(F f) : force(std::move(f)) {}

  static constexpr bool velocity_dependent = F::velocity_dependent;
  static constexpr bool star_only = star_only_v<F>;
  static constexpr bool uses_beta = uses_beta_v<F>;
  static constexpr bool system_gravity = system_gravity_v<F>;
  static constexpr bool midpoint_kick_accepted = true;

  template <class T>
  void add_acceleration(const body_field<T>& field, const particle_view<T>& p, const acceleration_view<T>& a) const {
    force.add_acceleration(field, p, a);
  }
  template <class T>
  void add_central_fraction(const particle_view<T>& p, T* phi) const
    requires has_central_part_v<F, T>
  {
    force.add_central_fraction(p, phi);
  }
};

/// Whether F carries the opt-in midpoint_kick (see there).
template <class F>
inline constexpr bool midpoint_kick_accepted_v = requires { requires F::midpoint_kick_accepted; };

namespace detail {

/// The policy's terms whose velocity_dependent equals V, for any policy: a
/// force_sum evaluates its matching terms, a midpoint_kick its wrapped
/// policy's, a single policy itself or nothing.
template <bool V, class F, class T>
void add_acceleration_part(const F& f, const body_field<T>& field, const particle_view<T>& p,
                           const acceleration_view<T>& a) {
  if constexpr (requires { f.template add_acceleration_part<V>(field, p, a); })
    f.template add_acceleration_part<V>(field, p, a);
  else if constexpr (requires { f.force; } && midpoint_kick_accepted_v<F>)
    add_acceleration_part<V>(f.force, field, p, a);
  else if constexpr (F::velocity_dependent == V)
    f.add_acceleration(field, p, a);
}

/// Whether every particle has a finite state with r != 0 (check_state's
/// rules) and, if beta_zero, beta = 0: one pass over the arrays that
/// vectorizes, with no per-particle message to build. |x| <= max is false
/// for NaN and +-inf alike; x^2 + y^2 + z^2 > 0 (terms >= 0, so in any order
/// of summation) is r.squaredNorm() > 0.
template <class T>
[[gnu::always_inline]] inline unsigned input_check_failures(std::size_t n, const T* __restrict x, const T* __restrict y,
                                                            const T* __restrict z, const T* __restrict vx,
                                                            const T* __restrict vy, const T* __restrict vz,
                                                            const T* __restrict beta, bool beta_zero) {
  const T big = std::numeric_limits<T>::max();
  unsigned bad = 0;
  for (std::size_t i = 0; i < n; ++i) {  // vectorizes: input check (tests/vectorize)
    using std::abs;
    const unsigned finite = unsigned(abs(x[i]) <= big) & unsigned(abs(y[i]) <= big) & unsigned(abs(z[i]) <= big) &
                            unsigned(abs(vx[i]) <= big) & unsigned(abs(vy[i]) <= big) & unsigned(abs(vz[i]) <= big);
    const unsigned nonzero = unsigned(x[i] * x[i] + y[i] * y[i] + z[i] * z[i] > T(0));
    const unsigned beta_ok = unsigned(!beta_zero) | unsigned(beta[i] == T(0));
    bad |= (finite & nonzero & beta_ok) ^ 1u;
  }
  return bad;
}
template <class T>
bool batch_passes_input_checks(const particle_batch<T>& b, bool beta_zero) {
  unsigned bad = 0;
  dispatch([&] {  // compiled for the CPU's instruction set (core/instruction_set.hpp)
    bad = input_check_failures(b.size(), b.x(), b.y(), b.z(), b.vx(), b.vy(), b.vz(), b.beta(), beta_zero);
  });
  return bad == 0;
}

/// What every integrator asks of the particles it is given: finite states,
/// and beta != 0 only where the force policy reads beta (otherwise a grain's
/// radiation would be silently left out).
template <class F, class T>
void check_particles_for(const particle_batch<T>& b, const char* where) {
  // The usual case, a valid batch, in one vectorized pass (the checks below
  // build their names and messages particle by particle, which would cost
  // more than a short integrate() call itself); they run only to name
  // the first particle that breaks a rule. The pass must never accept what
  // the rules reject (tested); where it rejects, the rules decide.
  if (batch_passes_input_checks(b, !uses_beta_v<F>)) return;
  for (std::size_t i = 0; i < b.size(); ++i) {
    try {
      check_state(where, b.position(i), b.velocity(i));
    } catch (const invalid_input& err) {
      throw invalid_input(std::string(err.what()) + " (particle id " + std::to_string(b.id(i)) + ")");
    }
    if constexpr (!uses_beta_v<F>) {
      if (b.beta()[i] != T(0))
        throw invalid_input(std::string(where) + ": particle id " + std::to_string(b.id(i)) +
                            " has beta = " + format_value(b.beta()[i]) +
                            ", but the force policy reads no beta (add keeler::radiation_force, or set beta = 0)");
    }
  }
}

/// What every integrator asks of its force policy, with the reason in the
/// message (instantiated from each integrator's class body).
template <class F, class T>
constexpr void check_force_policy() {
  static_assert(force_policy<F, T>,
                "keeler: the Force parameter is not a force policy: it needs a constexpr bool "
                "velocity_dependent and add_acceleration(const body_field<T>&, const particle_view<T>&, "
                "const acceleration_view<T>&) const (docs/api.md)");
  static_assert(!system_gravity_v<F>,
                "keeler: the force policy contains point_mass_gravity, but every integrator already "
                "includes the gravity of its planetary system (star and planets): remove it, or that "
                "gravity is counted twice (docs/api.md)");
}

}  // namespace detail

KEELER_NAMESPACE_END
