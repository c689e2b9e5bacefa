#include <keeler/integrate/bulirsch_stoer_parts.hpp>

#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <cmath>

namespace bp = keeler::bs_parts;
constexpr std::size_t W = 8;
using lane6 = bp::lane6<double, W>;

TEST_CASE("the tableau reproduces a polynomial in h^2 exactly", "[bulirsch_stoer_parts]") {
  // If column j's first entry is T_j0 = p(h_j^2), h_j = H / n_j, with p of
  // degree <= j, then T_jj = p(0): Aitken-Neville is polynomial
  // interpolation at h = 0. Each lane and component has its own p. Round-off
  // in the entries (~eps |p|) is amplified at most by the Lebesgue constant
  // of extrapolation to 0 at the nodes (1/n_j)^2, sum_i |L_i(0)|: 1.7, 3.1,
  // 6.2, 12.7, 26.4, 55.8, 119 for j = 1..7; the bound is twice that.
  auto lebesgue = [](int j) {
    double sum = 0;
    for (int i = 0; i <= j; ++i) {
      double w = 1;
      const double xi = 1.0 / ((2.0 * (i + 1)) * (2.0 * (i + 1)));
      for (int k = 0; k <= j; ++k)
        if (k != i) {
          const double xk = 1.0 / ((2.0 * (k + 1)) * (2.0 * (k + 1)));
          w *= -xk / (xi - xk);
        }
      sum += std::abs(w);
    }
    return sum;
  };
  const bp::sequence<double> seq;
  const double H = 0.7;
  auto p = [](std::size_t deg, std::size_t lane, std::size_t comp, double x) {
    double v = 0, c = 1.0 + 0.1 * double(lane) - 0.3 * double(comp);
    for (std::size_t d = 0; d <= deg; ++d, c *= -0.55) v += c * std::pow(x, double(d));
    return v;
  };
  for (std::size_t deg = 0; deg <= 7; ++deg) {
    std::array<std::array<lane6, bp::max_columns + 1>, 2> rows;
    const int jmax = 7;
    for (int j = 0; j <= jmax; ++j) {
      auto& cur = rows[std::size_t(j & 1)];
      const auto& prev = rows[std::size_t((j + 1) & 1)];
      const double h = H / seq.n[std::size_t(j)];
      for (std::size_t q = 0; q < 6; ++q)
        for (std::size_t l = 0; l < W; ++l) cur[0].c[q][l] = p(deg, l, q, h * h);
      bp::extrapolate<W>(j, seq, cur, prev);
      if (j < int(deg)) continue;
      double worst = 0, size = 0;
      for (std::size_t q = 0; q < 6; ++q)
        for (std::size_t l = 0; l < W; ++l) {
          worst = std::max(worst, std::abs(cur[std::size_t(j)].c[q][l] - p(deg, l, q, 0.0)));
          size = std::max(size, std::abs(p(deg, l, q, 0.0)));
        }
      INFO("degree " << deg << ", column " << j << ": " << worst / keeler_test::eps<double> << " eps");
      CHECK(worst <= 2 * lebesgue(j) * size * keeler_test::eps<double>);
    }
  }
}

TEST_CASE("the modified midpoint is exact for a constant force and its error goes as h^2", "[bulirsch_stoer_parts]") {
  // Lanes: 1D oscillators x'' = -w^2 x with w per lane (x, v in components
  // 0 and 3); and, in lane 7, a constant acceleration (w = 0), which Gragg's
  // rule integrates exactly. The error for n and 2n substeps falls by 4.
  double w2[W];
  for (std::size_t l = 0; l < W; ++l) w2[l] = l == 7 ? 0.0 : 0.5 + 0.2 * double(l);
  auto rhs = [&](const double*, const lane6& y, lane6& d) {
    for (std::size_t l = 0; l < W; ++l) {
      for (std::size_t q = 0; q < 3; ++q) d.c[q][l] = y.c[q + 3][l];
      d.c[3][l] = l == 7 ? -1.5 : -w2[l] * y.c[0][l];
      d.c[4][l] = d.c[5][l] = 0;
    }
  };
  lane6 y{}, f0;
  bp::midpoint_work<double, W> work;
  for (std::size_t l = 0; l < W; ++l) y.c[0][l] = 1, y.c[3][l] = 0.3;
  double t[W] = {}, H[W];
  for (std::size_t l = 0; l < W; ++l) H[l] = 0.1;  // w H <= 0.13: the h^2 term dominates
  rhs(t, y, f0);
  auto error_at = [&](int n, std::size_t l) {
    const lane6& d = bp::modified_midpoint<W>(t, H, n, y, f0, rhs, work);  // the increment z_n - y
    const double w = std::sqrt(w2[l]), T = H[l];
    const double x = l == 7 ? 1 + 0.3 * T - 0.75 * T * T : std::cos(w * T) + 0.3 / w * std::sin(w * T);
    return std::abs(y.c[0][l] + d.c[0][l] - x);
  };
  CHECK(error_at(2, 7) < 4 * keeler_test::eps<double>);
  CHECK(error_at(6, 7) < 4 * keeler_test::eps<double>);
  for (std::size_t l = 0; l < 7; ++l) {
    const double e4 = error_at(4, l), e8 = error_at(8, l);
    INFO("lane " << l);
    CHECK(e4 / e8 == Approx(4).epsilon(0.01));
  }
}

