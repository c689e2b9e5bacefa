#include <keeler/core/elements.hpp>

#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

using keeler::orbital_elements;
using keeler_test::angle_diff;
using keeler_test::eps;
using keeler_test::rel_err;

namespace {
constexpr double pi = std::numbers::pi;

// A random orbit of the kind the issue asks for: elliptic e in [0, 0.9999]
// or hyperbolic e in (1, 100], inc in [0, pi], with exact e = 0 and exact
// inc = 0 / pi in a share of the draws.
template <class T>
orbital_elements<T> random_orbit(std::mt19937_64& rng, bool hyperbolic) {
  keeler_test::uniform_real u01(0.0, 1.0);
  orbital_elements<T> el;
  const double pick = u01(rng);
  if (hyperbolic) {
    el.e = T(1 + std::pow(10.0, -6 + 8 * u01(rng)));  // 1 + 1e-6 .. 101
    el.e = std::min(el.e, T(100));
    el.a = -T(std::pow(10.0, -2 + 5 * u01(rng)));
    const double f_inf = std::acos(-1 / double(el.e));
    el.f = T((2 * u01(rng) - 1) * 0.99 * f_inf);
  } else {
    el.e = pick < 0.05 ? T(0) : pick < 0.1 ? T(0.9999) : T(0.9999 * u01(rng));
    el.a = T(std::pow(10.0, -2 + 5 * u01(rng)));
    el.f = T((2 * u01(rng) - 1) * pi);
  }
  const double pinc = u01(rng);
  el.inc = pinc < 0.05 ? T(0) : pinc < 0.08 ? T(pi) : T(pi * u01(rng));
  el.Omega = T(2 * pi * u01(rng));
  el.omega = T(2 * pi * u01(rng));
  return el;
}
}  // namespace

TEMPLATE_TEST_CASE("state -> elements -> state round trip over 10^5 random orbits", "[elements]", double, long double) {
  using T = TestType;
  const int n = std::is_same_v<T, double> ? 100000 : 20000;
  std::mt19937_64 rng(11);
  const T gm = T(39.476926421) * T(2.3);
  double worst_r = 0, worst_v = 0, worst_hyp_r = 0, worst_hyp_v = 0, worst_raw = 0;
  for (int k = 0; k < n; ++k) {
    const bool hyp = k % 4 == 3;
    const auto el = random_orbit<T>(rng, hyp);
    const auto s = keeler::state_from_elements(el, gm);
    const auto back = keeler::state_from_elements(keeler::elements_from_state(s, gm), gm);
    // Conditioning of r = p / (1 + e cos f) on one-ulp errors in e and f:
    // dr/r = (de cos f - e sin f df) / (1 + e cos f), so cond = (1 + e) /
    // (1 + e cos f) (2e4 at the apoapsis of e = 0.9999, large near a
    // hyperbola's asymptotes); |v| likewise. Errors are stated in eps after
    // dividing by it.
    const double cond = double((1 + el.e) / (1 + el.e * std::cos(el.f)));
    const double er = double(rel_err(back.r, s.r) / eps<T>) / cond;
    const double ev = double(rel_err(back.v, s.v) / eps<T>) / cond;
    worst_raw = std::max(worst_raw, double(rel_err(back.r, s.r) / eps<T>));
    (hyp ? worst_hyp_r : worst_r) = std::max(hyp ? worst_hyp_r : worst_r, er);
    (hyp ? worst_hyp_v : worst_v) = std::max(hyp ? worst_hyp_v : worst_v, ev);
  }
  INFO("state round trip, worst error / (eps * cond): ellipse r "
       << worst_r << " v " << worst_v << ", hyperbola r " << worst_hyp_r << " v " << worst_hyp_v
       << "; unscaled worst |dr|/r = " << worst_raw << " eps");
  // The rebuilt state goes through p, e and u = omega + f, each recovered to a
  // few ulp, so once the conditioning is divided out the error is a few eps.
  CHECK(worst_r < 32);
  CHECK(worst_v < 32);
  CHECK(worst_hyp_r < 32);
  CHECK(worst_hyp_v < 32);
}

