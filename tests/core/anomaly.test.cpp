#include <keeler/core/anomaly.hpp>

#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

using keeler_test::eps;

// Kepler's equation residual in long double, so that the check itself does
// not add the round-off it is looking for.
template <class T>
long double kepler_residual(T E, T e, T M) {
  const long double El = E, el = e;
  return (El - el * std::sin(El)) - static_cast<long double>(M);
}

TEMPLATE_TEST_CASE("Kepler's equation is solved to round-off for 0 <= e <= 0.9999", "[anomaly]", double, long double) {
  using T = TestType;
  std::mt19937_64 rng(1);
  keeler_test::uniform_real ue(0.0, 0.9999), um(-20.0, 20.0);
  double worst = 0;
  for (int k = 0; k < 20000; ++k) {
    const T e = k == 0 ? T(0.9999) : T(ue(rng)), M = T(um(rng));
    const T E = keeler::eccentric_from_mean(M, e);
    CHECK(std::abs(E - M) <= e * (1 + 8 * eps<T>)+8 * eps<T> * std::abs(M));
    // Residual against |E| + |e sin E| (the size of the terms summed).
    const long double scale = std::abs((long double)E) + 1;
    const double r = double(std::abs(kepler_residual(E, e, M)) / scale / eps<T>);
    worst = std::max(worst, r);
  }
  INFO("worst |E - e sin E - M| / ((|E|+1) eps) = " << worst);
  CHECK(worst < 4);
}

TEST_CASE("near-parabolic periapsis keeps relative accuracy in E", "[anomaly]") {
  // e = 0.9999, M from 1e-12 to 1e-2: E - e sin E is computed without
  // cancellation, so the residual is small relative to M itself.
  for (double M = 1e-12; M < 1e-2; M *= 3.7) {
    const double e = 0.9999;
    const double E = keeler::eccentric_from_mean(M, e);
    const long double res = kepler_residual(E, e, M);
    INFO("M = " << M << " E = " << E);
    CHECK(std::abs(double(res)) / M < 8 * eps<double>);
    // Round trip through the accurate form of M(E).
    CHECK(keeler_test::rel_err(keeler::mean_from_eccentric(E, e), M) < 8 * eps<double>);
  }
}

TEMPLATE_TEST_CASE("true <-> eccentric <-> mean anomaly round trips", "[anomaly]", double, long double) {
  using T = TestType;
  std::mt19937_64 rng(2);
  keeler_test::uniform_real ue(0.0, 0.99), uf(-3.14, 3.14);
  for (int k = 0; k < 5000; ++k) {
    const T e = T(ue(rng)), f = T(uf(rng));
    const T E = keeler::eccentric_from_true(f, e);
    CHECK(keeler_test::angle_diff(keeler::true_from_eccentric(E, e), f) < 64 * eps<T>);
    // tan(f/2) = sqrt((1+e)/(1-e)) tan(E/2), the classical relation.
    const long double lhs = std::tan((long double)f / 2);
    const long double rhs = std::sqrt((1.0L + e) / (1.0L - e)) * std::tan((long double)E / 2);
    CHECK(std::abs(double(lhs - rhs)) <= 1e-12 * (1 + std::abs(double(lhs))));
    const T M = keeler::mean_from_true(f, e);
    CHECK(keeler_test::angle_diff(keeler::true_from_mean(M, e), f) < 1e4 * eps<T>);
  }
}

TEST_CASE("a circular orbit has M = E = f", "[anomaly]") {
  for (double M : {-7.0, -1.0, 0.0, 0.5, 3.0, 100.0}) {
    CHECK(keeler::eccentric_from_mean(M, 0.0) == M);
    CHECK(std::abs(keeler::true_from_mean(M, 0.0) - M) < 1e-15 * (1 + std::abs(M)));
  }
}

TEMPLATE_TEST_CASE("hyperbolic Kepler equation for 1 < e <= 100 and large M", "[anomaly]", double, long double) {
  using T = TestType;
  std::mt19937_64 rng(3);
  keeler_test::uniform_real ule(-9.0, 2.0), ulm(-6.0, 5.0);
  double worst = 0;
  for (int k = 0; k < 20000; ++k) {
    const T e = T(1 + std::pow(10.0, ule(rng)));  // 1 + 1e-9 .. 101
    const T M = T((k % 2 ? 1 : -1) * std::pow(10.0, ulm(rng)));
    const T H = keeler::hyperbolic_from_mean(M, e);
    // Residual relative to M, with the exact form e sinh H - H in long double
    // (sinh H - H by its series when |H| is small, as in the header).
    const long double Hl = H, el = e;
    const long double shx = std::abs(Hl) < 0.5L ? [&] {
      long double t = Hl * Hl * Hl / 6, s = t;
      for (int j = 2; j < 14; ++j) {
        t *= Hl * Hl / ((2.0L * j) * (2 * j + 1));
        s += t;
      }
      return s;
    }()
                                                : std::sinh(Hl) - Hl;
    const long double res = (el - 1) * Hl + el * shx - M;
    const double r = double(std::abs(res) / (std::abs((long double)M) + el * std::abs(shx)));
    worst = std::max(worst, r / double(eps<T>));
  }
  INFO("worst relative residual / eps = " << worst);
  // The residual sums three terms of size up to |M| each, rounded in T:
  // a handful of eps (seen: 9 for double, 15 for long double).
  CHECK(worst < 32);
}

TEST_CASE("hyperbolic and parabolic anomaly round trips", "[anomaly]") {
  for (double e : {1.0 + 1e-8, 1.5, 3.0, 100.0}) {
    const double f_inf = std::acos(-1 / e);
    for (double s = -0.99; s <= 0.99; s += 0.09) {
      const double f = s * f_inf;
      const double H = keeler::hyperbolic_from_true(f, e);
      CHECK(std::abs(keeler::true_from_hyperbolic(H, e) - f) < 1e-14);
      const double M = keeler::mean_from_true(f, e);
      INFO("e = " << e << " f = " << f << " M = " << M);
      CHECK(std::abs(keeler::true_from_mean(M, e) - f) < 1e-12);
    }
  }
  // Barker's equation: M = D + D^3/3, D = tan(f/2).
  for (double f = -3.0; f <= 3.0; f += 0.25) {
    const double M = keeler::mean_from_true(f, 1.0);
    const double D = std::tan(f / 2);
    CHECK(std::abs(M - (D + D * D * D / 3)) <= 1e-15 * (1 + std::abs(M)));
    CHECK(std::abs(keeler::true_from_mean(M, 1.0) - f) < 1e-14);
  }
}

TEST_CASE("anomaly functions reject eccentricities outside their conic", "[anomaly]") {
  CHECK_THROWS_WITH(keeler::eccentric_from_mean(1.0, -0.1),
                    "eccentric_from_mean: e = -0.10000000000000001 must satisfy 0 <= e < 1 (an ellipse)");
  CHECK_THROWS_AS(keeler::eccentric_from_mean(1.0, 1.0), keeler::invalid_input);
  CHECK_THROWS_AS(keeler::hyperbolic_from_mean(1.0, 0.5), keeler::invalid_input);
  CHECK_THROWS_AS(keeler::eccentric_from_mean(std::numeric_limits<double>::infinity(), 0.5), keeler::invalid_input);
  CHECK_THROWS_WITH(keeler::hyperbolic_from_true(2.5, 1.5),  // acos(-1/1.5) = 2.30
                    Catch::Contains("inside the asymptotes"));
}
