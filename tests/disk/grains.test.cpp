#include <keeler/disk/grains.hpp>

#include <keeler/core/kepler_drift.hpp>

#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using keeler::constants::l_sun_si;

TEST_CASE("beta and the blow-out size for Fomalhaut", "[grains]") {
  // Paper, Section 2.1: L = 16 L_sun, M = 2.3 Msun, rho = 1 g cm^-3 give
  // s_blow ~ 8 micron.
  const double L = 16 * l_sun_si, M = 2.3, rho = 1000;
  const double s_blow = keeler::blowout_radius(rho, L, M);
  CHECK(s_blow == Approx(8e-6).epsilon(0.05));
  CHECK(keeler::grain_beta(s_blow, rho, L, M) == Approx(0.5).epsilon(1e-14));
  // beta scales as 1/s and back.
  CHECK(keeler::grain_beta(2 * s_blow, rho, L, M) == Approx(0.25).epsilon(1e-14));
  CHECK(keeler::grain_radius(0.1, rho, L, M) == Approx(5 * s_blow).epsilon(1e-14));
  // The Sun, rho = 1 g cm^-3, s = 1 micron: beta = 3 L / (16 pi c G M rho s)
  // = 0.5737 by hand with L = 3.828e26 W, GM = 1.32712440041e20 m^3 s^-2.
  const double by_hand = 3 * 3.828e26 / (16 * std::acos(-1.0) * 299792458.0 * 1.32712440041e20 * 1000 * 1e-6);
  CHECK(keeler::grain_beta(1e-6, 1000.0, l_sun_si, 1.0) == Approx(by_hand).epsilon(1e-14));
  // Burns, Lamy & Soter (1979), eq. (19): beta = 5.7e-5 Q_pr / (rho s) for
  // the Sun, rho in g cm^-3 and s in cm (Q_pr = 1): 0.57 at 1 micron.
  CHECK(keeler::grain_beta(1e-6, 1000.0, l_sun_si, 1.0) == Approx(5.7e-5 / 1e-4).epsilon(0.01));
}

TEST_CASE("a grain released from a circular orbit: e = beta/(1-beta), a = R/(1-e)", "[grains]") {
  const double gm = keeler::constants::G * 2.3, R = 130;
  const keeler::cartesian_state<> parent{{R, 0, 0}, {0, std::sqrt(gm / R), 0}};
  for (double beta : {0.00625, 0.05, 0.2, 0.4, 0.49}) {
    const auto el = keeler::grain_elements(parent, beta, gm);
    const double e = beta / (1 - beta);
    INFO("beta = " << beta);
    CHECK(el.e == Approx(e).epsilon(1e-13));
    CHECK(el.a == Approx(R / (1 - e)).epsilon(1e-12));
    CHECK(std::abs(el.f) < 1e-12);  // released at periapsis
    // Referred to GM instead (the frequent mistake) the orbit would look circular.
    CHECK(keeler::elements_from_state(parent, gm).e < 1e-14);
  }
  for (double beta : {0.5, 0.6}) {
    const auto el = keeler::grain_elements(parent, beta, gm);
    INFO("beta = " << beta);
    CHECK(el.e >= 1 - 1e-12);  // unbound (parabolic at exactly 1/2)
  }
}

TEST_CASE("invalid grain input throws naming the value", "[grains]") {
  CHECK_THROWS_WITH(keeler::grain_beta(-1e-6, 1000.0, l_sun_si, 1.0),
                    "grain_beta: s = -9.9999999999999995e-07 must be > 0 (m)");
  CHECK_THROWS_WITH(keeler::grain_beta(1e-6, 0.0, l_sun_si, 1.0), "grain_beta: density = 0 must be > 0 (kg m^-3)");
  const keeler::cartesian_state<> s{{1, 0, 0}, {0, 1, 0}};
  CHECK_THROWS_WITH(keeler::grain_elements(s, -0.1, 1.0), Catch::Contains("beta = -0.10000000000000001"));
  CHECK_THROWS_AS(keeler::grain_elements(s, 1.0, 1.0), keeler::invalid_input);
}
