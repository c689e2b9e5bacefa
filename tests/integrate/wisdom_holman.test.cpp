#include <keeler/integrate/wisdom_holman.hpp>

#include <keeler/forces/radiation.hpp>
#include <keeler/integrate/observer.hpp>
#include <keeler/systems/fixed_orbits.hpp>

#include "support/anchors_system.hpp"
#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <vector>

using keeler::cartesian_state;
using keeler::massive_body;
using keeler::orbital_elements;
using keeler::particle_batch;
using keeler::vec3;
using keeler_test::anchors;
using keeler_test::eps;
using keeler_test::rel_err;

namespace {
constexpr double pi = std::numbers::pi;
const double G = keeler::constants::G;

using wh_plain = keeler::wisdom_holman<keeler::nbody_planets<>>;

keeler::nbody_planets<> planets(double gm_star, std::vector<massive_body<>> p, double epoch = 0) {
  return keeler::nbody_planets<>(gm_star, std::move(p), epoch);
}

// Jupiter and Saturn about the Sun (heliocentric), Murray & Dermott-like
// elements: a = 5.2026, 9.5549 au; e = 0.0485, 0.0555; small inclinations.
std::vector<massive_body<>> jupiter_saturn() {
  const double gm_sun = G, gm_j = G / 1047.3486, gm_s = G / 3497.898;
  return {
      {gm_j, keeler::state_from_elements(orbital_elements<>{5.2026, 0.0485, 0.0228, 1.75, 4.78, 0.3}, gm_sun + gm_j)},
      {gm_s, keeler::state_from_elements(orbital_elements<>{9.5549, 0.0555, 0.0434, 1.98, 5.92, 2.1}, gm_sun + gm_s)}};
}

// The planets' energy, synchronized, every `every` steps (one integrate()
// call per sample; each call ends synchronized).
double max_energy_error(double dt, double t_end, std::uint64_t every = 10) {
  wh_plain wh(planets(G, jupiter_saturn()), {.dt = dt});
  const double e0 = wh.system().energy();
  double worst = 0;
  particle_batch<> none;
  const auto n = std::uint64_t(t_end / dt);
  for (std::uint64_t k = 0; k < n; k += every) {
    wh.integrate(none, double(k) * dt, double(k + every) * dt);
    worst = std::max(worst, std::abs(wh.system().energy() / e0 - 1));
  }
  return worst;
}

// ANCHORS particles with a >= 130 au: their orbits stay > 3 Hill radii from
// the 1 M_J planet over 10^4-10^5 yr, so their motion is regular and
// comparisons between integrations are not swamped by chaos.
particle_batch<> regular_particles(std::size_t n, std::uint64_t seed) {
  const auto all = anchors::particles(4 * n, seed);
  particle_batch<> out;
  for (std::size_t i = 0; i < all.size() && out.size() < n; ++i)
    if (keeler::elements_from_state(all.state(i), anchors::gm_star()).a >= 130) out.push_back(all.id(i), all.state(i));
  return out;
}

std::map<std::int64_t, cartesian_state<>> by_id(const particle_batch<>& b) {
  std::map<std::int64_t, cartesian_state<>> m;
  for (std::size_t i = 0; i < b.size(); ++i) m[b.id(i)] = b.state(i);
  return m;
}
}  // namespace

TEST_CASE("planet masses 0: test particles follow the exact Kepler solution", "[wisdom_holman]") {
  const auto start = anchors::particles(200, 1);
  const double dt = anchors::dt();
  wh_plain wh(planets(anchors::gm_star(), {{0.0, anchors::planet()}}), {.dt = dt});
  auto end = start;
  wh.integrate(end, 0, 1000 * dt);
  REQUIRE(end.size() == start.size());
  double worst = 0;
  for (std::size_t i = 0; i < start.size(); ++i) {
    auto s = start.state(i);
    REQUIRE(keeler::kepler_drift(s, 1000 * dt, anchors::gm_star()).ok());
    worst = std::max(worst, rel_err(end.position(i), s.r));
  }
  // Each drift is exact to ~1.5 eps (docs/kepler.md), but the round-off of
  // each step perturbs the energy, i.e. the mean motion, and those random
  // kicks of n add up to a phase error growing as N^(3/2) eps: ~3e4 eps for
  // N = 1000. (Compensated summation would lower it; not needed here.)
  INFO("massless planet: worst |dr|/r after 1000 steps vs one exact drift " << worst / eps<double> << " eps");
  CHECK(worst < std::pow(1000.0, 1.5) * eps<double>);
}

