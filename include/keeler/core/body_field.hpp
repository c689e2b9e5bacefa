// keeler/core/body_field.hpp — the vocabulary every layer shares: the
// massive bodies at one instant (body_field, and the storage it views), a
// massive body's GM and state (massive_body), and the structure-of-arrays
// views of particles (particle_view) and of their accelerations
// (acceleration_view) through which planetary systems, force policies,
// removal rules and integrators talk to each other.
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/elements.hpp>
#include <keeler/core/particle_batch.hpp>
#include <keeler/core/vector.hpp>

#include <cstddef>
#include <span>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// The massive bodies at one instant, as the particles' frame sees them.
///
/// Positions and velocities are in the frame the particles are integrated in
/// (barycentric for the Wisdom-Holman map's own N-body planets, heliocentric
/// elsewhere). Body 0 is the star. `kepler_gm` is the GM of the Kepler term
/// the integrator's drift carries about the frame's origin (0 when there is
/// none; per particle it is reduced by the particle's central fraction);
/// `frame_acceleration` is the acceleration of the frame's origin (zero in
/// an inertial frame; the star's acceleration in the heliocentric frame,
/// whose negative is the indirect term).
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

/// Read-only structure-of-arrays view of particles [0, n): positions,
/// velocities and each particle's beta.
template <class T = double>
struct particle_view {
  const T* x;
  const T* y;
  const T* z;
  const T* vx;
  const T* vy;
  const T* vz;
  const T* beta;
  std::size_t n;

  /// The whole batch.
  static particle_view of(const particle_batch<T>& b) {
    return {b.x(), b.y(), b.z(), b.vx(), b.vy(), b.vz(), b.beta(), b.size()};
  }
};

/// Accelerations of particles [0, n), added to by force policies.
template <class T = double>
struct acceleration_view {
  T* ax;
  T* ay;
  T* az;
  std::size_t n;
};

KEELER_NAMESPACE_END
