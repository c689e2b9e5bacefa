#include <keeler/integrate/bulirsch_stoer.hpp>

#include <keeler/forces/radiation.hpp>
#include <keeler/integrate/observer.hpp>
#include <keeler/integrate/wisdom_holman.hpp>
#include <keeler/systems/fixed_orbits.hpp>

#include "support/anchors_system.hpp"
#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

using keeler::cartesian_state;
using keeler::vec3;
using keeler_test::anchors;
constexpr double pi = std::numbers::pi;

namespace {
using fixed = keeler::fixed_orbit_planets<>;
using bs_grav = keeler::bulirsch_stoer<fixed>;
using bs_rad = keeler::bulirsch_stoer<fixed, keeler::radiation_force<>>;

bs_grav make(double gm_star, std::vector<keeler::massive_body<>> planets, double eps, unsigned threads = 1) {
  return bs_grav(fixed(gm_star, std::move(planets)), {.eps_rel = eps, .threads = threads});
}
fixed anchors_system() { return fixed(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}}); }
keeler::particle_batch<> with_beta(const keeler::particle_batch<>& b, double beta) {
  keeler::particle_batch<> out;
  for (std::size_t i = 0; i < b.size(); ++i) out.push_back(b.id(i), b.state(i), beta);
  return out;
}
}  // namespace

TEST_CASE("Bulirsch-Stoer on a Kepler orbit with e = 0.9: error follows eps", "[bulirsch_stoer]") {
  const double gm = 1.0;
  const auto s0 = keeler::state_from_elements(keeler::orbital_elements<>{1.0, 0.9, 0.3, 0.2, 0.1, 0.0}, gm);
  const double T = 10 * 2 * pi;  // 10 periods
  auto exact = s0;
  REQUIRE(keeler::kepler_drift(exact, T, gm).ok());
  std::vector<double> errs;
  for (double eps : {1e-6, 1e-8, 1e-10, 1e-12}) {
    auto bs = make(gm, {}, eps);
    keeler::particle_batch<> b;
    b.push_back(0, s0);
    const auto st = bs.integrate(b, 0, T);
    const double err = keeler_test::rel_err(b.position(0), exact.r);
    errs.push_back(err);
    INFO("Kepler e = 0.9, 10 periods, eps = " << eps << ": |dr|/r = " << err << ", accepted " << st.accepted
                                              << ", rejected " << st.rejected << ", rhs " << st.rhs);
  }
  // Global error proportional to eps (tolerance proportionality): the
  // log-log slope over six decades lies near 1.
  const double slope = std::log10(errs.front() / errs.back()) / 6;
  INFO("slope d log(err) / d log(eps) = " << slope);
  CHECK(slope > 0.7);
  CHECK(slope < 1.3);
  // The constant: a per-step error of eps |v| at periapsis (v^2 = 19 GM/a
  // there) changes a by ~40 eps per passage step, and the phase error that
  // follows grows over 10 orbits and is magnified ~(1 - e)^-1.5 at periapsis:
  // err ~ 1e6 eps (seen: 8e5-1e6).
  CHECK(errs.back() < 1e7 * 1e-12);
}

