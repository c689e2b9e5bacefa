#include <keeler/disk/wire_binning.hpp>

#include <keeler/core/kepler_drift.hpp>

#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

using keeler::orbital_elements;
constexpr double pi = std::numbers::pi;

TEST_CASE("every bound orbit's weights sum to 1", "[wire]") {
  keeler::wire_binner<> wb(keeler::eccentric_grid<>(0.11, 0, 100, 220, 0.5));
  double worst = 0;
  for (double e : {0.0, 0.1, 0.5, 0.9, 0.99}) {
    const auto w = wb.segments_of(orbital_elements<>{130, e, 0.01, 1.0, 2.0, 0});
    worst = std::max(worst, std::abs(std::accumulate(w.weight.begin(), w.weight.end(), 0.0) - 1));
  }
  // Simpson's composite rule of a smooth periodic function: exact to round-off.
  CHECK(worst < 1e-12);
}

TEST_CASE("segment weights against dM/df and against exact mean-anomaly differences", "[wire]") {
  keeler::wire_binner<> wb(keeler::eccentric_grid<>(0.11, 0, 100, 220, 0.5));
  const std::size_t n = wb.segments();
  for (double e : {0.1, 0.5, 0.9}) {
    const auto w = wb.segments_of(orbital_elements<>{130, e, 0, 0, 0, 0});
    double worst_pdf = 0, worst_exact = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double f0 = 2 * pi * double(k) / double(n), f1 = 2 * pi * double(k + 1) / double(n);
      const double fm = 0.5 * (f0 + f1);
      // dM/df at the middle times the width (midpoint rule, error O(h^2)).
      const double pdf = std::pow(1 - e * e, 1.5) / std::pow(1 + e * std::cos(fm), 2) * (f1 - f0) / (2 * pi);
      worst_pdf = std::max(worst_pdf, std::abs(w.weight[k] / pdf - 1));
      // Exact: the mean anomaly swept, M(f1) - M(f0), from the anomaly functions.
      double dM = keeler::mean_from_true(f1, e) - keeler::mean_from_true(f0, e);
      if (dM < 0) dM += 2 * pi;
      worst_exact = std::max(worst_exact, std::abs(w.weight[k] / (dM / (2 * pi)) - 1));
    }
    INFO("e = " << e << ": weights vs midpoint dM/df " << worst_pdf << ", vs exact M differences " << worst_exact);
    // Midpoint rule: relative error <= (h^2/24) max |g''/g| for g = (1 + e cos f)^-2,
    // g''/g = 2 e cos f / u + 6 e^2 sin^2 f / u^2 <= 2e/(1-e) + 6e^2/(1-e)^2.
    const double h = 2 * pi / double(n);
    CHECK(worst_pdf < h * h / 24 * (2 * e / (1 - e) + 6 * e * e / ((1 - e) * (1 - e))));
    // Simpson's error ~ h^4 f''''/2880 f: tiny until e -> 1.
    CHECK(worst_exact < 1e-8);
  }
}

TEST_CASE("orbits that follow the grid put all weight in one annulus", "[wire]") {
  // Circular orbit on a circular grid.
  keeler::wire_binner<> circ(keeler::eccentric_grid<>(0.0, 0, 100, 220, 0.5));
  REQUIRE(circ.add(orbital_elements<>{150.2, 0.0, 0.0, 0.3, 0.0, 0}));
  // An orbit with e = e_grid and the grid's orientation on the eccentric grid.
  keeler::wire_binner<> ecc(keeler::eccentric_grid<>(0.11, 0.4, 100, 220, 0.5));
  REQUIRE(ecc.add(orbital_elements<>{150.2, 0.11, 0.0, 0.0, 0.4, 0}));
  for (auto* wb : {&circ, &ecc}) {
    const auto& s = wb->weights();
    const auto peak = std::max_element(s.begin(), s.end());
    CHECK(std::size_t(peak - s.begin()) == 100);  // 150 <= 150.2 < 150.5
    CHECK(*peak == Approx(1.0).epsilon(1e-12));
    CHECK(wb->weight_outside() == 0.0);
  }
  // The same orbit misaligned by pi spreads over many annuli.
  keeler::wire_binner<> mis(keeler::eccentric_grid<>(0.11, 0.4, 100, 220, 0.5));
  REQUIRE(mis.add(orbital_elements<>{150.2, 0.11, 0.0, 0.0, 0.4 + pi, 0}));
  CHECK(*std::max_element(mis.weights().begin(), mis.weights().end()) < 0.2);
}

TEST_CASE("unbound orbits have no wire and are counted", "[wire]") {
  keeler::wire_binner<> wb(keeler::eccentric_grid<>(0.11, 0, 100, 220, 0.5));
  CHECK_FALSE(wb.add(orbital_elements<>{-50, 1.5, 0, 0, 0, 0}));
  CHECK_FALSE(wb.add(orbital_elements<>{1e300, 1.0, 0, 0, 0, 0}));
  CHECK(wb.add(orbital_elements<>{130, 0.2, 0, 0, 0, 0}));
  CHECK(wb.unbound_orbits() == 2);
  CHECK(wb.bound_orbits() == 1);
}

TEST_CASE("snapshot density converges to the wire profile", "[wire]") {
  // A ring: 1 orbit shape (a = 140, e = 0.2, inclined 0.02) with particles
  // at random mean anomalies. Snapshot and wire profiles are both
  // normalized per orbit; their L1 distance falls as N^-1/2 (Poisson).
  const keeler::eccentric_grid<> grid(0.11, 0, 100, 220, 2.0);
  keeler::wire_binner<> wb(grid);
  const orbital_elements<> shape{140, 0.2, 0.02, 0.5, 1.0, 0};
  REQUIRE(wb.add(shape));
  const auto wire_profile = wb.surface_density();
  std::mt19937_64 rng(7);
  keeler_test::uniform_real um(0, 2 * pi);
  std::vector<double> dist;
  for (std::size_t n : {1000u, 4000u, 16000u, 64000u}) {
    std::vector<double> x, y;
    for (std::size_t k = 0; k < n; ++k) {
      auto el = orbital_elements<>::from_mean_anomaly(shape.a, shape.e, shape.inc, shape.Omega, shape.omega, um(rng));
      const auto s = keeler::state_from_elements(el, 1.0);
      x.push_back(s.r.x()), y.push_back(s.r.y());
    }
    const auto snap = keeler::snapshot_surface_density<double>(grid, x, y);
    double l1 = 0, norm = 0;
    for (std::size_t i = 0; i < grid.size(); ++i) {
      l1 += std::abs(snap[i] - wire_profile[i]) * grid.area(i);
      norm += wire_profile[i] * grid.area(i);
    }
    dist.push_back(l1 / norm);
  }
  const double rate = std::log(dist.front() / dist.back()) / std::log(64.0);
  INFO("snapshot vs wire, L1 distance for N = 1e3, 4e3, 1.6e4, 6.4e4: "
       << dist[0] << ", " << dist[1] << ", " << dist[2] << ", " << dist[3] << "; convergence rate N^-" << rate);
  CHECK(rate == Approx(0.5).margin(0.12));
  CHECK(dist.back() < 0.05);
}
