// The umbrella header includes every layer, and the README's first program
// (examples/kepler_orbit.cpp does the same at length) compiles and is right.
#include <keeler/keeler.hpp>

#include <catch2/catch.hpp>

#include <cmath>

TEST_CASE("README quick-start: one orbit of a 130 au particle", "[keeler]") {
  const double gm = keeler::constants::G * 2.3;  // Fomalhaut, 2.3 Msun
  keeler::orbital_elements<> el{130.0, 0.11, 0.01, 0.0, 0.0, 0.0};
  auto s = keeler::state_from_elements(el, gm);
  const double period = 2 * std::acos(-1.0) * std::sqrt(130.0 * 130.0 * 130.0 / gm);
  // Half a period from periapsis: apoapsis, r = a (1 + e), at f = pi.
  auto half = s;
  REQUIRE(keeler::kepler_drift(half, period / 2, gm).ok());
  CHECK(half.r.norm() == Approx(130.0 * 1.11).epsilon(1e-12));
  CHECK(std::abs(std::abs(keeler::elements_from_state(half, gm).f) - std::acos(-1.0)) < 1e-9);
  // One full period returns to periapsis, r = a (1 - e).
  REQUIRE(keeler::kepler_drift(s, period, gm).ok());
  CHECK(std::abs(keeler::elements_from_state(s, gm).f) < 1e-12);
  CHECK(s.r.norm() == Approx(130.0 * 0.89).epsilon(1e-12));
}
