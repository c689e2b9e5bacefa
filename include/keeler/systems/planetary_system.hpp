// keeler/systems/planetary_system.hpp — what a planetary system is: the star
// and the massive bodies whose gravity the test particles feel, as every
// integrator takes it (its first template parameter).
//
// Two kinds:
//  - an ephemeris gives the bodies at any time, heliocentric (the star at
//    the origin, at rest; the frame's acceleration is the star's):
//      fixed_orbit_planets  planets on fixed Kepler ellipses (the paper);
//      planet_ephemeris     planets integrated together under their mutual
//                           gravity, tabulated (systems/planet_ephemeris.hpp);
//  - nbody_planets: the star and planets at an epoch, to be integrated under
//    their mutual gravity by the integrator that takes them: the
//    Wisdom-Holman map integrates them with its own map, Bulirsch-Stoer
//    tabulates them once as a planet_ephemeris over the span it is asked for.
//
// An ephemeris S provides (concept ephemeris):
//
//   | expression                               | meaning                                      |
//   |------------------------------------------|----------------------------------------------|
//   | S::scalar_type                           | the scalar T                                 |
//   | s.gm_star(), s.planets(), s.planet_gm(j) | G M_star, the number of planets, G m_j       |
//   | s.field_at(t, storage)                   | fills a body_field_storage<T> with the bodies |
//   |                                          | at t: positions, velocities, GMs, Hill radii, |
//   |                                          | frame acceleration (kepler_gm = 0)           |
//   | s.planet_positions(j, n, t, x, y, z, q)  | planet j's position and q = 1/r^3 at n times |
//   |                                          | t[l] (structure of arrays)                   |
//   | s.covers(t0, t1)                         | whether the bodies are known over [t0, t1]   |
#pragma once

#include <keeler/core/body_field.hpp>
#include <keeler/core/config.hpp>
#include <keeler/core/elements.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/vector.hpp>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

KEELER_NAMESPACE_BEGIN

namespace detail {
/// The arguments every planetary system takes: G M_star > 0, each planet's
/// G m >= 0 and finite, its state finite and off the star.
template <class T>
void check_system_args(const char* where, T gm_star, const std::vector<massive_body<T>>& planets) {
  require_finite(where, "gm_star", gm_star);
  require(gm_star > T(0), where, "gm_star", gm_star, "must be > 0");
  for (std::size_t j = 0; j < planets.size(); ++j) {
    const std::string name = "planet " + std::to_string(j + 1) + " gm";
    require_finite(where, name, planets[j].gm);
    require(planets[j].gm >= T(0), where, name, planets[j].gm, "must be >= 0");
    check_state(where, planets[j].heliocentric.r, planets[j].heliocentric.v);
  }
}
}  // namespace detail

/// A planetary system that gives the massive bodies at any time (see the header).
template <class S>
concept ephemeris =
    requires(const S& s, typename S::scalar_type t, std::size_t j, body_field_storage<typename S::scalar_type>& out,
             const typename S::scalar_type* tl, typename S::scalar_type* p) {
      typename S::scalar_type;
      { s.gm_star() } -> std::convertible_to<typename S::scalar_type>;
      { s.planets() } -> std::convertible_to<std::size_t>;
      { s.planet_gm(j) } -> std::convertible_to<typename S::scalar_type>;
      s.field_at(t, out);
      s.planet_positions(j, j, tl, p, p, p, p);
      { s.covers(t, t) } -> std::convertible_to<bool>;
    };

/// The star and its planets at an epoch, to be integrated under their mutual
/// gravity (Newtonian point masses) by the integrator that takes them.
///
///   keeler::nbody_planets<> js(keeler::constants::G, {{gm_jupiter, jupiter}, {gm_saturn, saturn}});
template <class T = double>
class nbody_planets {
 public:
  using scalar_type = T;

  /// Planets heliocentric at time `epoch`.
  nbody_planets(T gm_star, std::vector<massive_body<T>> planets, T epoch = T(0))
      : gm_star_(gm_star), planets_(std::move(planets)), epoch_(epoch) {
    detail::check_system_args("nbody_planets", gm_star, planets_);
    detail::require_finite("nbody_planets", "epoch", epoch);
  }

