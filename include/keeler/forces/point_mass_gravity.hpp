// keeler/forces/point_mass_gravity.hpp — Newtonian gravity of the massive
// bodies on massless particles: the one kernel every integrator uses, and a
// policy for those who want the acceleration by itself.
//
// For a particle at r (in the field's frame):
//   a = sum_b GM_b [ (r_b - r) / |r_b - r|^3  -  [indirect] r_b / |r_b|^3 ]   the bodies
//       + k r / |r|^3                                                         a central term
//       - c                                                                   a constant
// One kernel (add_point_mass, add_central: the arithmetic for one
// particle), inlined into two loops: a pass over many particles that share
// the bodies' positions, and a group of lanes each with its own planet position.
// It serves three frames:
//  - the Wisdom-Holman map's barycentric frame (its own N-body planets; test
//    particles are the outermost Jacobi bodies, Wisdom & Holman 1991): every
//    massive body, star included, is a body; k = the drift's GM (per
//    particle, G M_total minus the radiation-reduced part of the star), which
//    the kick takes out again because the drift carries it; no indirect
//    term, c = 0 (inertial frame);
//  - the heliocentric frame with planets on known orbits (the Wisdom-Holman
//    map with an ephemeris): the planets are bodies; the star at the origin
//    is the central term with k = (drift GM) - G M_star = -phi G M_star;
//    c = the star's acceleration sum_j G m_j r_j / r_j^3, the indirect term
//    (Murray & Dermott 1999, eq. 6.31);
//  - the heliocentric frame of Bulirsch-Stoer, no drift: the planets are
//    bodies at each lane's own time (positions per particle), each with its
//    indirect term -G m_j r_j / r_j^3 from its own 1/r_j^3; k = -G M_star.
// Shared bodies come in groups of up to four per pass, so the particles'
// accelerations are read and written once per group; every loop is a plain
// loop over restrict pointers that the compiler vectorizes (64-byte vectors
// with AVX-512, 32-byte with AVX2; an accessor-struct version of the lane
// loop came out scalar with AVX-512).
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/instruction_set.hpp>
#include <keeler/forces/force.hpp>

#include <cmath>
#include <cstddef>
#include <type_traits>

KEELER_NAMESPACE_BEGIN