TEST_CASE("Bulirsch-Stoer on the Arenstorf orbit", "[bulirsch_stoer]") {
  // Earth-Moon restricted problem, mu = 0.012277471 (Hairer, Norsett & Wanner
  // 1993, sec. II.0): the orbit from x = 0.994, y = 0, vx = 0,
  // vy = -2.00158510637908252240537862224 (rotating barycentric frame)
  // closes after T = 17.0652165601579625588917206249. In the Earth-centred
  // inertial frame (the Moon a "planet" on a circular orbit, omega = 1) the
  // end state is the start rotated by T.
  const double mu = 0.012277471, T = 17.0652165601579625588917206249;
  const double vy = -2.00158510637908252240537862224;
  auto to_earth_inertial = [&](double x, double y, double vx, double vyr, double t) {
    // rotating -> inertial (barycentric): r' = R(t) r, v' = R(t) (v + omega x r)
    const double c = std::cos(t), s = std::sin(t);
    const double xb = x, yb = y, vxb = vx - yb, vyb = vyr + xb;
    const vec3<> rb(c * xb - s * yb, s * xb + c * yb, 0), vb(c * vxb - s * vyb, s * vxb + c * vyb, 0);
    // Earth at (-mu, 0) rotating: position -mu (c, s), velocity -mu (-s, c).
    const vec3<> re(-mu * c, -mu * s, 0), ve(mu * s, -mu * c, 0);
    return cartesian_state<>{rb - re, vb - ve};
  };
  const auto s0 = to_earth_inertial(0.994, 0, 0, vy, 0);
  const auto s1 = to_earth_inertial(0.994, 0, 0, vy, T);
  const cartesian_state<> moon{{1, 0, 0}, {0, 1, 0}};  // about G (1 - mu + mu) = 1
  std::vector<double> errs;
  for (double eps : {1e-7, 1e-9, 1e-11}) {
    auto bs = make(1 - mu, {{mu, moon}}, eps);
    keeler::particle_batch<> b;
    b.push_back(0, s0);
    const auto st = bs.integrate(b, 0, T);
    errs.push_back((b.position(0) - s1.r).norm());
    INFO("Arenstorf, eps = " << eps << ": closure error " << errs.back() << ", accepted " << st.accepted
                             << ", rejected " << st.rejected << ", rhs " << st.rhs);
  }
  CHECK(errs[1] < errs[0]);
  CHECK(errs[2] < errs[1]);
  CHECK(errs[2] < 1e-6);
}

TEST_CASE("gravity only: Bulirsch-Stoer and Wisdom-Holman at small dt agree", "[bulirsch_stoer]") {
  // ANCHORS particles with a >= 130 au (regular) over 10^4 yr: BS at
  // eps = 1e-12 against WH at dt = 2 and 1 yr. The WH error model,
  // ~2 eps_pl (n dt)^2 (1 + n t) (docs/wisdom_holman.md), gives ~4e-6 at
  // 1 yr; the difference must be below that and fall by 4 when dt halves
  // (so the difference is WH's error, not BS's).
  const auto all = anchors::particles(40, 8);
  keeler::particle_batch<> start;
  for (std::size_t i = 0; i < all.size() && start.size() < 6; ++i)
    if (keeler::elements_from_state(all.state(i), anchors::gm_star()).a >= 130)
      start.push_back(all.id(i), all.state(i));
  const auto pl = anchors::planet();
  auto bs = make(anchors::gm_star(), {{anchors::gm_planet(), pl}}, 1e-12);
  auto ref = start;
  bs.integrate(ref, 0, 1e4);
  auto wh_diff = [&](double dt) {
    keeler::wisdom_holman wh(keeler::nbody_planets<>(anchors::gm_star(), {{anchors::gm_planet(), pl}}), {.dt = dt});
    auto p = start;
    wh.integrate(p, 0, 1e4);
    double worst = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      worst = std::max(worst, keeler_test::rel_err(p.position(i), ref.position(i)));
    return worst;
  };
  const double d2 = wh_diff(2.0), d1 = wh_diff(1.0);
  INFO("BS (eps 1e-12) vs WH over 1e4 yr: |dr|/r = " << d2 << " at dt = 2 yr, " << d1 << " at 1 yr");
  CHECK(d1 < 4e-6);
  CHECK(d2 / d1 == Approx(4).epsilon(0.2));
}

TEST_CASE("Bulirsch-Stoer: thread count and particle order change nothing", "[bulirsch_stoer]") {
  const auto start = with_beta(anchors::particles(40, 9), 0.1);
  keeler::particle_batch<> reversed;
  for (std::size_t i = start.size(); i-- > 0;) reversed.push_back(start, i);
  auto run = [&](keeler::particle_batch<> b, unsigned threads) {
    keeler::bulirsch_stoer bs(anchors_system(), {.threads = threads}, keeler::radiation_force<>{},
                              keeler::hill_or_distance(1000.0));
    bs.integrate(b, 0, 2000);
    return b;
  };
  const auto a = run(start, 1), b = run(start, 3), c = run(reversed, 2);
  REQUIRE(a.size() == b.size());
  REQUIRE(a.size() == c.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a.position(i) == b.position(i));
    const std::size_t j = c.size() - 1 - i;
    CHECK(c.id(j) == a.id(i));
    CHECK(c.position(j) == a.position(i));
  }
}

