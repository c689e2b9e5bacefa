#include <keeler/systems/planet_ephemeris.hpp>

#include <keeler/integrate/bulirsch_stoer.hpp>
#include <keeler/integrate/wisdom_holman.hpp>
#include <keeler/systems/fixed_orbits.hpp>

#include "support/anchors_system.hpp"
#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <boost/numeric/odeint/stepper/runge_kutta_fehlberg78.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

using keeler::vec3;
using keeler_test::anchors;
using keeler_test::rel_err;

namespace {
const double G = keeler::constants::G;
// Jupiter and Saturn about the Sun, heliocentric, their masses from the IAU
// 2015 nominal values (M_J) and Saturn's GM ratio 3497.898, Murray & Dermott
// (1999)-like elements: a = 5.2026, 9.5549 au; e = 0.0485, 0.0555.
keeler::nbody_planets<> jupiter_saturn() {
  const double gj = G * keeler::constants::jupiter_mass, gs = G / 3497.898;
  return keeler::nbody_planets<>(
      G,
      {{gj, keeler::state_from_elements(keeler::orbital_elements<>{5.2026, 0.0485, 0.0228, 1.75, 4.78, 0.3}, G + gj)},
       {gs, keeler::state_from_elements(keeler::orbital_elements<>{9.5549, 0.0555, 0.0434, 1.98, 5.92, 2.1}, G + gs)}});
}
// The bodies of an ephemeris at t, as nbody_planets (for E and L).
keeler::nbody_planets<> at(const keeler::planet_ephemeris<>& e, double t) {
  keeler::body_field_storage<> f;
  e.field_at(t, f);
  std::vector<keeler::massive_body<>> p;
  for (std::size_t j = 1; j < f.gm.size(); ++j) p.push_back({f.gm[j], {f.position[j], f.velocity[j]}});
  return keeler::nbody_planets<>(f.gm[0], p, t);
}
}  // namespace

TEST_CASE("ephemeris of one planet: its exact Kepler orbit, as the integration finds it", "[planet_ephemeris]") {
  // A lone planet is the two-body problem, which the ephemeris solves
  // exactly (its fixed Kepler orbit about G (M + m)). The independent check:
  // the same planet integrated as an N-body problem (Runge-Kutta-Fehlberg
  // 7(8), with a second body of negligible mass 10^4 au away to make it
  // integrate) follows it to round-off over 14 orbits, forward and backward
  // of the epoch. Round-off: each of the N ~ 7000 steps changes the energy by
  // ~eps, a random walk that becomes a phase error ~ (3/2) eps sqrt(N) n t ~
  // 1e-12 after n t = 63 rad.
  const keeler::nbody_planets<> one(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}}, 0.0);
  const keeler::planet_ephemeris<> eph(one, -3000.0, 7500.0);
  const auto far =
      keeler::state_from_elements(keeler::orbital_elements<>{1e4, 0.0, 0.0, 0.0, 0.0, 0.0}, anchors::gm_star());
  const keeler::planet_ephemeris<> integrated(
      keeler::nbody_planets<>(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}, {1e-30, far}}, 0.0),
      -3000.0, 7500.0);
  REQUIRE(eph.exact_two_body());
  REQUIRE_FALSE(integrated.exact_two_body());
  keeler::body_field_storage<> a, b;
  double worst = 0;
  for (double t = -3000; t <= 7500; t += 13.7) {
    eph.field_at(t, a), integrated.field_at(t, b);
    worst = std::max({worst, rel_err(a.position[1], b.position[1]), rel_err(a.velocity[1], b.velocity[1])});
  }
  INFO("one planet, 14 orbits: exact orbit vs integration " << worst << "; table errors " << eph.table_error() << ", "
                                                            << integrated.table_error());
  CHECK(worst < 5e-12);
  CHECK(eph.table_error() <= 1e-14);
  CHECK(eph.covers(-1e9, 1e9));  // the exact orbit is known at every time
}