TEST_CASE("Jupiter-Saturn: energy error bounded, no secular drift, order 2", "[wisdom_holman]") {
  const double p_jup = 2 * pi * std::sqrt(std::pow(5.2026, 3) / G);
  SECTION("10^5 Jupiter orbits at dt = P_J / 20") {
    const double dt = p_jup / 20.3;
    wh_plain wh(planets(G, jupiter_saturn()), {.dt = dt});
    const double e0 = wh.system().energy();
    const std::uint64_t n = std::uint64_t(1e5 * 20.3);
    const std::uint64_t chunk = n / 100;
    std::vector<double> mean_err;
    double worst = 0;
    particle_batch<> none;
    std::uint64_t done = 0;
    for (int c = 0; c < 100; ++c) {
      double sum = 0;
      for (int k = 0; k < 50; ++k) {
        wh.integrate(none, double(done) * dt, double(done + chunk / 50) * dt);
        done += chunk / 50;
        const double err = wh.system().energy() / e0 - 1;
        sum += err;
        worst = std::max(worst, std::abs(err));
      }
      mean_err.push_back(sum / 50);
    }
    const double first = (mean_err[0] + mean_err[1] + mean_err[2]) / 3;
    const double last = (mean_err[97] + mean_err[98] + mean_err[99]) / 3;
    INFO("Jupiter-Saturn, dt = P_J/20.3, 1e5 orbits: max |dE/E| = " << worst << ", mean error first 3% " << first
                                                                    << ", last 3% " << last);
    // The WH error is the oscillation of a modified Hamiltonian: bounded
    // (< 1e-4 at this step) and without trend (means agree to 10% of the max).
    CHECK(worst < 1e-4);
    CHECK(std::abs(last - first) < 0.1 * worst);
  }
  SECTION("energy error scales as dt^2") {
    const double t_end = 200 * p_jup;
    const double e1 = max_energy_error(p_jup / 20.3, t_end);
    const double e2 = max_energy_error(p_jup / 40.6, t_end);
    const double e3 = max_energy_error(p_jup / 81.2, t_end);
    const double order12 = std::log2(e1 / e2), order23 = std::log2(e2 / e3);
    INFO("max |dE/E|: " << e1 << ", " << e2 << ", " << e3 << "; order " << order12 << ", " << order23);
    CHECK(std::abs(order12 - 2) < 0.1);
    CHECK(std::abs(order23 - 2) < 0.1);
  }
}

TEST_CASE("forward N steps then backward N steps returns to the start", "[wisdom_holman]") {
  // KDK is time-symmetric: stepping back with -dt from the synchronized end
  // state retraces the steps, up to round-off. The round-off floor is what
  // the same test gives with a massless planet (pure Kepler drifts).
  const auto start = regular_particles(100, 2);
  const double dt = anchors::dt();
  auto there_and_back = [&](double planet_mass_factor) {
    const double gm_p = anchors::gm_planet() * planet_mass_factor;
    wh_plain fwd(planets(anchors::gm_star(), {{gm_p, anchors::planet()}}), {.dt = dt});
    auto b = start;
    fwd.integrate(b, 0, 2000 * dt);
    wh_plain back(fwd.system(), {.dt = dt});  // the planets where the forward run left them
    back.integrate(b, 2000 * dt, 0);
    const auto& end = b;
    std::vector<double> err;
    for (std::size_t i = 0; i < start.size(); ++i) err.push_back(rel_err(end.position(i), start.position(i)));
    std::sort(err.begin(), err.end());
    const double planet_err = rel_err(back.system().planet(0).heliocentric.r, anchors::planet().r);
    return std::tuple{err[err.size() / 2], err[err.size() * 9 / 10], err.back(), planet_err};
  };
  const auto [med0, p90_0, max0, pl0] = there_and_back(0.0);
  const auto [med1, p90_1, max1, pl1] = there_and_back(1.0);
  INFO("2000 steps forward and back, |dr|/r: massless planet median "
       << med0 << ", 90% " << p90_0 << ", max " << max0 << "; 1 M_J planet median " << med1 << ", 90% " << p90_1
       << ", max " << max1 << "; planet " << pl1);
  CHECK(med1 < 3 * med0);
  CHECK(p90_1 < 3 * p90_0);
  CHECK(max0 < 1e-10);
  // The most sensitive particle sits near a mean-motion resonance, where
  // round-off grows faster than linearly: a looser bound for the maximum.
  CHECK(max1 < 1e-8);
  CHECK(pl1 < 1e-10);
}