  T gm_star() const noexcept { return gm_star_; }
  std::size_t planets() const noexcept { return planets_.size(); }
  T planet_gm(std::size_t j) const { return planets_[j].gm; }
  /// Planet j, heliocentric at epoch().
  const massive_body<T>& planet(std::size_t j) const { return planets_[j]; }
  const std::vector<massive_body<T>>& bodies() const noexcept { return planets_; }
  T epoch() const noexcept { return epoch_; }

  /// Energy of the star and planets in the barycentric frame, in units of G:
  /// sum gm v^2 / 2 - sum gm_i gm_j / r_ij (divide by G for the energy).
  T energy() const {
    std::vector<vec3<T>> r, v;
    std::vector<T> m;
    barycentric(r, v, m);
    T e = T(0);
    for (std::size_t i = 0; i < m.size(); ++i) {
      e += T(0.5) * m[i] * v[i].squaredNorm();
      for (std::size_t k = i + 1; k < m.size(); ++k) e -= m[i] * m[k] / (r[i] - r[k]).norm();
    }
    return e;
  }
  /// Total angular momentum about the barycentre, in units of G.
  vec3<T> angular_momentum() const {
    std::vector<vec3<T>> r, v;
    std::vector<T> m;
    barycentric(r, v, m);
    vec3<T> l = vec3<T>::Zero();
    for (std::size_t i = 0; i < m.size(); ++i) l += m[i] * r[i].cross(v[i]);
    return l;
  }

  /// Barycentric positions, velocities and GMs, star first.
  void barycentric(std::vector<vec3<T>>& r, std::vector<vec3<T>>& v, std::vector<T>& m) const {
    const std::size_t nb = planets_.size() + 1;
    r.assign(nb, vec3<T>::Zero()), v.assign(nb, vec3<T>::Zero()), m.assign(nb, gm_star_);
    vec3<T> rc = vec3<T>::Zero(), vc = vec3<T>::Zero();
    T mt = gm_star_;
    for (std::size_t j = 0; j < planets_.size(); ++j) {
      m[j + 1] = planets_[j].gm;
      r[j + 1] = planets_[j].heliocentric.r, v[j + 1] = planets_[j].heliocentric.v;
      rc += m[j + 1] * r[j + 1], vc += m[j + 1] * v[j + 1], mt += m[j + 1];
    }
    rc /= mt, vc /= mt;
    for (std::size_t i = 0; i < nb; ++i) r[i] -= rc, v[i] -= vc;
  }

 private:
  T gm_star_;
  std::vector<massive_body<T>> planets_;
  T epoch_;
};

template <class S>
inline constexpr bool is_nbody_planets_v = false;
template <class T>
inline constexpr bool is_nbody_planets_v<nbody_planets<T>> = true;

/// What every integrator takes as its planets: an ephemeris, or N bodies to
/// integrate (see the header).
template <class S>
concept planetary_system = ephemeris<S> || is_nbody_planets_v<S>;

namespace detail {
/// The masses of a planetary system, for run fingerprints: G M_star, then
/// each planet's G m.
template <class S>
std::vector<double> system_masses(const S& s) {
  std::vector<double> out = {double(s.gm_star())};
  for (std::size_t j = 0; j < s.planets(); ++j) out.push_back(double(s.planet_gm(j)));
  return out;
}

/// Hill radius a (m / 3 M_star)^(1/3) of a planet from its heliocentric
/// state, a its osculating semimajor axis about G (M_star + m); 0 if unbound.
template <class T>
T hill_radius(T gm_star, T gm, const vec3<T>& r, const vec3<T>& v) {
  const T inv_a = T(2) / r.norm() - v.squaredNorm() / (gm_star + gm);
  return inv_a > T(0) ? std::cbrt(gm / (T(3) * gm_star)) / inv_a : T(0);
}
}  // namespace detail

KEELER_NAMESPACE_END
