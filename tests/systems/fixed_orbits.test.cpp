#include <keeler/systems/fixed_orbits.hpp>

#include "support/anchors_system.hpp"
#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

TEST_CASE("fixed-orbit planets: positions, indirect term and Hill radius", "[fixed_orbits]") {
  using keeler_test::anchors;
  const auto pl = anchors::planet();
  keeler::fixed_orbit_planets<> sys(anchors::gm_star(), {{anchors::gm_planet(), pl}});
  keeler::body_field_storage<> f;
  sys.field_at(0.0, f);
  CHECK(f.position[0].norm() == 0.0);
  CHECK(keeler_test::rel_err(f.position[1], pl.r) < 1e-14);
  auto s = pl;
  REQUIRE(keeler::kepler_drift(s, 1234.5, anchors::gm_star() + anchors::gm_planet()).ok());
  sys.field_at(1234.5, f);
  // From the table rather than the Kepler drift: equal to round-off,
  // at many times across the orbit.
  double worst = 0;
  for (double t = 0; t < 1200; t += 3.7) {
    auto k = pl;
    REQUIRE(keeler::kepler_drift(k, t, anchors::gm_star() + anchors::gm_planet()).ok());
    sys.field_at(t, f);
    worst = std::max({worst, keeler_test::rel_err(f.position[1], k.r), keeler_test::rel_err(f.velocity[1], k.v)});
  }
  INFO("fixed orbit from the table vs the Kepler drift: worst relative difference " << worst);
  CHECK(worst < 1e-13);
  sys.field_at(1234.5, f);
  // The star's acceleration G m r_p / r_p^3.
  const double r = s.r.norm();
  CHECK(keeler_test::rel_err(f.frame_acceleration, keeler::vec3<>(anchors::gm_planet() / (r * r * r) * s.r)) < 1e-13);
  CHECK(f.hill[1] == Approx(109.0 * std::cbrt(anchors::gm_planet() / (3 * anchors::gm_star()))).epsilon(1e-12));
  CHECK(f.kepler_gm == 0.0);
  CHECK_THROWS_AS(keeler::fixed_orbit_planets<>(-1.0, {}), keeler::invalid_input);
}

TEST_CASE("fixed-orbit table: eccentric planets get more pieces, same accuracy", "[fixed_orbits]") {
  // Against the exact orbit from the elements at M = M0 + n t: the table's
  // own check (between its nodes, at fixed M) must reach 1e-14; the
  // comparison at time t carries in addition the conditioning of t -> M
  // (an error ~eps n t in M, for any evaluation from t), magnified near
  // periapsis by ~(1 - e)^-2: bound 3e-15 n t_max / (1 - e)^2 (seen: a third
  // to a half of it).
  const double gm_star = 2.3 * keeler::constants::G, gm_pl = 1e-3 * keeler::constants::G;
  std::size_t last_segments = 0;
  for (double e : {0.123, 0.5, 0.8}) {
    const keeler::orbital_elements<> el0{109.0, e, 0.1, 0.3, 0.5, 0.2};
    const auto pl = keeler::state_from_elements(el0, gm_star + gm_pl);
    keeler::fixed_orbit_planets<> sys(gm_star, {{gm_pl, pl}});
    const double n = std::sqrt((gm_star + gm_pl) / (109.0 * 109.0 * 109.0)), M0 = el0.mean_anomaly();
    keeler::body_field_storage<> f;
    double worst = 0, worst_r3 = 0;
    for (double t = 0; t < 1000; t += 0.377) {
      const auto k = keeler::state_from_elements(
          keeler::orbital_elements<>::from_mean_anomaly(109.0, e, 0.1, 0.3, 0.5, M0 + n * t), gm_star + gm_pl);
      sys.field_at(t, f);
      worst = std::max({worst, keeler_test::rel_err(f.position[1], k.r), keeler_test::rel_err(f.velocity[1], k.v)});
      double x, y, z, r3;
      sys.planet_positions(0, 1, &t, &x, &y, &z, &r3);
      CHECK(x == f.position[1].x());  // the lane form is the same sum
      const double rn = k.r.norm();
      worst_r3 = std::max(worst_r3, std::abs(r3 * rn * rn * rn - 1));
    }
    INFO("fixed-orbit table, e = " << e << ": " << sys.table_segments(0) << " pieces, own check " << sys.table_error(0)
                                   << ", vs the elements at time t " << worst << " (1/r^3: " << worst_r3 << ")");
    CHECK(sys.table_error(0) <= keeler::fixed_orbit_planets<>::table_tolerance);
    const double bound = 3e-15 * n * 1000 / ((1 - e) * (1 - e));
    CHECK(worst < bound);
    CHECK(worst_r3 < bound);
    CHECK(sys.table_segments(0) >= last_segments);
    last_segments = sys.table_segments(0);
  }
}