TEST_CASE("the error norm scales positions by |r| and velocities by |v|", "[bulirsch_stoer_parts]") {
  // Lane l starts at r = (100, 0, 0), v = (0, 1, 0); hi and lo are the
  // step's increments, which differ by 1e-6 in x (lane 0), by 1e-6 in vz
  // (lane 1, a component through zero: scaled by |v|, not by itself), by
  // nothing (lane 2); in lane 3 the increment doubles r, and the scale is
  // the end's |r| = 200, the larger of start and end.
  lane6 y0{}, hi{}, lo{};
  for (std::size_t l = 0; l < W; ++l) y0.c[0][l] = 100, y0.c[4][l] = 1;
  hi.c[0][0] = 1e-6;
  hi.c[5][1] = 1e-6;
  hi.c[0][3] = 100 + 1e-6, lo.c[0][3] = 100;
  double err[W];
  bp::error_norm<W>(1e-8, 0.0, y0.data(), hi.data(), lo.data(), err);
  CHECK(err[0] == Approx(1e-6 / (1e-8 * 100)).epsilon(1e-6));
  CHECK(err[1] == Approx(1e-6 / 1e-8).epsilon(1e-9));
  CHECK(err[2] == 0);
  CHECK(err[3] == Approx(1e-6 / (1e-8 * 200)).epsilon(1e-6));
}

TEST_CASE("the compensated sum keeps what plain addition rounds away", "[bulirsch_stoer_parts]") {
  // 10^6 increments of 1e-10 added to 1: the plain sum loses ~1e-16 per
  // addition (up to 1e-10 in all); the two-sum's y + c is the exact sum
  // 1 + 1e-4 to an ulp of it, and it is exact in either order of magnitude.
  double y = 1, c = 0, plain = 1;
  for (int i = 0; i < 1000000; ++i) bp::compensated_add(y, c, 1e-10), plain += 1e-10;
  const long double exact = 1.0L + 1000000.0L * (long double)1e-10;
  CHECK(std::abs((long double)y + c - exact) < 2.3e-16L);
  CHECK(std::abs((long double)plain - exact) > 1e-13L);
  double small = 1e-20, cs = 0;
  bp::compensated_add(small, cs, 1.0);
  CHECK(small == 1.0);
  CHECK(cs == 1e-20);
}

TEST_CASE("the controller on a known error model", "[bulirsch_stoer_parts]") {
  // err_j(H) = C H^(2j+1) (the leading term of column j's error). The
  // proposal from column j must give err_j(H_j) = 0.65 * 0.94^(2j+1), the
  // controller's safety target; a step is accepted at the first column
  // j >= k - 1 with err <= 1 and rejected once j reaches min(k + 1, last);
  // the next column minimises the work per unit time A_j / H_j.
  const bp::step_controller<double> c{7};
  const double C = 1e3, H = 0.3;
  auto err = [&](int j, double h) { return C * std::pow(h, 2 * j + 1); };
  bp::control<double> s;
  s.k = 4;
  int accepted = -1;
  for (int j = 1; j <= 7 && s.d == bp::decision::pending; ++j) {
    c.observe(s, j, err(j, H));
    if (s.d == bp::decision::accepted) accepted = j;
  }
  REQUIRE(accepted >= s.k - 1);
  CHECK(err(accepted, H) <= 1);
  CHECK(err(accepted - 1, H) > 1);  // the first column that passed (j >= k - 1 = 3)
  for (int j = s.k - 2; j <= accepted; ++j) {
    const double target = 0.65 * std::pow(0.94, 2 * j + 1);
    INFO("column " << j);
    const double hj = c.proposed_step(s, j, H);
    if (hj > H / 50 && hj < 4 * H) CHECK(err(j, hj) == Approx(target).epsilon(1e-12));
  }
  // The order chosen: the least work per unit time among the columns the
  // rule compares (ja - 1, ja, ja + 1 after stretching).
  const int ja = s.accepted_column;
  const double h_down = c.proposed_step(s, ja - 1, H), h_here = c.proposed_step(s, ja, H);
  const double w_down = c.work_of(ja - 1) / h_down, w_here = c.work_of(ja) / h_here;
  const double next = c.next_step(s, H);
  if (w_down < 0.8 * w_here) {
    CHECK(s.k == std::max(ja - 1, 3));
    CHECK(next == h_down);
  } else if (w_here < 0.9 * w_down) {
    CHECK(s.k == ja + 1);
    CHECK(next == Approx(h_here * c.work_of(ja + 1) / c.work_of(ja)).epsilon(1e-15));
  } else {
    CHECK(s.k == std::max(ja, 3));
  }
  // Too large a step: no column passes; rejected at min(k + 1, last) with a
  // smaller step proposed.
  bp::control<double> r;
  r.k = 4;
  for (int j = 1; j <= 7 && r.d == bp::decision::pending; ++j) c.observe(r, j, err(j, 30.0));
  CHECK(r.d == bp::decision::rejected);
  CHECK(c.retry_step(r, 30.0) < 30.0);
  // A non-finite error: step cut tenfold.
  bp::control<double> nf;
  nf.k = 3;
  for (int j = 1; j <= 7 && nf.d == bp::decision::pending; ++j)
    c.observe(nf, j, std::numeric_limits<double>::infinity());
  CHECK(c.retry_step(nf, 1.0) == 0.1);
}