TEST_CASE("circular restricted three-body problem: Jacobi constant", "[wisdom_holman]") {
  // Star 1 Msun, planet mu = 1e-3 on a circular orbit at 1 au; a particle at
  // a = 1.6 au, e = 0.05. Jacobi constant C = 2 (E - n Lz) in the barycentric
  // inertial frame (Murray & Dermott 1999, eq. 3.18 and sec. 3.3).
  const double mu = 1e-3, gm_s = G * (1 - mu), gm_p = G * mu;
  const double n = std::sqrt(G / 1.0);
  const cartesian_state<> planet{{1, 0, 0}, {0, std::sqrt(gm_s + gm_p), 0}};
  particle_batch<> tp;
  tp.push_back(1, keeler::state_from_elements(orbital_elements<>{1.6, 0.05, 0.0, 0.0, 0.0, 1.0}, gm_s));
  const double period = 2 * pi / n, dt = period / 100;
  wh_plain wh(planets(gm_s, {{gm_p, planet}}), {.dt = dt});
  auto jacobi = [&] {
    const auto& p = tp;
    const auto pl = wh.system().planet(0).heliocentric;
    // Barycentric: star at -mu r_p, planet at (1 - mu) r_p.
    const vec3<> rs = -mu * pl.r, vs = -mu * pl.v;
    const vec3<> r = p.position(0) + rs, v = p.velocity(0) + vs;
    const double e = 0.5 * v.squaredNorm() - gm_s / (r - rs).norm() - gm_p / (r - rs - pl.r).norm();
    const double lz = r.x() * v.y() - r.y() * v.x();
    return 2 * (e - n * lz);
  };
  const double c0 = jacobi();
  double worst = 0;
  for (int k = 0; k < 1000; ++k) {
    wh.integrate(tp, k * 1000 * dt, (k + 1) * 1000 * dt);  // 10 orbits
    worst = std::max(worst, std::abs(jacobi() / c0 - 1));
  }
  REQUIRE(tp.size() == 1);
  INFO("CR3BP, 1e4 planet orbits at dt = P/100: max |dC/C| = " << worst);
  CHECK(worst < 1e-6);
}

TEST_CASE("thread count, chunk size and particle order change nothing", "[wisdom_holman]") {
  auto start = anchors::particles(3000, 3);
  // Add particles that will be removed: one near the planet, one escaping.
  const auto pl = anchors::planet();
  start.push_back(9001, pl.r + vec3<>(0.3, 0, 0), pl.v);
  start.push_back(9002, vec3<>(990, 0, 0), vec3<>(2.0, 0.1, 0));
  particle_batch<> reversed;
  for (std::size_t i = start.size(); i-- > 0;) reversed.push_back(start.id(i), start.state(i));
  // chunk: particles per piece of the threads' work. 3002 particles in one
  // chunk, in 82 of 37 (threads taking the next free one; each chunk's
  // drift ends in a padded tail block), in 3002 of one, and in one per
  // thread (chunk_particles at its largest).
  auto run = [&](particle_batch<> p, unsigned threads, std::size_t chunk) {
    keeler::wisdom_holman wh(planets(anchors::gm_star(), {{anchors::gm_planet(), pl}}),
                             {.dt = anchors::dt(), .threads = threads, .segment_steps = 100, .chunk_particles = chunk},
                             keeler::no_force{}, keeler::hill_or_distance(1000.0));
    wh.integrate(p, 0, 300 * anchors::dt());
    return std::pair{p, wh.removals()};
  };
  const auto [p1, r1] = run(start, 1, 4096);
  std::vector<std::pair<particle_batch<>, std::vector<keeler::removal_record<>>>> others;
  others.push_back(run(start, 2, 1024));
  others.push_back(run(reversed, 3, 1024));
  others.push_back(run(start, 2, 37));
  others.push_back(run(reversed, 1, 1));
  others.push_back(run(start, 2, std::size_t(-1)));  // one chunk per thread
  REQUIRE(r1.size() >= 2);
  REQUIRE(p1.size() + r1.size() == start.size());
  const auto m1 = by_id(p1);
  for (const auto& [p, r] : others) {
    const auto m = by_id(p);
    REQUIRE(m1.size() == m.size());
    std::size_t differ = 0;
    for (const auto& [id, s] : m1) differ += m.at(id).r != s.r || m.at(id).v != s.v;
    CHECK(differ == 0);
    REQUIRE(r1.size() == r.size());
    for (std::size_t k = 0; k < r1.size(); ++k) {
      CHECK(r1[k].id == r[k].id);
      CHECK(r1[k].t == r[k].t);
      CHECK(r1[k].heliocentric.r == r[k].heliocentric.r);
      CHECK(r1[k].heliocentric.v == r[k].heliocentric.v);
    }
  }
  // Survivors keep the input order.
  for (std::size_t i = 1; i < p1.size(); ++i) CHECK(p1.id(i - 1) < p1.id(i));
  const auto& p4 = others[2].first;
  for (std::size_t i = 1; i < p4.size(); ++i) CHECK(p4.id(i - 1) < p4.id(i));
}