TEST_CASE("Bulirsch-Stoer removes particles past r_max", "[bulirsch_stoer]") {
  keeler::bulirsch_stoer bs(fixed(anchors::gm_star(), {}), {}, keeler::radiation_force<>{},
                            keeler::hill_or_distance(1000.0));
  keeler::particle_batch<> b;
  b.push_back(5, cartesian_state<>{{130, 0, 0}, {0, std::sqrt(anchors::gm_star() / 130), 0}},
              0.7);  // unbound at beta 0.7
  bs.integrate(b, 0, 1e5);
  CHECK(b.empty());
  REQUIRE(bs.removals().size() == 1);
  CHECK(bs.removals()[0].cause == keeler::removal_cause::beyond_r_max);
  // Checked after each accepted step: recorded at the first step end past
  // r_max (steps out there are tens of au long).
  CHECK(bs.removals()[0].heliocentric.r.norm() > 1000);
  CHECK(bs.removals()[0].heliocentric.r.norm() < 1500);
  CHECK(bs.removals()[0].beta == 0.7);
}

TEST_CASE("invalid Bulirsch-Stoer input throws naming the value", "[bulirsch_stoer]") {
  CHECK_THROWS_WITH(bs_grav(fixed(1.0, {}), {.eps_rel = 0}), "bulirsch_stoer: eps_rel = 0 must be > 0");
  CHECK_THROWS_WITH(bs_grav(fixed(1.0, {}), {.max_columns = 2}), "bulirsch_stoer: max_columns = 2 must be in [3, 12]");
  auto bs = make(1.0, {}, 1e-8);
  keeler::particle_batch<> b;
  b.push_back(0, cartesian_state<>{{1, 0, 0}, {0, 1, 0}});
  b.vx()[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(bs.integrate(b, 0, 1), "bulirsch_stoer::integrate: v.x = nan must be finite (particle id 0)");
  // A grain with beta but no force that reads it.
  keeler::particle_batch<> g;
  g.push_back(3, cartesian_state<>{{1, 0, 0}, {0, 1, 0}}, 0.1);
  CHECK_THROWS_WITH(bs.integrate(g, 0, 1), Catch::Contains("particle id 3 has beta = 0.10000000000000001"));
}

TEST_CASE("radiation in the Wisdom-Holman map against Bulirsch-Stoer", "[bulirsch_stoer][wisdom_holman]") {
  // Grains with beta = 0.05 released from ANCHORS parents at a >= 135 au, the
  // radial pressure folded into the drift (GM (1 - beta)), PR drag and the
  // planet in the kick, over 10^4 yr; the reference is BS at eps = 1e-12
  // with the same forces. The WH error must be second order in dt (PR drag
  // by the midpoint kick) and of the size of the gravity-only error
  // (docs/wisdom_holman.md).
  const double beta = 0.05;
  const auto all = anchors::particles(60, 12);
  keeler::particle_batch<> start;
  for (std::size_t i = 0; i < all.size() && start.size() < 6; ++i)
    if (keeler::elements_from_state(all.state(i), anchors::gm_star()).a >= 135)
      start.push_back(all.id(i), all.state(i), beta);
  const auto pl = anchors::planet();
  bs_rad bs(fixed(anchors::gm_star(), {{anchors::gm_planet(), pl}}), {.eps_rel = 1e-12});
  auto ref = start;
  bs.integrate(ref, 0, 1e4);
  auto wh_diff = [&](double dt) {
    // The same policy; the map folds its radial part into each grain's drift.
    keeler::wisdom_holman wh(keeler::nbody_planets<>(anchors::gm_star(), {{anchors::gm_planet(), pl}}), {.dt = dt},
                             keeler::midpoint_kick<keeler::radiation_force<>>{});
    auto p = start;
    wh.integrate(p, 0, 1e4);
    double worst = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      worst = std::max(worst, keeler_test::rel_err(p.position(i), ref.position(i)));
    return worst;
  };
  const double d1 = wh_diff(1e4 / 240), d2 = wh_diff(1e4 / 480);
  INFO("WH with radiation (beta = 0.05) vs BS over 1e4 yr: |dr|/r = " << d1 << " at dt = 41.7 yr, " << d2
                                                                      << " at 20.8 yr; ratio " << d1 / d2);
  CHECK(d1 < 1e-2);
  CHECK(d1 / d2 == Approx(4).epsilon(0.3));
}

TEST_CASE("Bulirsch-Stoer lanes: a particle's result does not depend on its companions", "[bulirsch_stoer]") {
  // Particles run side by side (bulirsch_stoer::lanes to a thread), each
  // with its own step; a particle integrated alone, or as one of
  // 2 lanes + 1 (two full groups' worth and one more, lanes refilled as
  // particles finish at different times), must come out bitwise the same.
  // Also the work: each particle's own steps are counted, not its lane's,
  // so the right-hand sides of all of them together are the sum of theirs
  // alone.
  const std::size_t n = 2 * bs_rad::lanes + 1;
  const auto all = with_beta(anchors::particles(n, 21), 0.2);
  bs_rad bs(anchors_system());
  auto together = all;
  const auto st = bs.integrate(together, 0, 3000);
  INFO(n << " grains: " << st.rhs << " right-hand sides in " << st.lane_evaluations << " lane evaluations ("
         << 100.0 * double(st.rhs) / double(st.lane_evaluations) << "% of lanes busy)");
  std::uint64_t rhs_alone = 0, accepted_alone = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    keeler::particle_batch<> one;
    one.push_back(all, i);
    const auto s1 = bs.integrate(one, 0, 3000);
    rhs_alone += s1.rhs, accepted_alone += s1.accepted;
    CHECK(one.position(0) == together.position(i));
    CHECK(one.velocity(0) == together.velocity(i));
  }
  CHECK(st.rhs == rhs_alone);
  CHECK(st.accepted == accepted_alone);
}