TEST_CASE("elements -> state -> elements recovers the elements", "[elements]") {
  std::mt19937_64 rng(12);
  const double gm = 39.476926421;
  double worst_a = 0, worst_e = 0, worst_inc = 0, worst_angle = 0;
  for (int k = 0; k < 100000; ++k) {
    const bool hyp = k % 4 == 3;
    const auto el = random_orbit<double>(rng, hyp);
    const auto b = keeler::elements_from_state(keeler::state_from_elements(el, gm), gm);
    // a = p / ((1 - e)(1 + e)): da/a = dp/p + 2 e^2/|1 - e^2| de/e.
    const double cond = 1 + 2 * el.e * el.e / std::abs((1 - el.e) * (1 + el.e));
    worst_a = std::max(worst_a, rel_err(b.a, el.a) / cond / eps<double>);
    // e comes from v x h, and h = r x v loses digits where r and v are nearly
    // parallel (far out on a hyperbola): the same (1 + e)/(1 + e cos f).
    const double cond_e = (1 + el.e) / (1 + el.e * std::cos(el.f));
    worst_e = std::max(worst_e, std::abs(b.e - el.e) / std::max(1.0, el.e) / cond_e / eps<double>);
    worst_inc = std::max(worst_inc, angle_diff(b.inc, el.inc) / eps<double>);
    // Angles by degeneracy: equatorial -> compare Omega + omega (+ f), circular
    // -> compare omega + f, otherwise each.
    const bool equatorial = el.inc == 0 || el.inc == pi;
    const bool circular = el.e == 0;
    double d = 0;
    // The node direction is conditioned by 1/sin(inc) and the periapsis
    // direction by 1/e: those angles are compared after multiplying by them.
    const double sin_inc = std::sin(el.inc), e_or_1 = std::min(1.0, el.e);
    if (!equatorial) d = std::max(d, angle_diff(b.Omega, el.Omega) * sin_inc);
    if (el.inc == 0 && !circular) d = std::max(d, angle_diff(b.Omega + b.omega, el.Omega + el.omega) * e_or_1);
    // The phase inherits the (1 + e)/(1 + e cos f) of the state round trip.
    const double cond_f = (1 + el.e) / (1 + el.e * std::cos(el.f));
    if (!equatorial && !circular) d = std::max(d, angle_diff(b.omega, el.omega) * e_or_1 * sin_inc);
    if (el.inc == 0) d = std::max(d, angle_diff(b.Omega + b.omega + b.f, el.Omega + el.omega + el.f) / cond_f);
    if (!equatorial) d = std::max(d, angle_diff(b.omega + b.f, el.omega + el.f) / cond_f);
    if (!circular && !equatorial) d = std::max(d, angle_diff(b.f, el.f) * e_or_1 / cond_f);
    worst_angle = std::max(worst_angle, d / eps<double>);
  }
  INFO("elements round trip, worst error in eps: a/cond " << worst_a << ", e " << worst_e << ", inc " << worst_inc
                                                          << ", angles " << worst_angle);
  CHECK(worst_a < 64);
  CHECK(worst_e < 64);
  CHECK(worst_inc < 64);
  CHECK(worst_angle < 64);
}

TEST_CASE("degenerate conventions: e = 0 and inc = 0", "[elements]") {
  const double gm = 1.0;
  // Circular, inclined: omega = 0 and f is the argument of latitude.
  orbital_elements<> c{2.0, 0.0, 0.3, 1.0, 0.7, 0.5};
  auto b = keeler::elements_from_state(keeler::state_from_elements(c, gm), gm);
  CHECK(b.e < 4 * eps<double>);
  // Equatorial, eccentric: Omega = 0, omega is the longitude of periapsis.
  orbital_elements<> q{2.0, 0.3, 0.0, 1.0, 0.7, 0.5};
  b = keeler::elements_from_state(keeler::state_from_elements(q, gm), gm);
  CHECK(b.Omega == 0.0);
  CHECK(b.inc == 0.0);
  CHECK(angle_diff(b.omega, 1.7) < 8 * eps<double>);
  CHECK(angle_diff(b.f, 0.5) < 8 * eps<double>);
  // A state built by hand: circular, equatorial, at +y, prograde.
  const keeler::vec3<> r(0, 1, 0), v(-1, 0, 0);
  b = keeler::elements_from_state(r, v, gm);
  CHECK(b.e == 0.0);
  CHECK(b.a == 1.0);
  CHECK(b.Omega == 0.0);
  CHECK(b.omega == 0.0);
  CHECK(angle_diff(b.f, pi / 2) == 0.0);
}

