#include <keeler/core/constants.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace keeler::constants;

TEST_CASE("G in au^3 Msun^-1 yr^-2 follows from GM_sun, the au and the Julian year", "[constants]") {
  // GM_sun = 1.32712440041e20 m^3 s^-2 (DE430), au = 1.495978707e11 m (IAU
  // 2012 B2), the Julian year of 31557600 s: G = 39.476926421.
  const double au_m = 1.495978707e11, yr_s = 31557600.0;
  CHECK(G == Approx(1.32712440041e20 * yr_s * yr_s / (au_m * au_m * au_m)).epsilon(1e-11));
  // Kepler's third law: 1 au around 1 Msun takes one Gaussian year, which is
  // 365.2568983 d (2 pi / k, k = 0.01720209895); with the DE430 GM_sun and the
  // IAU au the period of a = 1 au is 365.256898 d to 7 digits.
  const double period_days = 2 * std::acos(-1.0) / std::sqrt(G) * year_in_days;
  CHECK(std::abs(period_days - 365.2568983) < 5e-6);
}

TEST_CASE("speed of light, Jupiter's mass and luminosity in keeler units", "[constants]") {
  CHECK(c == Approx(299792458.0 * 31557600.0 / 1.495978707e11).epsilon(1e-9));  // c in au per Julian yr
  CHECK(std::abs(1.0 / jupiter_mass - 1047.5655) < 1e-3);                       // IAU 2015 B3
  CHECK(year_in_s == 31557600.0);
  CHECK(day * 365.25 == 1.0);
  // L_sun converted back to W through kg, m and s.
  const double l_w = l_sun * sun_mass_in_kg * au_in_m * au_in_m / (year_in_s * year_in_s * year_in_s);
  CHECK(std::abs(l_w / 3.828e26 - 1) < 1e-13);
  CHECK(std::abs(sun_mass_in_kg / 1.98841e30 - 1) < 1e-5);  // GM_sun / G (CODATA 2018)
}

TEST_CASE("constants exist for every scalar type", "[constants]") {
  CHECK(std::abs(G_v<float> - 39.476926f) < 1e-5f);
  CHECK(std::abs(G_v<long double> - 39.476926421L) < 1e-9L);
  CHECK(std::abs(degree * 180 - std::acos(-1.0)) < 1e-15);
}