namespace {
// Radiation that does not declare star_only: evaluated lane by lane with the
// full field at each lane's time.
struct radiation_any_field {
  static constexpr bool velocity_dependent = true;
  static constexpr bool uses_beta = true;
  keeler::radiation_force<> rad;
  void add_acceleration(const keeler::body_field<>& f, const keeler::particle_view<>& p,
                        const keeler::acceleration_view<>& a) const {
    rad.add_acceleration(f, p, a);
  }
};
}  // namespace

TEST_CASE("Bulirsch-Stoer: a policy that reads the planets takes the lane-by-lane path", "[bulirsch_stoer]") {
  STATIC_REQUIRE(keeler::star_only_v<keeler::radiation_force<>>);
  STATIC_REQUIRE_FALSE(keeler::star_only_v<radiation_any_field>);
  STATIC_REQUIRE_FALSE(keeler::star_only_v<keeler::point_mass_gravity>);
  STATIC_REQUIRE(keeler::star_only_v<keeler::force_sum<keeler::radiation_force<>>>);
  STATIC_REQUIRE_FALSE(keeler::star_only_v<keeler::force_sum<keeler::radiation_force<>, radiation_any_field>>);
  // The same force through both paths: the same orbits to round-off (the
  // one-particle call may fuse multiply-adds differently from the vector
  // call, and the step sequence then follows the error estimate's last bits).
  const auto sys = anchors_system();
  bs_rad fast(sys, {.eps_rel = 1e-12});
  keeler::bulirsch_stoer general(sys, {.eps_rel = 1e-12}, radiation_any_field{});
  const cartesian_state<> s{{128, 3, 1}, {0.1, 0.8, 0.01}};
  CHECK(keeler_test::rel_err(fast.acceleration(17.0, s, 0.1), general.acceleration(17.0, s, 0.1)) < 1e-15);
  auto a = with_beta(anchors::particles(9, 3), 0.1), b = a;
  fast.integrate(a, 0, 2000);
  general.integrate(b, 0, 2000);
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(keeler_test::rel_err(a.position(i), b.position(i)) < 1e-10);
}

TEST_CASE("Bulirsch-Stoer backward in time returns to the start; t1 = t0 changes nothing", "[bulirsch_stoer]") {
  // Gravity only (time-reversible): 2000 yr forward then back at eps = 1e-12
  // returns each particle to its start to the global error of one leg
  // (~1e-8 relative after ~2 orbits at this eps, docs/bulirsch_stoer.md).
  const auto start = anchors::particles(11, 5);
  auto bs = make(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}}, 1e-12);
  auto b = start;
  bs.integrate(b, 0, 2000);
  bs.integrate(b, 2000, 0);
  double worst = 0;
  for (std::size_t i = 0; i < b.size(); ++i)
    worst = std::max(worst, keeler_test::rel_err(b.position(i), start.position(i)));
  INFO("BS forward and back over 2000 yr at eps 1e-12: worst |dr|/r = " << worst);
  CHECK(worst < 1e-8);
  auto c = start;
  const auto st = bs.integrate(c, 5, 5);
  for (std::size_t i = 0; i < c.size(); ++i) CHECK(c.position(i) == start.position(i));
  CHECK(st.rejected == 0);
}

