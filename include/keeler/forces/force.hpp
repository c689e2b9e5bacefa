// keeler/forces/force.hpp — what a force policy is, and sums of them.
//
// A force policy adds an acceleration to every particle of a range, at one
// time, from the particles' positions (and velocities, if it says so) and the
// massive bodies as they are at that time (a body_field). It is a small value
// type carrying its parameters as members:
//
//   | expression                                   | meaning                                  |
//   |----------------------------------------------|------------------------------------------|
//   | F::velocity_dependent                        | constexpr bool: reads the velocities     |
//   | F::star_only (optional)                      | constexpr bool: reads only body 0         |
//   | f.add_acceleration(field, particles, accel)  | accel[i] += a(particle i) for all i      |
//
// with field a body_field<T>, particles a particle_view<T> and accel an
// acceleration_view<T>. Policies compose with force_sum<F...>, which is itself
// a policy (velocity_dependent if any term is). Integrators are templated on
// a policy and know nothing about planets or radiation by name.
//
// A policy with star_only = true reads nothing of the field but body 0 (the
// star: its position, velocity and GM): not the time, the other bodies or the
// frame's acceleration. Such a policy can be evaluated for particles that are
// each at their own time in one call (the lanes of the Bulirsch-Stoer
// integrator), with a field holding the star alone; a policy without the
// member is assumed to read everything and is evaluated one particle at a
// time there.
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/vector.hpp>

#include <cstddef>
#include <span>
#include <tuple>
#include <utility>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// The massive bodies at one instant, as the particles' frame sees them.
///
/// Positions and velocities are in the frame the particles are integrated in
/// (barycentric for the Wisdom-Holman map, heliocentric elsewhere). Body 0 is
/// the star. `kepler_gm` is the GM of the Kepler term the integrator's drift
/// already carries, centred on the frame's origin (0 when there is none);
/// `frame_acceleration` is the acceleration of the frame's origin (zero in an
/// inertial frame; the star's acceleration in the heliocentric frame, whose
/// negative is the indirect term).
template <class T = double>
struct body_field {
  T t = T(0);
  std::span<const vec3<T>> position;
  std::span<const vec3<T>> velocity;
  std::span<const T> gm;
  std::span<const T> hill_radius;  ///< per body; 0 for the star
  vec3<T> frame_acceleration = vec3<T>::Zero();
  T kepler_gm = T(0);
  std::size_t size() const noexcept { return gm.size(); }
};

/// A massive body given by its GM (au^3/yr^2) and heliocentric state.
template <class T = double>
struct massive_body {
  T gm = T(0);
  cartesian_state<T> heliocentric;
};

/// Storage a body_field can view: the bodies' positions, velocities, GMs and
/// Hill radii at one instant.
template <class T = double>
struct body_field_storage {
  std::vector<vec3<T>> position, velocity;
  std::vector<T> gm, hill;
  vec3<T> frame_acceleration = vec3<T>::Zero();
  T kepler_gm = T(0);
  body_field<T> view(T t) const {
    body_field<T> f;
    f.t = t;
    f.position = position;
    f.velocity = velocity;
    f.gm = gm;
    f.hill_radius = hill;
    f.frame_acceleration = frame_acceleration;
    f.kepler_gm = kepler_gm;
    return f;
  }
};

/// Read-only structure-of-arrays view of particles [0, n).
template <class T = double>
struct particle_view {
  const T* x;
  const T* y;
  const T* z;
  const T* vx;
  const T* vy;
  const T* vz;
  std::size_t n;
};

/// Accelerations of particles [0, n), added to by force policies.
template <class T = double>
struct acceleration_view {
  T* ax;
  T* ay;
  T* az;
  std::size_t n;
};

/// Whether policy F declares that it reads only the star (see the header).
template <class F>
inline constexpr bool star_only_v = requires { requires F::star_only; };

/// The sum of force policies, itself a policy.
///
///   keeler::force_sum<keeler::point_mass_gravity, my_drag> f{{}, my_drag{0.1}};
template <class... Forces>
struct force_sum {
  std::tuple<Forces...> terms;

  force_sum() = default;
  explicit force_sum(Forces... fs)
    requires(sizeof...(Forces) > 0)
      : terms(std::move(fs)...) {}

  static constexpr bool velocity_dependent = (Forces::velocity_dependent || ...);
  static constexpr bool star_only = (star_only_v<Forces> && ...);

  template <class T>
  void add_acceleration(const body_field<T>& field, const particle_view<T>& p,
                        const acceleration_view<T>& a) const {
    std::apply([&](const auto&... f) { (f.add_acceleration(field, p, a), ...); }, terms);
  }
};

KEELER_NAMESPACE_END
