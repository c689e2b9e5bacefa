#include <keeler/disk/eccentric_grid.hpp>

#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

TEST_CASE("the grid ellipse through a point", "[eccentric_grid]") {
  const double e = 0.11, varpi = 0.7;
  keeler::eccentric_grid<> g(e, varpi, 100, 220, 0.5);
  CHECK(g.size() == 240);
  // Points on the ellipse a = 150.2 at several true anomalies map back to it.
  for (double f = -3.0; f <= 3.0; f += 0.5) {
    const double r = 150.2 * (1 - e * e) / (1 + e * std::cos(f));
    const double x = r * std::cos(f + varpi), y = r * std::sin(f + varpi);
    CHECK(g.semimajor_axis(x, y) == Approx(150.2).epsilon(1e-14));
    CHECK(g.bin(x, y) == 100);  // 150 <= a < 150.5
  }
  CHECK(g.bin(0.0, 50.0) == -1);
  CHECK(g.bin(0.0, 500.0) == -1);
}

TEST_CASE("annulus areas against a Monte-Carlo count", "[eccentric_grid]") {
  // Uniform points in a box; the fraction in each annulus estimates its area.
  keeler::eccentric_grid<> g(0.11, 0.3, 100, 220, 10);
  std::mt19937_64 rng(6);
  keeler_test::uniform_real u(-260, 260);
  const long n = 4000000;
  std::vector<long> count(g.size(), 0);
  for (long k = 0; k < n; ++k) {
    const double x = u(rng), y = u(rng);  // sequenced: argument order is unspecified
    const long b = g.bin(x, y);
    if (b >= 0) ++count[std::size_t(b)];
  }
  const double box = 520.0 * 520.0;
  double worst = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double est = box * double(count[i]) / double(n);
    const double sigma = box * std::sqrt(double(count[i])) / double(n);  // Poisson
    worst = std::max(worst, std::abs(est - g.area(i)) / sigma);
  }
  INFO("annulus areas vs Monte Carlo: worst deviation " << worst << " sigma");
  CHECK(worst < 4.5);  // 12 annuli: a 4.5-sigma excursion has probability ~1e-4
  // And the closed form: pi sqrt(1 - e^2) (a1^2 - a0^2).
  CHECK(g.area(0) ==
        Approx(std::numbers::pi * std::sqrt(1 - 0.11 * 0.11) * (110.0 * 110 - 100.0 * 100)).epsilon(1e-14));
}

TEST_CASE("invalid grids throw naming the value", "[eccentric_grid]") {
  CHECK_THROWS_WITH(keeler::eccentric_grid<>(1.0, 0, 100, 220, 0.5),
                    "eccentric_grid: e_grid = 1 must satisfy 0 <= e_grid < 1");
  CHECK_THROWS_WITH(keeler::eccentric_grid<>(0.1, 0, 100, 220, 0), "eccentric_grid: da = 0 must be > 0");
  CHECK_THROWS_WITH(keeler::eccentric_grid<>(0.1, 0, 100, 220.3, 0.5), Catch::Contains("whole number of steps"));
}