TEST_CASE("Bulirsch-Stoer observer: exact times, in order, accurate, and the run unchanged",
          "[bulirsch_stoer][observer]") {
  // Requested times between and at the particles' step ends, unsorted. A
  // time inside a lane's step is reached by a copy of its state; the
  // particles' own steps, results and step counts are those without the
  // observer, and each observed state is what a run ending there gives to
  // within the integration's own error (eps = 1e-12: ~1e-9 over 10^3 yr).
  const auto start = with_beta(anchors::particles(13, 4), 0.1);
  const std::vector<double> ask = {800.0, 0.0, 123.456, 2000.0, 1e6};
  std::vector<double> seen;
  std::vector<keeler::particle_batch<>> snaps;
  bs_rad bs(anchors_system(), {.eps_rel = 1e-12, .threads = 2});
  auto a = start, b = start;
  const auto sa = bs.integrate(a, 0, 2000, keeler::observe_at(ask, [&](double t, const keeler::particle_batch<>& p) {
                                 seen.push_back(t);
                                 snaps.push_back(p);
                               }));
  const auto sb = bs.integrate(b, 0, 2000);
  CHECK(seen == std::vector<double>{0.0, 123.456, 800.0, 2000.0});
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a.position(i) == b.position(i));
    CHECK(a.velocity(i) == b.velocity(i));
  }
  CHECK(sa.accepted == sb.accepted);
  CHECK(sa.rhs == sb.rhs);
  CHECK(sa.observation_steps > 0);
  REQUIRE(snaps.size() == 4);
  CHECK(snaps[0].position(3) == start.position(3));
  CHECK(snaps[3].position(3) == b.position(3));
  CHECK(snaps[1].beta()[2] == 0.1);
  for (const std::size_t k : {std::size_t(1), std::size_t(2)}) {
    auto c = start;
    bs.integrate(c, 0, seen[k]);
    double worst = 0;
    for (std::size_t i = 0; i < c.size(); ++i)
      worst = std::max(worst, keeler_test::rel_err(snaps[k].position(i), c.position(i)));
    INFO("BS observation at t = " << seen[k] << " vs a run ending there: " << worst);
    CHECK(worst < 1e-8);
  }
}

TEST_CASE("Bulirsch-Stoer: grains of many beta in one batch come out as in one-beta runs", "[bulirsch_stoer]") {
  // A size distribution is one run: 30 grains, beta from 0 to 0.4 by
  // particle; each must come out bitwise as in a run of its beta alone.
  const auto parents = anchors::particles(30, 31);
  keeler::particle_batch<> mixed;
  for (std::size_t i = 0; i < parents.size(); ++i)
    mixed.push_back(parents.id(i), parents.state(i), 0.4 * double(i % 5) / 4);
  keeler::bulirsch_stoer bs(anchors_system(), {.threads = 2}, keeler::radiation_force<>{},
                            keeler::hill_or_distance(1e4));
  auto m = mixed;
  bs.integrate(m, 0, 5000);
  const std::size_t removed_mixed = bs.removals().size();
  std::map<std::int64_t, std::size_t> where;
  for (std::size_t i = 0; i < m.size(); ++i) where[m.id(i)] = i;
  std::size_t survivors = 0;
  for (int k = 0; k < 5; ++k) {
    const double beta = 0.4 * double(k) / 4;
    keeler::particle_batch<> one;
    for (std::size_t i = 0; i < mixed.size(); ++i)
      if (mixed.beta()[i] == beta) one.push_back(mixed, i);
    bs.integrate(one, 0, 5000);
    survivors += one.size();
    for (std::size_t k = 0; k < one.size(); ++k) {
      REQUIRE(where.count(one.id(k)) == 1);
      const std::size_t i = where.at(one.id(k));
      CHECK(one.position(k) == m.position(i));
      CHECK(one.velocity(k) == m.velocity(i));
    }
  }
  CHECK(survivors == m.size());
  CHECK(bs.removals().size() == 2 * removed_mixed);  // the same removals again, one beta at a time
}