TEST_CASE("unbound particles drift in vector lanes; threads and order still change nothing", "[wisdom_holman]") {
  // Without removal, every third particle made hyperbolic (its velocity
  // times 1.6): they recede through 300 steps in the universal-variable
  // lanes, in blocks where they are a third, beside the bound ones.
  const auto bound = anchors::particles(1200, 7);
  particle_batch<> start;
  for (std::size_t i = 0; i < bound.size(); ++i)
    start.push_back(bound.id(i), bound.position(i), (i % 3 == 0 ? 1.6 : 1.0) * bound.velocity(i));
  particle_batch<> reversed;
  for (std::size_t i = start.size(); i-- > 0;) reversed.push_back(start.id(i), start.state(i));
  const auto pl = anchors::planet();
  auto run = [&](particle_batch<> p, unsigned threads, std::size_t chunk) {
    keeler::wisdom_holman wh(planets(anchors::gm_star(), {{anchors::gm_planet(), pl}}),
                             {.dt = anchors::dt(), .threads = threads, .chunk_particles = chunk});
    const auto stats = wh.integrate(p, 0, 300 * anchors::dt());
    return std::pair{p, stats};
  };
  const auto [p1, s1] = run(start, 1, 4096);
  // Every unbound particle, every step, in universal variables; hardly any
  // on the scalar solver.
  CHECK(s1.universal_drifts >= 400 * 300);
  CHECK(s1.scalar_drifts * 1000 < s1.universal_drifts);
  const auto m1 = by_id(p1);
  for (const auto& other : {run(reversed, 3, 37).first, run(start, 2, 256).first}) {
    const auto m = by_id(other);
    REQUIRE(m.size() == m1.size());
    std::size_t differ = 0;
    for (const auto& [id, s] : m1) differ += m.at(id).r != s.r || m.at(id).v != s.v;
    CHECK(differ == 0);
  }
}

TEST_CASE("removal inside the Hill sphere and beyond r_max, with cause and time", "[wisdom_holman]") {
  const auto pl = anchors::planet();
  const double gm_p = anchors::gm_planet(), gm_s = anchors::gm_star();
  const double r_hill = 109.0 * std::cbrt(gm_p / (3 * gm_s));  // a (m / 3 M*)^(1/3) = 5.7 au
  particle_batch<> tp;
  // 1: inside the Hill sphere from the start (0.5 R_H from the planet, moving with it).
  tp.push_back(1, pl.r + vec3<>(0, 0.5 * r_hill, 0), pl.v);
  // 2: on an outbound hyperbola from 900 au, crossing r_max = 1000 au.
  const vec3<> r2(0, -900, 0), v2(0, -3.0, 0);
  tp.push_back(2, r2, v2);
  // 3: a quiet belt particle that must survive.
  tp.push_back(3, keeler::state_from_elements(orbital_elements<>{130, 0.1, 0.01, 0, 0, 2.0}, gm_s));
  const double dt = anchors::dt();
  keeler::wisdom_holman wh(planets(gm_s, {{gm_p, pl}}), {.dt = dt}, keeler::no_force{},
                           keeler::hill_or_distance(1000.0));
  wh.integrate(tp, 0, 200 * dt);
  const auto& rem = wh.removals();
  REQUIRE(rem.size() == 2);
  CHECK(rem[0].id == 1);
  CHECK(rem[0].cause == keeler::removal_cause::hill_sphere);
  CHECK(rem[0].body == 1);
  CHECK(rem[0].t == dt);
  auto pl1 = pl;
  REQUIRE(keeler::kepler_drift(pl1, dt, gm_s + gm_p).ok());
  CHECK((rem[0].heliocentric.r - pl1.r).norm() < r_hill);
  CHECK(rem[1].id == 2);
  CHECK(rem[1].cause == keeler::removal_cause::beyond_r_max);
  CHECK(rem[1].heliocentric.r.norm() > 1000.0);
  // The crossing time from the two-body orbit (the planet is 1000 au away):
  // the removal happens at the first step boundary past it.
  auto s = cartesian_state<>{r2, v2};
  double t_cross = 0;
  while (s.r.norm() <= 1000.0) {
    REQUIRE(keeler::kepler_drift(s, dt, gm_s + gm_p).ok());
    t_cross += dt;
  }
  CHECK(rem[1].t == Approx(t_cross));
  CHECK(keeler::name(rem[1].cause) == "beyond_r_max");
  REQUIRE(tp.size() == 1);
  CHECK(tp.id(0) == 3);
}

