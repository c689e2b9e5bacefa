#include <keeler/systems/planetary_system.hpp>

#include <keeler/systems/fixed_orbits.hpp>
#include <keeler/systems/planet_ephemeris.hpp>

#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using keeler::vec3;

TEST_CASE("planetary systems: which is an ephemeris", "[planetary_system]") {
  STATIC_REQUIRE(keeler::ephemeris<keeler::fixed_orbit_planets<>>);
  STATIC_REQUIRE(keeler::ephemeris<keeler::planet_ephemeris<>>);
  STATIC_REQUIRE_FALSE(keeler::ephemeris<keeler::nbody_planets<>>);
  STATIC_REQUIRE(keeler::planetary_system<keeler::nbody_planets<>>);
  STATIC_REQUIRE(keeler::planetary_system<keeler::fixed_orbit_planets<>>);
  STATIC_REQUIRE_FALSE(keeler::planetary_system<double>);
}

TEST_CASE("nbody_planets: barycentric frame, energy and angular momentum of two bodies", "[planetary_system]") {
  // Star gm 1, planet gm 1e-3 at (2, 0, 0) moving (0.1, 0.7, 0.05)
  // heliocentric: the barycentre is at rest at the origin, and E and L are
  // those of the relative orbit with the reduced mass m1 m2 / (m1 + m2):
  //   E = mu (v^2 / 2 - (m1 + m2) / r),  L = mu r x v   (units of G).
  const double m1 = 1, m2 = 1e-3, mu = m1 * m2 / (m1 + m2);
  const vec3<> r(2, 0, 0), v(0.1, 0.7, 0.05);
  const keeler::nbody_planets<> s(m1, {{m2, {r, v}}}, 3.5);
  std::vector<vec3<>> rb, vb;
  std::vector<double> m;
  s.barycentric(rb, vb, m);
  CHECK((m[0] * rb[0] + m[1] * rb[1]).norm() < 1e-16);
  CHECK((m[0] * vb[0] + m[1] * vb[1]).norm() < 1e-17);
  CHECK(keeler_test::rel_err(vec3<>(rb[1] - rb[0]), r) < 1e-15);
  const double e = mu * (0.5 * v.squaredNorm() - (m1 + m2) / r.norm());
  CHECK(s.energy() == Approx(e).epsilon(1e-14));
  CHECK(keeler_test::rel_err(s.angular_momentum(), vec3<>(mu * r.cross(v))) < 1e-14);
  CHECK(s.epoch() == 3.5);
  CHECK(keeler::detail::hill_radius(m1, m2, r, v) ==
        Approx(std::cbrt(m2 / 3) / (2 / r.norm() - v.squaredNorm() / (m1 + m2))).epsilon(1e-15));
  CHECK_THROWS_WITH(keeler::nbody_planets<>(1.0, {{1e-3, {vec3<>::Zero(), v}}}), "nbody_planets: |r| = 0 must be > 0");
}
