// The integrator concept (integrate/integrator.hpp): both integrators on
// every kind of planetary system satisfy it, and it says which carry their
// planets through a checkpoint.
#include <keeler/integrate/integrator.hpp>

#include <keeler/forces/radiation.hpp>
#include <keeler/integrate/bulirsch_stoer.hpp>
#include <keeler/integrate/wisdom_holman.hpp>
#include <keeler/systems/fixed_orbits.hpp>
#include <keeler/systems/planet_ephemeris.hpp>

#include <catch2/catch.hpp>

TEST_CASE("both integrators, on every planetary system, are integrators", "[integrator]") {
  using fixed = keeler::fixed_orbit_planets<>;
  using nbody = keeler::nbody_planets<>;
  using table = keeler::planet_ephemeris<>;
  STATIC_REQUIRE(keeler::integrator<keeler::wisdom_holman<fixed>>);
  STATIC_REQUIRE(keeler::integrator<keeler::wisdom_holman<nbody>>);
  STATIC_REQUIRE(keeler::integrator<keeler::wisdom_holman<table>>);
  STATIC_REQUIRE(keeler::integrator<keeler::bulirsch_stoer<fixed, keeler::radiation_force<>>>);
  STATIC_REQUIRE(keeler::integrator<keeler::bulirsch_stoer<nbody>>);
  STATIC_REQUIRE(keeler::integrator<keeler::bulirsch_stoer<table>>);
  // Only the map with nbody_planets moves its system along.
  STATIC_REQUIRE(keeler::wisdom_holman<nbody>::carries_planets);
  STATIC_REQUIRE(!keeler::wisdom_holman<fixed>::carries_planets);
  STATIC_REQUIRE(!keeler::bulirsch_stoer<nbody>::carries_planets);
  STATIC_REQUIRE(keeler::wisdom_holman<fixed>::kind == keeler::integrator_kind::wisdom_holman);
  STATIC_REQUIRE(keeler::bulirsch_stoer<fixed>::kind == keeler::integrator_kind::bulirsch_stoer);
  // A type without the common shape is not one.
  STATIC_REQUIRE(!keeler::integrator<fixed>);
  STATIC_REQUIRE(!keeler::integrator<int>);
}

TEST_CASE("an integrator that carries its planets moves system() to the end of the call", "[integrator]") {
  const double gm_star = keeler::constants::G, gm_j = keeler::constants::G / 1047.5655;
  const auto jupiter = keeler::state_from_elements(keeler::orbital_elements<>{5.2, 0.05, 0, 0, 0, 0}, gm_star + gm_j);
  keeler::wisdom_holman wh(keeler::nbody_planets<>(gm_star, {{gm_j, jupiter}}), {.dt = 0.1});
  keeler::particle_batch<> none;
  wh.integrate(none, 0.0, 10.0);
  CHECK(wh.system().epoch() == Approx(10.0));
  CHECK(wh.system().planet(0).heliocentric.r != jupiter.r);
  // Bulirsch-Stoer tabulates the same planets and leaves its system as given.
  keeler::bulirsch_stoer bs(keeler::nbody_planets<>(gm_star, {{gm_j, jupiter}}));
  bs.integrate(none, 0.0, 10.0);
  CHECK(bs.system().epoch() == 0.0);
  CHECK(bs.system().planet(0).heliocentric.r == jupiter.r);
}
