#include <keeler/secular/laplace_lagrange.hpp>

#include "test_helpers.hpp"

#include <boost/math/special_functions/ellint_1.hpp>
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using keeler::laplace_lagrange;
using keeler::secular_planet;

namespace {
constexpr double pi = std::numbers::pi;
constexpr double arcsec_per_rad = 180.0 / pi * 3600.0;
constexpr double deg = pi / 180;

// Murray & Dermott (1999), sec. 7.3: Jupiter and Saturn about the Sun with
// m_J = 9.54786e-4, m_S = 2.85837e-4, a_J = 5.202545 au, a_S = 9.554841 au,
// observed mean motions n_J = 30.3374 deg/yr, n_S = 12.1890 deg/yr, and
// e_J = 0.0474622, varpi_J = 13.983865 deg, I_J = 1.30667 deg,
// Omega_J = 100.0381 deg; e_S = 0.0575481, varpi_S = 88.719425 deg,
// I_S = 2.48795 deg, Omega_S = 113.1334 deg.
laplace_lagrange<> jupiter_saturn() {
  return laplace_lagrange<>(1.0, {secular_planet<>{9.54786e-4, 5.202545, 0.0474622, 13.983865 * deg, 1.30667 * deg,
                                                   100.0381 * deg, 30.3374 * deg},
                                  secular_planet<>{2.85837e-4, 9.554841, 0.0575481, 88.719425 * deg, 2.48795 * deg,
                                                   113.1334 * deg, 12.1890 * deg}});
}
}  // namespace

TEST_CASE("Jupiter-Saturn: Murray & Dermott's example", "[laplace_lagrange]") {
  const auto ll = jupiter_saturn();
  auto g = ll.g(), f = ll.f();
  std::sort(g.data(), g.data() + g.size());
  std::sort(f.data(), f.data() + f.size());
  INFO("Jupiter-Saturn: g = " << g(0) * arcsec_per_rad << ", " << g(1) * arcsec_per_rad
                              << " arcsec/yr; f = " << f(0) * arcsec_per_rad << ", " << f(1) * arcsec_per_rad);
  // The Laplace coefficients at alpha = a_J/a_S = 0.544493 that M&D quote for
  // this example: b_{3/2}^(1) = 3.17296, b_{3/2}^(2) = 2.07110.
  const double alpha = 5.202545 / 9.554841;
  CHECK(std::round(keeler::laplace_coefficient(1.5, 1, alpha) * 1e5) / 1e5 == 3.17296);
  CHECK(std::round(keeler::laplace_coefficient(1.5, 2, alpha) * 1e5) / 1e5 == 2.07110);
  // The A matrix by hand from M&D eqs. 7.128-7.129 with those numbers, and
  // its eigenvalues in closed form, (tr -+ sqrt(tr^2 - 4 det)) / 2.
  const double nJ = 30.3374 * deg, nS = 12.1890 * deg, mJ = 9.54786e-4, mS = 2.85837e-4;
  const double A11 = nJ / 4 * mS / (1 + mJ) * alpha * alpha * 3.17296;
  const double A12 = -nJ / 4 * mS / (1 + mJ) * alpha * alpha * 2.07110;
  const double A21 = -nS / 4 * mJ / (1 + mS) * alpha * 2.07110;
  const double A22 = nS / 4 * mJ / (1 + mS) * alpha * 3.17296;
  CHECK(ll.A()(0, 0) == Approx(A11).epsilon(2e-6));
  CHECK(ll.A()(0, 1) == Approx(A12).epsilon(2e-6));
  CHECK(ll.A()(1, 0) == Approx(A21).epsilon(2e-6));
  CHECK(ll.A()(1, 1) == Approx(A22).epsilon(2e-6));
  const double tr = A11 + A22, det = A11 * A22 - A12 * A21;
  CHECK(g(0) == Approx((tr - std::sqrt(tr * tr - 4 * det)) / 2).epsilon(1e-5));
  CHECK(g(1) == Approx((tr + std::sqrt(tr * tr - 4 * det)) / 2).epsilon(1e-5));
  // With one mode at f = 0, the other is the trace of B = -(A11 + A22).
  CHECK(f(0) == Approx(-tr).epsilon(1e-5));
  CHECK(std::abs(f(1) * arcsec_per_rad) < 1e-9);
  // The book's frequencies, M&D eqs. 7.34-7.39 (p. 280), in deg/yr to the six
  // digits printed: g1 = 9.63435e-4, g2 = 6.09908e-3, f2 = -7.06251e-3
  // (3.468, 21.957, -25.425 arcsec/yr). Half a unit in the sixth digit.
  constexpr double deg_per_rad = 180.0 / pi;
  CHECK(std::abs(g(0) * deg_per_rad - 9.63435e-4) <= 0.5e-9);
  CHECK(std::abs(g(1) * deg_per_rad - 6.09908e-3) <= 0.5e-8);
  CHECK(std::abs(f(0) * deg_per_rad - (-7.06251e-3)) <= 0.5e-8);
  // The B rows sum to zero (so f = 0 is a mode: conservation of the total
  // angular momentum's direction).
  for (int j = 0; j < 2; ++j) CHECK(std::abs(ll.B().row(j).sum()) < 1e-15 * ll.B().cwiseAbs().maxCoeff());
  // Eigenvectors: A v = g v for each mode.
  const auto E = ll.e_modes();
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector2d v = E.col(i);
    CHECK((ll.A() * v - ll.g()(i) * v).norm() < 1e-12 * ll.A().norm() * v.norm());
  }
  // The mode sum reproduces the initial elements.
  const auto j0 = ll.planet(0, 0.0), s0 = ll.planet(1, 0.0);
  CHECK(j0.e() == Approx(0.0474622).epsilon(1e-12));
  CHECK(s0.varpi() == Approx(88.719425 * deg).epsilon(1e-12));
  CHECK(s0.inc() == Approx(2.48795 * deg).epsilon(1e-12));
  // ...and the secular equations dh/dt = A k: check by a centred difference.
  const double dt = 1.0;
  const auto jp = ll.planet(0, dt), jm = ll.planet(0, -dt), sp = ll.planet(1, dt), sm = ll.planet(1, -dt);
  const double dh = (jp.h - jm.h) / (2 * dt);
  CHECK(dh == Approx(ll.A()(0, 0) * j0.k + ll.A()(0, 1) * s0.k).epsilon(1e-8));
  const double dp = (sp.p - sm.p) / (2 * dt);
  CHECK(dp == Approx(ll.B()(1, 0) * j0.q + ll.B()(1, 1) * s0.q).epsilon(1e-8));
}

