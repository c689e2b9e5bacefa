// keeler/disk/grains.hpp — dust grains: radiation-pressure beta from size,
// the blow-out size, and the orbits of grains released from parent bodies.
//
// beta, the ratio of radiation pressure to stellar gravity for a
// geometrically absorbing grain of radius s and internal density rho
// (Chiang et al. 2009, eq. beta; Burns, Lamy & Soter 1979):
//   beta = 3 L / (16 pi c G M rho s),
// and the blow-out size s_blow at beta = 1/2 (paper, Section 2.1):
//   s_blow = 3 L / (8 pi c G M rho).
// A grain released from a parent body takes the parent's position and
// velocity; it then moves in the potential -G M (1 - beta) / r, so its
// osculating elements must be referred to G M (1 - beta) (paper, Step 3;
// referring them to G M is a frequent mistake, cf. REBOUND issue #460). From
// a circular parent orbit of radius R it is bound for beta < 1/2 with
// e = beta / (1 - beta), a = R / (1 - e) (paper, eqs. e and a).
//
// Units: s in metres, rho in kg m^-3, L in W, M in solar masses (these are
// the units the inputs are quoted in); the conversion uses the SI constants
// of keeler/core/constants.hpp.
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/constants.hpp>
#include <keeler/core/elements.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/particle_batch.hpp>
#include <keeler/core/vector.hpp>

#include <numbers>

KEELER_NAMESPACE_BEGIN

namespace detail {
template <class T>
void check_grain_args(const char* where, T l_watt, T m_sun, T rho) {
  require_finite(where, "luminosity", l_watt);
  require(l_watt > T(0), where, "luminosity", l_watt, "must be > 0 (W)");
  require_finite(where, "stellar mass", m_sun);
  require(m_sun > T(0), where, "stellar mass", m_sun, "must be > 0 (Msun)");
  require_finite(where, "density", rho);
  require(rho > T(0), where, "density", rho, "must be > 0 (kg m^-3)");
}
// 3 L / (16 pi c G M) in kg m^-2 (beta rho s).
template <class T>
T beta_rho_s(T l_watt, T m_sun) {
  const T gm = constants::gm_sun_si_v<T> * m_sun;  // G M in m^3 s^-2
  return T(3) * l_watt / (T(16) * std::numbers::pi_v<T> * constants::c_si_v<T> * gm);
}
}  // namespace detail

/// beta = 3 L / (16 pi c G M rho s) for a grain of radius s (m) and density
/// rho (kg m^-3) around a star of luminosity L (W) and mass M (Msun).
template <class T>
T grain_beta(T s_m, T rho, T l_watt, T m_sun) {
  detail::check_grain_args("grain_beta", l_watt, m_sun, rho);
  detail::require_finite("grain_beta", "s", s_m);
  detail::require(s_m > T(0), "grain_beta", "s", s_m, "must be > 0 (m)");
  return detail::beta_rho_s(l_watt, m_sun) / (rho * s_m);
}

/// The grain radius (m) with a given beta > 0 (the inverse of grain_beta).
template <class T>
T grain_radius(T beta, T rho, T l_watt, T m_sun) {
  detail::check_grain_args("grain_radius", l_watt, m_sun, rho);
  detail::require(beta > T(0), "grain_radius", "beta", beta, "must be > 0");
  return detail::beta_rho_s(l_watt, m_sun) / (rho * beta);
}

/// The blow-out radius (m), where beta = 1/2.
template <class T>
T blowout_radius(T rho, T l_watt, T m_sun) {
  return grain_radius(T(0.5), rho, l_watt, m_sun);
}

/// Osculating elements of a grain with radiation parameter beta released
/// with the parent's state (r, v), referred to G M_star (1 - beta). The
/// grain may be unbound (e >= 1; then a < 0 as in elements_from_state).
template <class T>
orbital_elements<T> grain_elements(const cartesian_state<T>& parent, T beta, T gm_star) {
  detail::require_finite("grain_elements", "beta", beta);
  detail::require(beta >= T(0) && beta < T(1), "grain_elements", "beta", beta,
                  "must satisfy 0 <= beta < 1 (beta >= 1: radiation pressure beats gravity)");
  return elements_from_state(parent, gm_star * (T(1) - beta));
}

/// Osculating elements of particle i of a batch, referred to
/// G M_star (1 - beta_i) with its own beta (beta = 0: a parent body, about
/// G M_star).
template <class T>
orbital_elements<T> grain_elements(const particle_batch<T>& b, std::size_t i, T gm_star) {
  return grain_elements(b.state(i), b.beta()[i], gm_star);
}

KEELER_NAMESPACE_END