TEST_CASE("ANCHORS particles against an independent RK4 reference", "[wisdom_holman]") {
  // The reference integrates the heliocentric equation of motion
  //   r'' = -GM* r/r^3 + Gm [(r_p - r)/|r_p - r|^3 - r_p/r_p^3]
  // with classical RK4 at h = 0.25 yr (truncation ~1e-13 over 10^4 yr), the
  // planet on its exact two-body orbit about G(M* + m) (the only motion the
  // one-planet system has). The WH error for a test particle is O(eps dt^2)
  // with eps = m/M* = 4.2e-4: measured at dt and dt/2 it must fall by 4.
  const double gm_s = anchors::gm_star(), gm_p = anchors::gm_planet();
  const auto start = regular_particles(8, 4);
  const auto pl0 = anchors::planet();
  const double t_end = 1e4, h = 0.25;
  std::vector<vec3<>> ref(start.size());
  for (std::size_t i = 0; i < start.size(); ++i) {
    vec3<> r = start.position(i), v = start.velocity(i);
    auto planet_at = [&](double t) {
      auto s = pl0;
      REQUIRE(keeler::kepler_drift(s, t, gm_s + gm_p).ok());
      return s.r;
    };
    auto acc = [&](const vec3<>& x, const vec3<>& rp) {
      const vec3<> d = rp - x;
      return vec3<>(-gm_s * x / std::pow(x.norm(), 3) +
                    gm_p * (d / std::pow(d.norm(), 3) - rp / std::pow(rp.norm(), 3)));
    };
    const auto nsteps = std::size_t(t_end / h);
    vec3<> rp0 = planet_at(0);
    for (std::size_t k = 0; k < nsteps; ++k) {
      const double t = k * h;
      const vec3<> rph = planet_at(t + h / 2), rp1 = planet_at(t + h);
      const vec3<> k1v = acc(r, rp0), k1r = v;
      const vec3<> k2v = acc(r + h / 2 * k1r, rph), k2r = v + h / 2 * k1v;
      const vec3<> k3v = acc(r + h / 2 * k2r, rph), k3r = v + h / 2 * k2v;
      const vec3<> k4v = acc(r + h * k3r, rp1), k4r = v + h * k3v;
      r += h / 6 * (k1r + 2 * k2r + 2 * k3r + k4r);
      v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      rp0 = rp1;
    }
    ref[i] = r;
  }
  auto error_of = [&](auto wh) {
    auto p = start;
    wh.integrate(p, 0, t_end);
    double worst = 0;
    for (std::size_t i = 0; i < p.size(); ++i) worst = std::max(worst, rel_err(p.position(i), ref[i]));
    return worst;
  };
  // Barycentric: the map integrates the planet (Jacobi). Heliocentric: the
  // planet from its fixed orbit, the star in the drift, the indirect term in
  // the kick. Both must converge at second order to the same reference.
  auto wh_error = [&](double dt) { return error_of(wh_plain(planets(gm_s, {{gm_p, pl0}}), {.dt = dt})); };
  auto wh_helio_error = [&](double dt) {
    return error_of(keeler::wisdom_holman(keeler::fixed_orbit_planets<>(gm_s, {{gm_p, pl0}}), {.dt = dt}));
  };
  // dt chosen so that 10^4 yr is a whole number of steps.
  const double dt1 = t_end / 240, dt2 = dt1 / 2;  // 41.67 yr ~ 15000 d, and half
  const double e1 = wh_error(dt1), e2 = wh_error(dt2);
  const double h1 = wh_helio_error(dt1), h2 = wh_helio_error(dt2);
  // 15000 d does not divide 10^4 yr: the run ends with a shorter step.
  const double e15000 = wh_error(anchors::dt());
  INFO("WH vs RK4 over 1e4 yr: worst |dr|/r = " << e1 << " at dt = " << dt1 << " yr, " << e2 << " at dt/2; ratio "
                                                << e1 / e2 << "; heliocentric frame " << h1 << ", " << h2 << " (ratio "
                                                << h1 / h2 << "); dt = 15000 d with a partial last step " << e15000);
  // Error model: |dr|/r ~ C eps (n dt)^2 (1 + n t), eps = m/M*, n the mean
  // motion at 130 au: periodic terms plus a phase drift from the O(eps dt^2)
  // error in the frequencies. Measured C ~ 2; the check allows 4.
  const double n130 = std::sqrt(gm_s / std::pow(130.0, 3));
  const double model = (gm_p / gm_s) * std::pow(n130 * dt1, 2) * (1 + n130 * t_end);
  INFO("error model eps (n dt)^2 (1 + n t) = " << model << "; measured / model = " << e1 / model);
  CHECK(e1 < 4 * model);
  CHECK(e1 / e2 == Approx(4).epsilon(0.25));
  // The heliocentric split leaves the indirect term in the kick (larger for
  // a particle outside the planet than the barycentric split's quadrupole,
  // docs/wisdom_holman.md), so its constant may be larger; its order is 2.
  CHECK(h1 < 40 * model);
  CHECK(h1 / h2 == Approx(4).epsilon(0.25));
  // The partial step changes nothing in kind: the error lies between those at
  // the neighbouring whole-step dt's scaled as dt^2.
  CHECK(e15000 < 1.5 * e1 * std::pow(anchors::dt() / dt1, 2));
}