TEST_CASE("one planet: constant forced eccentricity and the free precession rate", "[laplace_lagrange]") {
  // Fomalhaut-like: 2.3 Msun, 1 M_J planet at 109 au with e = 0.123, varpi = 0.
  const double m_c = 2.3, m_p = keeler::constants::jupiter_mass, a_pl = 109, e_pl = 0.123;
  laplace_lagrange<> ll(m_c, {secular_planet<>{m_p, a_pl, e_pl, 0.0, 0.0, 0.0}});
  CHECK(std::abs(ll.g()(0)) < 1e-20);  // a lone planet does not precess
  const double a = 140.7;
  const auto f0 = ll.forced(a, 0.0), f1 = ll.forced(a, 1e7);
  const double e_ll = keeler::forced_eccentricity(a_pl, e_pl, a);
  CHECK(f0.e() == Approx(e_ll).epsilon(1e-14));
  CHECK(f1.e() == Approx(e_ll).epsilon(1e-14));
  CHECK(std::abs(f0.varpi()) < 1e-15);  // aligned with the planet
  // A direct secular average: a circular planet averaged over its orbit is a
  // ring whose potential at distance r in its plane is
  //   <1/|r - r_p|> = b_{1/2}^(0)(a_pl/r) / (2 r)  (r > a_pl; M&D eq. 6.67);
  // averaging that over a particle orbit of small e and reading off
  //   R(e) - R(0) = n a^2 A e^2 / 2
  // gives A without the Laplace-Lagrange expansion.
  laplace_lagrange<> circ(m_c, {secular_planet<>{m_p, a_pl, 0.0, 0.0, 0.0, 0.0}});
  const double G = keeler::constants::G;
  auto averaged = [&](double e) {
    // <b_{1/2}^(0)(a_pl/r) / (2 r)>_M in eccentric anomaly, 4096 points.
    const int n = 4096;
    double sum = 0;
    for (int k = 0; k < n; ++k) {
      const double E = 2 * pi * k / n, r = a * (1 - e * std::cos(E));
      sum += (1 - e * std::cos(E)) * 4 / pi * boost::math::ellint_1(a_pl / r) / (2 * r);
    }
    return G * m_p * sum / n;
  };
  const double e = 1e-3, n_mean = std::sqrt(G * m_c / (a * a * a));
  const double A_direct = 2 * (averaged(e) - averaged(0)) / (n_mean * a * a * e * e);
  const double A_ll = circ.free_precession(a);
  INFO("free precession at 140.7 au: L-L " << A_ll << " rad/yr, direct average " << A_direct);
  CHECK(A_direct == Approx(A_ll).epsilon(1e-4));  // O(e^2) and rounding of the difference
}

TEST_CASE("the paper's planet eccentricities (Table 1)", "[laplace_lagrange]") {
  // Chiang et al. (2009), Table 1: e_pl such that a particle at 140.7 au has
  // e_forced = 0.11 by eq. (ll). Our values come out ~2% higher than the
  // table's for every model (docs/secular.md: not rounding, which is <= 0.4%).
  struct row {
    double m, a_pl, e_table;
  };
  const row table[] = {{0.1, 120, 0.115}, {0.3, 115.5, 0.118}, {1, 109, 0.123}, {3, 101.5, 0.130}, {10, 94, 0.138}};
  for (const auto& r : table) {
    const double e_pl = keeler::planet_eccentricity_for_forced(r.a_pl, 0.11, 140.7);
    INFO("M_pl = " << r.m << " M_J, a_pl = " << r.a_pl << " au: e_pl = " << e_pl << " (table " << r.e_table
                   << ", ratio " << e_pl / r.e_table << ")");
    CHECK(keeler::forced_eccentricity(r.a_pl, e_pl, 140.7) == Approx(0.11).epsilon(1e-14));
    CHECK(e_pl / r.e_table == Approx(1.02).epsilon(0.006));
  }
}

TEST_CASE("invalid secular input throws naming the value", "[laplace_lagrange]") {
  CHECK_THROWS_WITH(laplace_lagrange<>(1.0, {secular_planet<>{1e-3, 5.0}, secular_planet<>{1e-3, 5.0}}),
                    Catch::Contains("must differ between planets"));
  CHECK_THROWS_WITH(laplace_lagrange<>(0.0, {secular_planet<>{1e-3, 5.0}}),
                    "laplace_lagrange: m_central = 0 must be > 0");
  CHECK_THROWS_WITH(keeler::forced_eccentricity(100.0, 1.2, 140.0),
                    "forced_eccentricity: e_pl = 1.2 must satisfy 0 <= e_pl < 1");
}
