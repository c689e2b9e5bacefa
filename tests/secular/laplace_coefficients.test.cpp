#include <keeler/secular/laplace_coefficients.hpp>

#include "test_helpers.hpp"

#include <boost/math/special_functions/ellint_1.hpp>
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using keeler::laplace_coefficient;
using keeler::laplace_coefficient_derivative;
using keeler_test::rel_err;

namespace {
constexpr double pi = std::numbers::pi;
}

TEST_CASE("b_{1/2}^(0)(alpha) = (4/pi) K(alpha)", "[laplace]") {
  // Murray & Dermott (1999) eq. 6.67 with Landen's transformation; K the
  // complete elliptic integral of the first kind with modulus alpha.
  double worst = 0;
  for (double alpha : {0.0, 1e-3, 0.1, 0.3, 0.5, 0.7, 0.8, 0.9, 0.94, 0.95, 0.951, 0.97, 0.99, 0.995, 0.999}) {
    const double ref = 4 / pi * boost::math::ellint_1(alpha);
    const double b = laplace_coefficient(0.5, 0, alpha);
    INFO("alpha = " << alpha);
    worst = std::max(worst, rel_err(b, ref));
  }
  INFO("b_{1/2}^(0) vs 4K/pi: worst relative error " << worst);
  CHECK(worst < 1e-14);
}

TEST_CASE("recurrences between neighbouring j and s", "[laplace]") {
  // Brouwer & Clemence (1961), ch. 15 (M&D eqs. 6.70-6.71 in other form):
  //  (j - s) b_s^(j) = (j - 1)(alpha + 1/alpha) b_s^(j-1) - (j + s - 2) b_s^(j-2),
  //  b_{s+1}^(j) = (s + j)/s (1 + alpha^2)/(1 - alpha^2)^2 b_s^(j)
  //                - 2 (j - s + 1)/s alpha/(1 - alpha^2)^2 b_s^(j+1).
  double worst_j = 0, worst_s = 0;
  for (double s : {0.5, 1.5, 2.5, 1.25}) {
    for (double alpha : {0.2, 0.5, 0.8, 0.93, 0.96, 0.99}) {
      for (int j = 2; j <= 30; ++j) {
        const double lhs = (j - s) * laplace_coefficient(s, j, alpha);
        const double t1 = (j - 1) * (alpha + 1 / alpha) * laplace_coefficient(s, j - 1, alpha);
        const double t2 = (j + s - 2) * laplace_coefficient(s, j - 2, alpha);
        // error relative to the size of the terms that cancel
        worst_j = std::max(worst_j, std::abs(lhs - (t1 - t2)) / std::max({std::abs(t1), std::abs(t2), 1e-300}));
      }
      for (int j = 0; j <= 30; ++j) {
        const double a2 = 1 - alpha * alpha;
        const double t1 = (s + j) / s * (1 + alpha * alpha) / (a2 * a2) * laplace_coefficient(s, j, alpha);
        const double t2 = 2 * (j - s + 1) / s * alpha / (a2 * a2) * laplace_coefficient(s, j + 1, alpha);
        const double lhs = laplace_coefficient(s + 1, j, alpha);
        worst_s = std::max(worst_s, std::abs(lhs - (t1 - t2)) / std::max({std::abs(t1), std::abs(t2), 1e-300}));
      }
    }
  }
  INFO("recurrences: worst residual in j " << worst_j << ", in s " << worst_s << " (relative to the largest term)");
  CHECK(worst_j < 1e-13);
  CHECK(worst_s < 1e-13);
}

TEST_CASE("derivatives: the analytic formula and finite differences", "[laplace]") {
  // M&D eq. 6.70: d b_s^(j) / d alpha = s (b_{s+1}^(j-1) - 2 alpha b_{s+1}^(j) + b_{s+1}^(j+1)),
  // with b^(-1) = b^(1).
  double worst = 0, worst_fd = 0, worst_2 = 0;
  for (double alpha : {0.1, 0.4, 0.7, 0.9, 0.96, 0.99}) {
    for (int j : {0, 1, 2, 5, 12}) {
      const double s = 1.5;
      const double d1 = laplace_coefficient_derivative(s, j, alpha, 1);
      const double jm = laplace_coefficient(s + 1, j == 0 ? 1 : j - 1, alpha);
      const double formula =
          s * (jm - 2 * alpha * laplace_coefficient(s + 1, j, alpha) + laplace_coefficient(s + 1, j + 1, alpha));
      worst = std::max(worst, rel_err(d1, formula));
      // Second derivative, M&D eq. 6.71: s (D b_{s+1}^(j-1) - 2 alpha D b_{s+1}^(j)
      //   + D b_{s+1}^(j+1) - 2 b_{s+1}^(j)).
      const double d2 = laplace_coefficient_derivative(s, j, alpha, 2);
      const double f2 =
          s * (laplace_coefficient_derivative(s + 1, j == 0 ? 1 : j - 1, alpha, 1) -
               2 * alpha * laplace_coefficient_derivative(s + 1, j, alpha, 1) +
               laplace_coefficient_derivative(s + 1, j + 1, alpha, 1) - 2 * laplace_coefficient(s + 1, j, alpha));
      worst_2 = std::max(worst_2, rel_err(d2, f2));
      // Central difference with h = 1e-5 times the scale on which b varies,
      // min(1 - alpha, alpha / (j + 1)) (b ~ alpha^j near 0, ~ (1 - alpha)^-2s
      // near 1): truncation h^2 b'''/(6 b') ~ 1e-10, round-off ~1e-11.
      const double h = 1e-5 * std::min(1 - alpha, alpha / (j + 1));
      const double fd = (laplace_coefficient(s, j, alpha + h) - laplace_coefficient(s, j, alpha - h)) / (2 * h);
      worst_fd = std::max(worst_fd, rel_err(fd, d1));
    }
  }
  INFO("derivatives: first vs M&D 6.70 " << worst << ", second vs 6.71 " << worst_2 << ", first vs central difference "
                                         << worst_fd);
  CHECK(worst < 1e-13);
  CHECK(worst_2 < 1e-12);
  CHECK(worst_fd < 1e-8);
}

