// keeler/forces/radiation.hpp — radiation pressure and Poynting-Robertson
// drag on dust grains.
//
// Burns, Lamy & Soter (1979), eq. (5) to first order in v/c, for a grain of
// radiation parameter beta at position r and velocity v relative to the star:
//   a_rad = (G M_star beta / r^2) [ r_hat - (v_r r_hat + v) / c ],  v_r = v . r_hat.
// The first term is radiation pressure (radial, ~1/r^2 like gravity, so it
// acts as a reduced stellar mass M (1 - beta)); the second is the
// Poynting-Robertson drag. The star is body 0 of the field, so the same
// policy works in the heliocentric frame (star at the origin, at rest) and in
// the Wisdom-Holman map's barycentric frame (star moving). With pr_drag off
// only the radial pressure remains.
//
// Orbit-averaged PR drag (Wyatt & Whipple 1950; Burns et al. 1979, eqs.
// 47-48), eta = G M beta / c:
//   da/dt = -(eta / a) (2 + 3 e^2) / (1 - e^2)^(3/2),
//   de/dt = -(5 eta / (2 a^2)) e / (1 - e^2)^(1/2);
// a circular orbit shrinks as a^2 = a0^2 - 4 eta t (decay time c a^2 / (4 G M beta)).
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/constants.hpp>
#include <keeler/forces/force.hpp>

#include <cmath>
#include <cstddef>

KEELER_NAMESPACE_BEGIN

namespace detail {
template <class T>
void add_radiation(std::size_t n, const T* __restrict x, const T* __restrict y, const T* __restrict z,
                   const T* __restrict vx, const T* __restrict vy, const T* __restrict vz, const T* __restrict beta,
                   T* __restrict ax, T* __restrict ay, T* __restrict az, T sx, T sy, T sz, T svx, T svy, T svz, T gm,
                   T inv_c) {
  for (std::size_t i = 0; i < n; ++i) {
    const T dx = x[i] - sx, dy = y[i] - sy, dz = z[i] - sz;
    const T ux = vx[i] - svx, uy = vy[i] - svy, uz = vz[i] - svz;
    const T r2 = dx * dx + dy * dy + dz * dz;
    const T inv_r = T(1) / std::sqrt(r2);
    const T hx = dx * inv_r, hy = dy * inv_r, hz = dz * inv_r;
    const T vr = ux * hx + uy * hy + uz * hz;
    const T f = gm * beta[i] * inv_r * inv_r;
    ax[i] += f * (hx - (vr * hx + ux) * inv_c);
    ay[i] += f * (hy - (vr * hy + uy) * inv_c);
    az[i] += f * (hz - (vr * hz + uz) * inv_c);
  }
}
}  // namespace detail

/// Radiation pressure and PR drag on grains, each with its own beta (the
/// particles' beta array; see the header). With pr_drag = false only the
/// radial pressure acts.
///
///   keeler::radiation_force<> rad;                      // pressure and PR drag
///   keeler::radiation_force<> pressure{.pr_drag = false};
///
/// The radial pressure +beta G M_star (r - r_star)/|r - r_star|^3 is the
/// policy's central fraction phi = beta: an integrator with a Kepler drift
/// may carry it in the drift as G M (1 - beta) (docs/forces.md).
template <class T = double>
struct radiation_force {
  static constexpr bool velocity_dependent = true;
  static constexpr bool star_only = true;  ///< reads body 0 only
  static constexpr bool uses_beta = true;
  bool pr_drag = true;

  void add_acceleration(const body_field<T>& field, const particle_view<T>& p, const acceleration_view<T>& a) const {
    const vec3<T>& s = field.position[0];
    const vec3<T>& sv = field.velocity[0];
    detail::add_radiation(p.n, p.x, p.y, p.z, p.vx, p.vy, p.vz, p.beta, a.ax, a.ay, a.az, s.x(), s.y(), s.z(), sv.x(),
                          sv.y(), sv.z(), field.gm[0], pr_drag ? T(1) / constants::c_v<T> : T(0));
  }

  void add_central_fraction(const particle_view<T>& p, T* phi) const {
    for (std::size_t i = 0; i < p.n; ++i) phi[i] += p.beta[i];
  }
};

/// The orbit-averaged Poynting-Robertson decay of the semimajor axis (Wyatt
/// & Whipple 1950; Burns, Lamy & Soter 1979, eq. 47) of a grain with beta
/// on an orbit (a, e) about G M_star (1 - beta):
/// da/dt = -(eta / a) (2 + 3 e^2) / (1 - e^2)^(3/2), eta = G M_star beta / c.
template <class T>
T pr_drag_da_dt(T gm_star, T beta, T a, T e) {
  const T eta = gm_star * beta / constants::c_v<T>;
  const T one_e2 = T(1) - e * e;
  return -(eta / a) * (T(2) + T(3) * e * e) / (one_e2 * std::sqrt(one_e2));
}

KEELER_NAMESPACE_END