TEST_CASE("Vallado's RV2COE example (Fundamentals of Astrodynamics, ex. 2-5)", "[elements]") {
  // r = (6524.834, 6862.875, 6448.296) km, v = (4.901327, 5.533756, -1.976341)
  // km/s, mu = 398600.4418 km^3/s^2: p = 11067.790 km, a = 36127.343 km,
  // e = 0.832853, i = 87.870 deg, Omega = 227.898 deg, omega = 53.38 deg,
  // nu = 92.335 deg (Vallado 2013, 4th ed., Example 2-5).
  const keeler::vec3<> r(6524.834, 6862.875, 6448.296), v(4.901327, 5.533756, -1.976341);
  const auto el = keeler::elements_from_state(r, v, 398600.4418);
  const double deg = pi / 180;
  CHECK(std::abs(el.a - 36127.343) < 0.01);
  CHECK(std::abs(el.a * (1 - el.e * el.e) - 11067.790) < 0.01);
  CHECK(std::abs(el.e - 0.832853) < 1e-6);
  CHECK(std::abs(el.inc / deg - 87.870) < 1e-3);
  CHECK(std::abs(el.Omega / deg - 227.898) < 1e-3);
  CHECK(std::abs(el.omega / deg - 53.38) < 0.01);
  CHECK(std::abs(el.f / deg - 92.335) < 1e-3);
}

TEST_CASE("mean anomaly in and out", "[elements]") {
  const double gm = 39.476926421 * 2.3;
  for (double e : {0.0, 0.11, 0.9, 0.9999, 1.5, 30.0}) {
    const double a = e < 1 ? 130.0 : -130.0;
    for (double M : {-2.0, 0.0, 0.3, 3.0}) {
      const auto el = orbital_elements<>::from_mean_anomaly(a, e, 0.02, 1.0, 2.0, M);
      const auto b = keeler::elements_from_state(keeler::state_from_elements(el, gm), gm);
      INFO("e = " << e << " M = " << M);
      // For e = 0 the periapsis is undefined: omega + M is what is kept.
      const double got = e == 0 ? b.omega + b.mean_anomaly() : b.mean_anomaly();
      const double want = e == 0 ? el.omega + M : M;
      CHECK(std::abs(std::remainder(got - want, 2 * pi)) < 1e-10 * (1 + std::abs(M)));
    }
  }
}

TEST_CASE("invalid elements and states throw naming the value", "[elements]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  orbital_elements<> ok{1.0, 0.1, 0.1, 0.1, 0.1, 0.1};
  CHECK_THROWS_WITH(keeler::state_from_elements(ok, -1.0), "state_from_elements: GM = -1 must be > 0");
  CHECK_THROWS_WITH(keeler::state_from_elements(ok, 0.0), Catch::Contains("GM = 0"));
  auto bad = ok;
  bad.e = -0.5;
  CHECK_THROWS_WITH(keeler::state_from_elements(bad, 1.0), "state_from_elements: e = -0.5 must be >= 0");
  bad = ok;
  bad.a = -2.0;
  CHECK_THROWS_WITH(keeler::state_from_elements(bad, 1.0),
                    "state_from_elements: a = -2 must be > 0 for an ellipse (e < 1)");
  bad = ok;
  bad.e = 1.0;
  CHECK_THROWS_WITH(keeler::state_from_elements(bad, 1.0), Catch::Contains("parabola"));
  bad = ok;
  bad.e = 2.0;
  CHECK_THROWS_WITH(keeler::state_from_elements(bad, 1.0), Catch::Contains("a = 1 must be < 0"));
  bad.a = -1.0;
  bad.f = 2.5;  // beyond acos(-1/2) = 2.094
  CHECK_THROWS_WITH(keeler::state_from_elements(bad, 1.0), Catch::Contains("asymptotes"));
  bad = ok;
  bad.inc = nan;
  CHECK_THROWS_WITH(keeler::state_from_elements(bad, 1.0), "state_from_elements: inc = nan must be finite");
  CHECK_THROWS_WITH(keeler::elements_from_state(keeler::vec3<>(1, nan, 0), keeler::vec3<>(0, 1, 0), 1.0),
                    "elements_from_state: r.y = nan must be finite");
  CHECK_THROWS_WITH(keeler::elements_from_state(keeler::vec3<>(1, 0, 0), keeler::vec3<>(2, 0, 0), 1.0),
                    Catch::Contains("radial orbits"));
}