TEST_CASE("Jupiter-Saturn ephemeris: table, integration, energy and angular momentum", "[planet_ephemeris]") {
  const auto js = jupiter_saturn();
  const double span = 2000;  // yr: ~170 Jupiter orbits, two great-inequality periods
  const keeler::planet_ephemeris<> eph(js, 0.0, span);
  // 1. The table against the integration it was made from, between its
  // nodes (checked while building): <= 1e-13 asked, relative to |r|, |v|.
  INFO("Jupiter-Saturn over " << span << " yr: " << eph.pieces() << " pieces of " << eph.piece_length() << " yr, "
                              << eph.bytes() / 1e6 << " MB, table error " << eph.table_error()
                              << ", step <= " << eph.max_step() << " yr");
  CHECK(eph.table_error() <= 1e-13);
  // 2. Against an independent integration to times between the nodes: the
  // same method at half the step (truncation 2^8 smaller), its own steps,
  // from the epoch. Both are at round-off: they differ by their accumulated
  // round-off, an energy random walk of ~eps per step that turns into a
  // phase drift, ~ eps n_J t sqrt(N) for N steps (measured: the difference
  // does not shrink with the step, it grows with N; 1e-11 to 5e-10 at
  // 2000 yr for 1/1 to 1/16 of the step). The bound is 10 times that.
  std::vector<vec3<>> r, v;
  std::vector<double> m;
  js.barycentric(r, v, m);
  std::vector<double> y(18);
  for (std::size_t i = 0; i < 3; ++i)
    for (int q = 0; q < 3; ++q) y[3 * i + q] = r[i][q], y[9 + 3 * i + q] = v[i][q];
  auto f = [&](const std::vector<double>& s, std::vector<double>& d, double) {
    for (int q = 0; q < 9; ++q) d[q] = s[9 + q], d[9 + q] = 0;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) {
        if (i == k) continue;
        const vec3<> dr(s[3 * k] - s[3 * i], s[3 * k + 1] - s[3 * i + 1], s[3 * k + 2] - s[3 * i + 2]);
        const vec3<> a = m[std::size_t(k)] / std::pow(dr.norm(), 3) * dr;
        for (int q = 0; q < 3; ++q) d[9 + 3 * i + q] += a[q];
      }
  };
  boost::numeric::odeint::runge_kutta_fehlberg78<std::vector<double>> rk;
  double t = 0;
  const double h = eph.max_step() / 2, n_j = 2 * std::numbers::pi / 11.86;
  keeler::body_field_storage<> fld;
  for (const double target : {1.2345, 101.7, 503.3, 1234.56, 1999.9}) {
    const auto n = std::size_t(std::ceil((target - t) / h));
    const double hh = (target - t) / double(n);
    for (std::size_t s = 0; s < n; ++s) rk.do_step(f, y, 0.0, hh);
    t = target;
    eph.field_at(t, fld);
    double worst = 0;
    for (std::size_t j = 1; j < 3; ++j) {
      const vec3<> rj(y[3 * j] - y[0], y[3 * j + 1] - y[1], y[3 * j + 2] - y[2]);
      worst = std::max(worst, rel_err(fld.position[j], rj));
    }
    const double envelope = keeler_test::eps<double> * n_j * t * std::sqrt(t / h);
    INFO("t = " << t << " yr: table vs an independent integration at half the step " << worst << " (round-off envelope "
                << envelope << ")");
    CHECK(worst < std::max(10 * envelope, 1e-14));
  }
  // 3. Conservation: E and L of the tabulated bodies over the span.
  const double e0 = js.energy();
  const vec3<> l0 = js.angular_momentum();
  double de = 0, dl = 0;
  for (double s = 0; s <= span; s += 7.3) {
    const auto b = at(eph, s);
    de = std::max(de, std::abs(b.energy() / e0 - 1));
    dl = std::max(dl, rel_err(b.angular_momentum(), l0));
  }
  INFO("energy " << de << ", angular momentum " << dl << " (largest relative change over the span)");
  CHECK(de < 1e-12);
  CHECK(dl < 1e-12);
  // 4. The interaction is there: Saturn moves Jupiter away from its
  // two-body ellipse (the great inequality: ~0.3 degrees in longitude).
  const keeler::fixed_orbit_planets<> kepler(js.gm_star(), js.bodies());
  keeler::body_field_storage<> k;
  kepler.field_at(1000.0, k);
  eph.field_at(1000.0, fld);
  const double off = rel_err(fld.position[1], k.position[1]);
  INFO("Jupiter after 1000 yr: interacting vs two-body " << off);
  CHECK(off > 1e-4);
}

TEST_CASE("an ephemeris extended in parts is the ephemeris built at once", "[planet_ephemeris]") {
  const auto js = jupiter_saturn();
  keeler::planet_ephemeris<> parts(js, 0.0, 100.0);
  parts.extend(0.0, 300.0);
  parts.extend(-200.0, 300.0);
  const keeler::planet_ephemeris<> once(js, -200.0, 300.0);
  REQUIRE(parts.pieces() == once.pieces());
  keeler::body_field_storage<> a, b;
  for (double t = -200; t <= 300; t += 0.77) {
    parts.field_at(t, a), once.field_at(t, b);
    CHECK(a.position[2] == b.position[2]);
    CHECK(a.velocity[1] == b.velocity[1]);
  }
  CHECK_THROWS_WITH(keeler::planet_ephemeris<>(js, 10.0, 0.0), "planet_ephemeris: t_end = 0 must be >= t_begin");
}