TEST_CASE("alpha = 0 limits and small alpha", "[laplace]") {
  for (double s : {0.5, 1.5, 2.5}) {
    CHECK(laplace_coefficient(s, 0, 0.0) == 2.0);
    CHECK(laplace_coefficient(s, 3, 0.0) == 0.0);
    // b_s^(1) = 2 s alpha (1 + ...): its derivative at 0 is 2 s.
    CHECK(laplace_coefficient_derivative(s, 1, 0.0, 1) == Approx(2 * s).epsilon(1e-15));
    CHECK(laplace_coefficient_derivative(s, 0, 0.0, 1) == 0.0);
    // b_s^(2) = s (s+1) alpha^2 (1 + ...): second derivative 2 s (s+1).
    CHECK(laplace_coefficient_derivative(s, 2, 0.0, 2) == Approx(2 * s * (s + 1)).epsilon(1e-15));
  }
  // Leading terms for alpha = 1e-4: b_{3/2}^(1) = 3 alpha (1 + 15/8 alpha^2).
  const double a = 1e-4;
  CHECK(laplace_coefficient(1.5, 1, a) == Approx(3 * a * (1 + 15.0 / 8 * a * a)).epsilon(1e-15));
}

TEST_CASE("the two methods agree where both apply, and alpha -> 1", "[laplace]") {
  // Series (alpha <= 0.95) and trapezoid (above) checked against each other.
  double worst = 0;
  // The trapezoid sums oscillating terms, so it loses the digits of
  // b^(j) / b^(0) ~ alpha^j; it is used only for alpha > 0.95, and compared
  // here where alpha^j > 1e-2.
  for (double alpha : {0.5, 0.8, 0.9, 0.95, 0.97})
    for (int j : {0, 1, 2, 7, 20, 30})
      for (int n : {0, 1, 2, 3}) {
        if (std::pow(alpha, j) < 1e-2) continue;
        worst = std::max(worst, rel_err(keeler::detail::laplace_trapezoid(1.5, j, alpha, n),
                                        keeler::detail::laplace_series(1.5, j, alpha, n)));
      }
  INFO("series vs trapezoid: worst relative difference " << worst);
  CHECK(worst < 1e-13);
  // Near alpha = 1: b_{1/2}^(0) ~ (2/pi) ln(8 / (1 - alpha)) + O((1-alpha) ln).
  const double alpha = 0.9999;
  const double b = laplace_coefficient(0.5, 0, alpha);
  CHECK(rel_err(b, 4 / pi * boost::math::ellint_1(alpha)) < 1e-14);
  CHECK(std::abs(b - 2 / pi * std::log(8 / (1 - alpha))) < 1e-3);
  // b_{3/2}^(1) (1 - alpha)^2 -> 2/pi... as alpha -> 1 (the 1/(1-alpha)^2 pole).
  for (double al : {0.99, 0.999}) {
    const double scaled = laplace_coefficient(1.5, 1, al) * (1 - al) * (1 - al);
    CHECK(scaled == Approx(2 / pi).epsilon(0.02));
  }
}

TEST_CASE("invalid Laplace-coefficient input throws naming the value", "[laplace]") {
  CHECK_THROWS_WITH(laplace_coefficient(1.5, 1, 1.0), "laplace_coefficient: alpha = 1 must satisfy 0 <= alpha < 1");
  CHECK_THROWS_WITH(laplace_coefficient(-0.5, 1, 0.5), "laplace_coefficient: s = -0.5 must be > 0");
  CHECK_THROWS_WITH(laplace_coefficient(1.5, -1, 0.5), "laplace_coefficient: j = -1 must be >= 0");
  CHECK_THROWS_WITH(laplace_coefficient_derivative(1.5, 1, 0.5, -2),
                    "laplace_coefficient_derivative: n = -2 must be >= 0");
}