namespace detail {

/// The kernel: body b's pull on a particle at (x, y, z), added to s:
/// gm (r_b - r) / |r_b - r|^3. Both integrators' loops call it.
template <class T>
[[gnu::always_inline]] inline void add_point_mass(T x, T y, T z, T bx, T by, T bz, T gm, T& sx, T& sy, T& sz) {
  const T dx = bx - x, dy = by - y, dz = bz - z;
  const T d2 = dx * dx + dy * dy + dz * dz;
  const T f = gm / (d2 * std::sqrt(d2));
  sx += f * dx, sy += f * dy, sz += f * dz;
}

/// The central term k r / |r|^3 of a particle at (x, y, z), added to s.
template <class T>
[[gnu::always_inline]] inline void add_central(T x, T y, T z, T k, T& sx, T& sy, T& sz) {
  const T r2 = x * x + y * y + z * z;
  const T f = k / (r2 * std::sqrt(r2));
  sx += f * x, sy += f * y, sz += f * z;
}

/// The central coefficient k of the term k r / |r|^3: none, one for all
/// particles, or one per particle.
struct no_central {
  static constexpr bool active = false;
  template <class I>
  int operator()(I) const {
    return 0;
  }
};
template <class T>
struct shared_central {
  static constexpr bool active = true;
  T k;
  T operator()(std::size_t) const { return k; }
};
template <class T>
struct particle_central {
  static constexpr bool active = true;
  const T* k;
  T operator()(std::size_t i) const { return k[i]; }
};
/// A central term whose 1/|r|^3 is already known per particle (inv_r3[i]: the
/// Wisdom-Holman drift's own 1/r, cubed), k(i) inv_r3[i] r: no square root and
/// no division of its own.
template <class Central, class T>
struct central_known_cube {
  static constexpr bool active = true;
  Central k;
  const T* inv_r3;
  T operator()(std::size_t i) const { return T(k(i)); }
};
template <class C>
inline constexpr bool known_cube = requires(const C& c) { c.inv_r3; };

/// B bodies seen at one time by every particle (shared positions), then the
/// central term and the constant c: a[i] += (or =, if Assign) the sum. One
/// pass over the particles per group of up to four bodies, so the
/// accelerations are read and written once (the Wisdom-Holman kick).
template <std::size_t B, bool Assign, class T, class Central>
void point_mass_pass(std::size_t n, const T* __restrict x, const T* __restrict y, const T* __restrict z,
                     T* __restrict ax, T* __restrict ay, T* __restrict az, const T (&bx)[4], const T (&by)[4],
                     const T (&bz)[4], const T (&gm)[4], Central central, T cx, T cy, T cz) {
  for (std::size_t i = 0; i < n; ++i) {  // vectorizes: kick (tests/vectorize)
    T sx = -cx, sy = -cy, sz = -cz;
    for (std::size_t b = 0; b < B; ++b) add_point_mass(x[i], y[i], z[i], bx[b], by[b], bz[b], gm[b], sx, sy, sz);
    if constexpr (known_cube<Central>) {
      const T f = T(central(i)) * central.inv_r3[i];
      sx += f * x[i], sy += f * y[i], sz += f * z[i];
    } else if constexpr (Central::active) {
      add_central(x[i], y[i], z[i], T(central(i)), sx, sy, sz);
    }
    if constexpr (Assign) {
      ax[i] = sx, ay[i] = sy, az[i] = sz;
    } else {
      ax[i] += sx, ay[i] += sy, az[i] += sz;
    }
  }
}

/// Dispatch on the number of bodies in a group (0 to 4), compiled for the
/// CPU's instruction set (core/instruction_set.hpp).
template <bool Assign, class T, class Central>
void point_mass_group(std::size_t k, std::size_t n, const T* x, const T* y, const T* z, T* ax, T* ay, T* az,
                      const T (&bx)[4], const T (&by)[4], const T (&bz)[4], const T (&gm)[4], Central central, T cx,
                      T cy, T cz) {
  dispatch([&] {
    switch (k) {
      case 0:
        point_mass_pass<0, Assign>(n, x, y, z, ax, ay, az, bx, by, bz, gm, central, cx, cy, cz);
        break;
      case 1:
        point_mass_pass<1, Assign>(n, x, y, z, ax, ay, az, bx, by, bz, gm, central, cx, cy, cz);
        break;
      case 2:
        point_mass_pass<2, Assign>(n, x, y, z, ax, ay, az, bx, by, bz, gm, central, cx, cy, cz);
        break;
      case 3:
        point_mass_pass<3, Assign>(n, x, y, z, ax, ay, az, bx, by, bz, gm, central, cx, cy, cz);
        break;
      default:
        point_mass_pass<4, Assign>(n, x, y, z, ax, ay, az, bx, by, bz, gm, central, cx, cy, cz);
        break;
    }
  });
}

/// The star at the origin for W lanes: a = -G M_star r / r^3 (written).
template <std::size_t W, class T>
void lane_star(T gm_star, const T* __restrict x, const T* __restrict y, const T* __restrict z, T* __restrict ax,
               T* __restrict ay, T* __restrict az) {
  for (std::size_t l = 0; l < W; ++l) {
    T sx = T(0), sy = T(0), sz = T(0);
    add_central(x[l], y[l], z[l], -gm_star, sx, sy, sz);
    ax[l] = sx, ay[l] = sy, az[l] = sz;
  }
}

/// One planet for W lanes, each at its own time (positions px, py, pz and
/// inv_r3 = 1/|r_p|^3 per lane): its direct term and its indirect term
/// -gm r_p / r_p^3 (heliocentric frame), added (Bulirsch-Stoer's lanes).
template <std::size_t W, class T>
void lane_planet(T gm, const T* __restrict x, const T* __restrict y, const T* __restrict z, const T* __restrict px,
                 const T* __restrict py, const T* __restrict pz, const T* __restrict inv_r3, T* __restrict ax,
                 T* __restrict ay, T* __restrict az) {
  for (std::size_t l = 0; l < W; ++l) {
    const T g = gm * inv_r3[l];
    T sx = -g * px[l], sy = -g * py[l], sz = -g * pz[l];
    add_point_mass(x[l], y[l], z[l], px[l], py[l], pz[l], gm, sx, sy, sz);
    ax[l] += sx, ay[l] += sy, az[l] += sz;
  }
}

/// Gravity of bodies [first, field.size()) of a field (shared positions;
/// bodies with GM = 0 skipped), plus the central term and the constant c,
/// added to the n particles' accelerations (written, if assign).
template <class T, class Central>
void add_field_gravity(const body_field<T>& field, std::size_t first, std::size_t n, const T* x, const T* y, const T* z,
                       T* ax, T* ay, T* az, const Central& central, const vec3<T>& c, bool assign) {
  std::size_t b = first;
  bool extras = true;  // the central and constant terms ride with the first group
  do {
    T bx[4] = {}, by[4] = {}, bz[4] = {}, gm[4] = {};
    std::size_t k = 0;
    for (; k < 4 && b < field.size(); ++b) {
      if (field.gm[b] == T(0)) continue;
      bx[k] = field.position[b].x(), by[k] = field.position[b].y(), bz[k] = field.position[b].z();
      gm[k++] = field.gm[b];
    }
    if (k == 0 && !extras) break;
    if (extras) {
      if (assign)
        point_mass_group<true>(k, n, x, y, z, ax, ay, az, bx, by, bz, gm, central, c.x(), c.y(), c.z());
      else
        point_mass_group<false>(k, n, x, y, z, ax, ay, az, bx, by, bz, gm, central, c.x(), c.y(), c.z());
    } else {
      point_mass_group<false>(k, n, x, y, z, ax, ay, az, bx, by, bz, gm, no_central{}, T(0), T(0), T(0));
    }
    extras = false;
  } while (b < field.size());
}

}  // namespace detail

/// Point-mass gravity of every body in a field, with the field's Kepler term
/// and indirect term:
///   a = sum_b GM_b (r_b - r)/|r_b - r|^3 + kepler_gm r/|r|^3 - frame_acceleration.
/// In a heliocentric field (star at the origin, kepler_gm = 0) this is the
/// full heliocentric acceleration. Every integrator includes this gravity
/// itself (system_gravity), so it is not a term for their Force parameter;
/// it is here for code that wants the acceleration (a reference ODE, a test).
struct point_mass_gravity {
  static constexpr bool velocity_dependent = false;
  static constexpr bool system_gravity = true;

  template <class T>
  void add_acceleration(const body_field<T>& field, const particle_view<T>& p, const acceleration_view<T>& a) const {
    detail::add_field_gravity(field, 0, p.n, p.x, p.y, p.z, a.ax, a.ay, a.az,
                              detail::shared_central<T>{field.kepler_gm}, field.frame_acceleration, false);
  }
};

KEELER_NAMESPACE_END