TEST_CASE("invalid Wisdom-Holman input throws naming the value", "[wisdom_holman]") {
  auto tp = anchors::particles(4, 5);
  const auto sys = planets(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}});
  CHECK_THROWS_WITH(wh_plain(sys, {.dt = 0.0}), Catch::Contains("options.dt = 0 must be > 0"));
  CHECK_THROWS_WITH(wh_plain(sys, {.dt = 1.0, .threads = 0}), "wisdom_holman: options.threads = 0 must be >= 1");
  CHECK_THROWS_WITH(wh_plain(sys, {.dt = 1.0, .chunk_particles = 0}),
                    "wisdom_holman: options.chunk_particles = 0 must be >= 1");
  CHECK_THROWS_WITH(planets(-1.0, {}), "nbody_planets: gm_star = -1 must be > 0");
  CHECK_THROWS_WITH(planets(1.0, {{-0.1, anchors::planet()}}),
                    "nbody_planets: planet 1 gm = -0.10000000000000001 must be >= 0");
  CHECK_THROWS_WITH(keeler::hill_or_distance(-5.0), "beyond_distance_rule: r_max = -5 must be > 0");
  // The map carries its planets: a call must start where they are.
  wh_plain wh(sys, {.dt = 1.0});
  CHECK_THROWS_WITH(wh.integrate(tp, 5.0, 10.0), Catch::Contains("t0 = 5 must be the planets' epoch 0"));
  // beta without a policy that reads it; beta >= 1 where the drift needs a bound orbit.
  tp.beta()[1] = 0.2;
  CHECK_THROWS_WITH(wh.integrate(tp, 0.0, 10.0), Catch::Contains("particle id 1 has beta = 0.2"));
  keeler::wisdom_holman rad(sys, {.dt = 1.0}, keeler::midpoint_kick<keeler::radiation_force<>>{});
  tp.beta()[1] = 1.5;
  CHECK_THROWS_WITH(rad.integrate(tp, 0.0, 10.0), Catch::Contains("beta of particle id 1 = 1.5 must be < 1"));
}