TEST_CASE("dust around interacting planets: Bulirsch-Stoer on the ephemeris agrees with Wisdom-Holman",
          "[planet_ephemeris][bulirsch_stoer][wisdom_holman]") {
  // Kuiper-belt particles at 30-45 au around the Sun with Jupiter and Saturn
  // (real masses and orbits), over 5000 yr. Bulirsch-Stoer (eps 1e-12) on
  // the planets integrated together (nbody_planets -> planet_ephemeris), the
  // Wisdom-Holman map integrating them in its own map at dt = P_J/20 and
  // P_J/40: the difference must fall as dt^2 (it is the map's error). The
  // same run with the planets on fixed Kepler ellipses must differ by far
  // more: the particles feel the planets' mutual perturbation.
  const auto js = jupiter_saturn();
  keeler::particle_batch<> kb;
  for (int k = 0; k < 6; ++k)
    kb.push_back(k, keeler::state_from_elements(
                        keeler::orbital_elements<>{30 + 3.0 * k, 0.05, 0.01 * k, 0.3 * k, 1.1 * k, 0.7 * k}, G));
  const double t_end = 5000;
  auto diff = [](const keeler::particle_batch<>& a, const keeler::particle_batch<>& b) {
    double w = 0;
    for (std::size_t i = 0; i < a.size(); ++i) w = std::max(w, rel_err(a.position(i), b.position(i)));
    return w;
  };
  keeler::bulirsch_stoer bs(js, {.eps_rel = 1e-12});
  auto ref = kb;
  bs.integrate(ref, 0.0, t_end);
  REQUIRE(bs.ephemeris().has_value());
  CHECK(bs.ephemeris()->table_error() <= 1e-13);
  keeler::bulirsch_stoer fixed(keeler::fixed_orbit_planets<>(js.gm_star(), js.bodies()), {.eps_rel = 1e-12});
  auto kep = kb;
  fixed.integrate(kep, 0.0, t_end);
  const double p_j = 2 * std::numbers::pi * std::sqrt(std::pow(5.2026, 3) / G);
  auto wh_diff = [&](double dt) {
    keeler::wisdom_holman wh(js, {.dt = dt});
    auto w = kb;
    wh.integrate(w, 0.0, t_end);
    return diff(w, ref);
  };
  const double d20 = wh_diff(p_j / 20), d40 = wh_diff(p_j / 40), dk = diff(kep, ref);
  INFO("30-45 au, 5000 yr: WH vs BS on the ephemeris " << d20 << " at P_J/20, " << d40 << " at P_J/40 (ratio "
                                                       << d20 / d40 << "); fixed Kepler orbits vs the ephemeris "
                                                       << dk);
  CHECK(d20 / d40 == Approx(4).epsilon(0.1));
  CHECK(dk > 10 * d40);
}

namespace {
// planet_positions (the lanes' form: eight times in one vector loop, then
// the rest one by one) against field_at (one time), bitwise, at the times
// given: the same piece, the same u, the same Horner sum.
template <class System>
void check_lanes_against_field(const System& sys, const std::vector<double>& times) {
  keeler::body_field_storage<> f;
  std::vector<double> x(times.size()), y(times.size()), z(times.size()), r3(times.size());
  for (std::size_t j = 0; j < sys.planets(); ++j) {
    sys.planet_positions(j, times.size(), times.data(), x.data(), y.data(), z.data(), r3.data());
    int differ = 0;
    for (std::size_t l = 0; l < times.size(); ++l) {
      sys.field_at(times[l], f);
      differ += x[l] != f.position[j + 1].x() || y[l] != f.position[j + 1].y() || z[l] != f.position[j + 1].z();
    }
    INFO("planet " << j << ": " << differ << " of " << times.size() << " times differ");
    CHECK(differ == 0);
  }
}
}  // namespace

TEST_CASE("the lanes' planet positions are the field's, bitwise, at any time", "[planet_ephemeris][fixed_orbits]") {
  std::mt19937_64 rng(17);
  SECTION("fixed orbits: before and after t0, far out, and at whole turns") {
    const double gm_star = anchors::gm_star();
    keeler::fixed_orbit_planets<> sys(
        gm_star, {{anchors::gm_planet(), anchors::planet()},
                  {0.5 * anchors::gm_planet(),
                   keeler::state_from_elements(keeler::orbital_elements<>{70.0, 0.6, 0.01, 1.0, 2.0, 0.5}, gm_star)}});
    std::uniform_real_distribution<double> near(-3000.0, 3000.0), far(-1e8, 1e8);
    std::vector<double> t = {0.0, -0.0, 1e-300, -1e-300};
    const double period = 2 * std::numbers::pi * std::sqrt(109.0 * 109.0 * 109.0 / gm_star);
    for (int k = -5; k <= 5; ++k) t.push_back(k * period);  // whole turns of the first planet, near a piece boundary
    for (int k = 0; k < 400; ++k) t.push_back(near(rng));
    for (int k = 0; k < 101; ++k) t.push_back(far(rng));  // 516 times: 64 groups of eight and 4 alone
    check_lanes_against_field(sys, t);
  }
  SECTION("an ephemeris: inside, on the pieces' boundaries, and clamped outside") {
    const keeler::planet_ephemeris<> eph(jupiter_saturn(), -20.0, 60.0);
    const double t0 = eph.t_begin(), L = eph.piece_length();
    std::uniform_real_distribution<double> inside(t0, eph.t_end());
    std::vector<double> t;
    for (std::size_t k = 0; k <= eph.pieces(); k += 7) t.push_back(t0 + double(k) * L);  // boundaries
    for (int k = 0; k < 300; ++k) t.push_back(inside(rng));
    for (double out : {t0 - 5.0, t0 - 1e6, eph.t_end() + 3.0, eph.t_end() + 1e9}) t.push_back(out);
    check_lanes_against_field(eph, t);
  }
}