TEST_CASE("Wisdom-Holman observer: exact times, in order, and the run unchanged", "[wisdom_holman][observer]") {
  // Times on step ends and between them, unsorted and repeated, one outside
  // the run. The observer must see the ones inside, sorted, once each; the
  // particles with the observer are bitwise those without; a time between
  // two step ends must show what a run ending there gives (the same steps,
  // the last one partial: equal to round-off).
  const double dt = anchors::dt();
  const auto sys = planets(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}});
  const auto start = anchors::particles(300, 8);
  const std::vector<double> ask = {250 * dt, 0.0, 17.3 * dt, 250 * dt, 1e9, 100 * dt + 3.0, 400 * dt};
  std::vector<double> seen;
  std::vector<particle_batch<>> snaps;
  keeler::wisdom_holman with(sys, {.dt = dt, .threads = 2, .segment_steps = 64}, keeler::no_force{},
                             keeler::hill_or_distance(1000.0));
  auto b1 = start;
  with.integrate(b1, 0, 400 * dt, keeler::observe_at(ask, [&](double t, const particle_batch<>& p) {
                   seen.push_back(t);
                   snaps.push_back(p);
                 }));
  const std::vector<double> want = {0.0, 17.3 * dt, 100 * dt + 3.0, 250 * dt, 400 * dt};
  CHECK(seen == want);
  keeler::wisdom_holman without(sys, {.dt = dt, .threads = 2, .segment_steps = 64}, keeler::no_force{},
                                keeler::hill_or_distance(1000.0));
  auto b2 = start;
  without.integrate(b2, 0, 400 * dt);
  REQUIRE(b1.size() == b2.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < b1.size(); ++i)
    differ += b1.position(i) != b2.position(i) || b1.velocity(i) != b2.velocity(i);
  CHECK(differ == 0);
  CHECK(with.removals().size() == without.removals().size());
  // The first snapshot is the start; the last, the end state.
  CHECK(snaps.front().position(7) == start.position(7));
  REQUIRE(snaps.back().size() == b2.size());
  CHECK(snaps.back().position(5) == b2.position(5));
  // Off the step grid: against runs that end there.
  for (const std::size_t k : {std::size_t(1), std::size_t(2)}) {
    keeler::wisdom_holman to(sys, {.dt = dt}, keeler::no_force{}, keeler::hill_or_distance(1000.0));
    auto b = start;
    to.integrate(b, 0, want[k]);
    REQUIRE(b.size() == snaps[k].size());
    double worst = 0;
    for (std::size_t i = 0; i < b.size(); ++i) {
      REQUIRE(b.id(i) == snaps[k].id(i));
      worst =
          std::max({worst, rel_err(snaps[k].position(i), b.position(i)), rel_err(snaps[k].velocity(i), b.velocity(i))});
    }
    INFO("observation at t = " << want[k] << " yr (between step ends) vs a run ending there: " << worst);
    CHECK(worst < 1e-11);
  }
}

TEST_CASE("Wisdom-Holman with planets on fixed orbits: the heliocentric frame, removal and threads",
          "[wisdom_holman]") {
  // The same one-planet system, the planet from its fixed orbit: the
  // survivors' count after 10^4 steps agrees with the barycentric map's to
  // within the few particles whose chaotic orbits fall either way (the two
  // splits differ at O(dt^2)); threads change nothing.
  const double dt = anchors::dt();
  const auto start = anchors::particles(2000, 13);
  auto run_fixed = [&](unsigned threads) {
    keeler::wisdom_holman wh(
        keeler::fixed_orbit_planets<>(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}}),
        {.dt = dt, .threads = threads}, keeler::no_force{}, keeler::hill_or_distance(1000.0));
    auto b = start;
    wh.integrate(b, 0, 1e4 * dt);
    return b;
  };
  const auto f1 = run_fixed(1), f2 = run_fixed(2);
  keeler::wisdom_holman own(planets(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}}), {.dt = dt},
                            keeler::no_force{}, keeler::hill_or_distance(1000.0));
  auto b = start;
  own.integrate(b, 0, 1e4 * dt);
  REQUIRE(f1.size() == f2.size());
  for (std::size_t i = 0; i < f1.size(); ++i) CHECK(f1.position(i) == f2.position(i));
  INFO("survivors after 1e4 steps: heliocentric (fixed orbit) " << f1.size() << ", barycentric (own planet) "
                                                                << b.size() << " of " << start.size());
  const double sigma = std::sqrt(double(b.size()) * (1 - double(b.size()) / double(start.size())));
  CHECK(std::abs(double(f1.size()) - double(b.size())) < 3 * sigma);
  CHECK(f1.size() < start.size());  // the chaotic zone empties
}
