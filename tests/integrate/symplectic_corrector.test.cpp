// The symplectic correctors of the Wisdom-Holman map against the theory of
// Wisdom, Holman & Touma (1996): the map's error is O(eps h^2); a corrector
// of order n leaves O(eps h^(n+1)) + O(eps^2 h^2) (the map is symmetric, so
// only even powers of h remain). The reference is Bulirsch-Stoer at its
// tightest tolerance on the same restricted three-body problem.
#include <keeler/integrate/symplectic_corrector.hpp>
#include <keeler/integrate/wisdom_holman.hpp>

#include <keeler/forces/radiation.hpp>
#include <keeler/integrate/bulirsch_stoer.hpp>
#include <keeler/integrate/observer.hpp>
#include <keeler/systems/fixed_orbits.hpp>
#include <keeler/systems/planet_ephemeris.hpp>

#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using keeler::massive_body;
using keeler::orbital_elements;
using keeler::particle_batch;

namespace {
const double G = keeler::constants::G;
constexpr double span = 10;  // yr: ten orbits of the planet

// A planet of mass ratio mu at 1 au (e = 0.05) about a solar-mass star and
// six test particles outside it, 1.6-2.35 au, e 0.05-0.15: no close
// approaches, so the error is the map's and not chaos.
massive_body<> planet(double mu) {
  return {G * mu, keeler::state_from_elements(orbital_elements<>{1.0, 0.05, 0.01, 0.3, 1.0, 0.5}, G * (1 + mu))};
}
particle_batch<> exterior_particles() {
  particle_batch<> p;
  for (int i = 0; i < 6; ++i)
    p.push_back(i, keeler::state_from_elements(
                       orbital_elements<>{1.6 + 0.15 * i, 0.05 + 0.02 * i, 0.02 * i, 0.1 * i, 1.0 + i, 2.0 * i}, G));
  return p;
}

// The one-planet system's planet moves on its exact two-body orbit, so
// Bulirsch-Stoer with the planet on that fixed orbit is the exact problem.
template <class Force = keeler::no_force>
particle_batch<> reference(double mu, Force force = Force{}, particle_batch<> p = exterior_particles()) {
  keeler::bulirsch_stoer bs(keeler::fixed_orbit_planets<>(G, {planet(mu)}), {.eps_rel = 1e-14, .eps_abs = 1e-18},
                            force);
  bs.integrate(p, 0, span);
  return p;
}

double worst_error(const particle_batch<>& p, const particle_batch<>& ref) {
  REQUIRE(p.size() == ref.size());
  double worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    worst = std::max(worst, keeler_test::rel_err(p.position(i), ref.position(i)));
  return worst;
}

// The worst relative position error after `span` in `steps` steps.
template <class System, class Force = keeler::no_force>
double map_error(const System& system, unsigned corrector, int steps, const particle_batch<>& ref,
                 Force force = Force{}) {
  auto p = exterior_particles();
  keeler::wisdom_holman wh(system, {.dt = span / steps, .corrector = corrector}, force);
  wh.integrate(p, 0, span);
  return worst_error(p, ref);
}

double rate(double coarse, double fine) { return std::log2(coarse / fine); }
}  // namespace

TEST_CASE("corrector sequences: the inverse is exact and the drifts cancel", "[symplectic_corrector]") {
  // Reversing the signs of the kicks gives the inverse map (WHT96): the
  // way out applied after the way in is the identity operation by operation.
  for (const unsigned order : {3u, 5u, 7u, 11u, 17u}) {
    const auto in = keeler::detail::corrector_ops(order, 1.0, +1), out = keeler::detail::corrector_ops(order, 1.0, -1);
    REQUIRE(in.size() == out.size());
    double drift = 0, kick = 0;
    for (std::size_t i = 0; i < in.size(); ++i) {
      const auto& a = in[i];
      const auto& b = out[in.size() - 1 - i];
      CHECK(a.what == b.what);
      CHECK(a.length == -b.length);
      (a.what == keeler::corrector_op<double>::kind::drift ? drift : kick) += a.length;
    }
    // Each Z(a, b) drifts a - 2a + a and kicks -b + b.
    CHECK(std::abs(drift) < 1e-14);
    CHECK(std::abs(kick) < 1e-15);
    // The generator's leading term: -4 sum_k b_k a_k = -1/24 (the map's
    // h^2 / 24 {A, B} error of the drift-kick-drift split).
    const auto b = keeler::detail::corrector_b(order);
    double sum = 0;
    for (std::size_t k = 0; k < b.size(); ++k) sum += b[k] * double(k + 1) * std::sqrt(7.0 / 40.0);
    CHECK(-4 * sum == Approx(-1.0 / 24).epsilon(1e-12));
  }
}

TEST_CASE("correctors: the error falls at the order of the theory", "[symplectic_corrector][wisdom_holman]") {
  // mu = 1e-6: the O(eps^2 h^2) part lies below round-off at these steps,
  // so each corrector's O(eps h^(n+1)) shows.
  const double mu = 1e-6;
  const auto ref = reference(mu);
  const keeler::nbody_planets<> system(G, {planet(mu)});
  auto err = [&](unsigned order, int steps) { return map_error(system, order, steps, ref); };
  const double e0 = err(0, 200), e0f = err(0, 400), e3 = err(3, 200), e3f = err(3, 400), e5 = err(5, 200),
               e5f = err(5, 400);
  INFO("worst |dr|/r over 10 yr, dt = 0.05 / 0.025 yr: none " << e0 << " / " << e0f << ", order 3 " << e3 << " / "
                                                              << e3f << ", order 5 " << e5 << " / " << e5f);
  CHECK(rate(e0, e0f) == Approx(2).margin(0.1));
  CHECK(rate(e3, e3f) == Approx(4).margin(0.3));
  CHECK(rate(e5, e5f) == Approx(6).margin(0.7));
  CHECK(e3 < e0 / 100);
  // The higher orders: at dt = 0.035 yr order 3 errs 3e-10; orders 7, 11
  // and 17 reach the round-off of the comparison (~5e-13).
  const double e3m = err(3, 283);
  for (const unsigned order : {7u, 11u, 17u}) {
    const double e = err(order, 283);
    INFO("order " << order << " at dt = 0.035 yr: " << e << " (order 3: " << e3m << ")");
    CHECK(e < e3m / 100);
  }
}

TEST_CASE("correctors remove every O(eps) error term: the rest scales as eps^2", "[symplectic_corrector]") {
  // At dt = 0.0125 yr the corrected error is O(eps^2 h^2): a planet ten
  // times lighter leaves 100 times less; without a corrector, 10 times less.
  const keeler::nbody_planets<> heavy(G, {planet(1e-3)}), light(G, {planet(1e-4)});
  const auto ref_heavy = reference(1e-3), ref_light = reference(1e-4);
  const double none = map_error(heavy, 0, 800, ref_heavy) / map_error(light, 0, 800, ref_light);
  CHECK(none == Approx(10).epsilon(0.2));
  for (const unsigned order : {3u, 5u, 7u, 11u, 17u}) {
    const double h = map_error(heavy, order, 800, ref_heavy), l = map_error(light, order, 800, ref_light);
    INFO("order " << order << ": mu 1e-3 " << h << ", mu 1e-4 " << l);
    CHECK(h / l == Approx(100).epsilon(0.3));
  }
}

TEST_CASE("correctors with planets from an ephemeris and with radiation pressure", "[symplectic_corrector]") {
  // The heliocentric map reads the planets at the mapping state's times,
  // half a step ahead of the grid: were it not, its error would stay
  // O(eps h). A central force (radiation: each particle's own drift GM)
  // goes through the corrector's drifts as through the map's.
  const double mu = 1e-6;
  // Radiation pressure alone (no drag): the kick stays position-only.
  const keeler::radiation_force<> pressure{.pr_drag = false};
  const keeler::fixed_orbit_planets<> fixed(G, {planet(mu)});
  const auto ref = reference(mu);
  const double h3 = map_error(fixed, 3, 200, ref), h3f = map_error(fixed, 3, 400, ref);
  INFO("heliocentric, order 3: " << h3 << " / " << h3f);
  CHECK(rate(h3, h3f) == Approx(4).margin(0.3));
  auto with_beta = [] {
    auto p = exterior_particles();
    for (std::size_t i = 0; i < p.size(); ++i) p.beta()[i] = 0.05 * double(i);
    return p;
  };
  const auto ref_beta = reference(mu, pressure, with_beta());
  auto err = [&](unsigned order, int steps) {
    auto p = with_beta();
    keeler::wisdom_holman wh(keeler::nbody_planets<>(G, {planet(mu)}), {.dt = span / steps, .corrector = order},
                             keeler::midpoint_kick(pressure));
    wh.integrate(p, 0, span);
    return worst_error(p, ref_beta);
  };
  const double r3 = err(3, 200), r3f = err(3, 400);
  INFO("radiation pressure, order 3: " << r3 << " / " << r3f);
  CHECK(rate(r3, r3f) == Approx(4).margin(0.3));
}

TEST_CASE("correctors backward in time: the same orders, both frames", "[symplectic_corrector]") {
  // From the reference's end state at t = 10 yr back to t = 0: the steps,
  // the corrector's drifts and kicks and (heliocentric) the ephemeris' times
  // all change sign; the error against the start must fall as dt^4 (order
  // 3) and dt^6 (order 5).
  const double mu = 1e-6;
  const auto start = exterior_particles(), end = reference(mu);
  auto planet_at_end = planet(mu);
  REQUIRE(keeler::kepler_drift(planet_at_end.heliocentric, span, G * (1 + mu)).ok());
  auto back = [&](const auto& system, unsigned order, int steps) {
    auto p = end;
    keeler::wisdom_holman wh(system, {.dt = span / steps, .corrector = order});
    wh.integrate(p, span, 0);
    return worst_error(p, start);
  };
  const keeler::nbody_planets<> own(G, {planet_at_end}, span);
  const keeler::fixed_orbit_planets<> fixed(G, {planet(mu)});
  const double o3 = back(own, 3, 200), o3f = back(own, 3, 400), o5 = back(own, 5, 200), o5f = back(own, 5, 400);
  const double h3 = back(fixed, 3, 200), h3f = back(fixed, 3, 400);
  INFO("backward: order 3 " << o3 << " / " << o3f << ", order 5 " << o5 << " / " << o5f << ", heliocentric order 3 "
                            << h3 << " / " << h3f);
  CHECK(rate(o3, o3f) == Approx(4).margin(0.3));
  CHECK(rate(o5, o5f) == Approx(6).margin(0.7));
  CHECK(rate(h3, h3f) == Approx(4).margin(0.3));
}

TEST_CASE("correctors: observations, threads and the planets' own correction", "[symplectic_corrector]") {
  const double mu = 1e-3, dt = span / 400;
  const keeler::nbody_planets<> system(G, {planet(mu)});
  const auto start = exterior_particles();
  // An observation at a step end is the state a run ending there returns;
  // the run itself is the same with or without the observer.
  auto p = start;
  keeler::wisdom_holman wh(system, {.dt = dt, .corrector = 17});
  std::vector<particle_batch<>> seen;
  wh.integrate(p, 0, span, keeler::observe_at(std::vector<double>{2.5, 5.0}, [&](double, const particle_batch<>& b) {
                 seen.push_back(b);
               }));
  auto plain = start;
  keeler::wisdom_holman(system, {.dt = dt, .corrector = 17}).integrate(plain, 0, span);
  for (std::size_t i = 0; i < p.size(); ++i) CHECK(p.position(i) == plain.position(i));
  REQUIRE(seen.size() == 2);
  auto to5 = start;
  keeler::wisdom_holman(system, {.dt = dt, .corrector = 17}).integrate(to5, 0, 5.0);
  CHECK(worst_error(seen[1], to5) < 1e-13);
  // Threads and chunks change no bit.
  auto threaded = start;
  keeler::wisdom_holman(system, {.dt = dt, .threads = 2, .chunk_particles = 2, .corrector = 17})
      .integrate(threaded, 0, span);
  for (std::size_t i = 0; i < p.size(); ++i) CHECK(threaded.position(i) == p.position(i));
}

TEST_CASE("correctors shrink the planets' energy error", "[symplectic_corrector]") {
  // Jupiter and Saturn: the map's energy error is O(eps h^2); corrected,
  // the O(eps) part goes and the energy error falls by far more than 10.
  const double gm_j = G / 1047.3486, gm_s = G / 3497.898;
  const keeler::nbody_planets<> js(
      G, {{gm_j, keeler::state_from_elements(orbital_elements<>{5.2026, 0.0485, 0.0228, 1.75, 4.78, 0.3}, G + gm_j)},
          {gm_s, keeler::state_from_elements(orbital_elements<>{9.5549, 0.0555, 0.0434, 1.98, 5.92, 2.1}, G + gm_s)}});
  auto worst = [&](unsigned order) {
    keeler::wisdom_holman wh(js, {.dt = 0.25, .corrector = order});
    const double e0 = wh.system().energy();
    particle_batch<> none;
    double w = 0;
    for (int k = 0; k < 100; ++k) {
      wh.integrate(none, 10.0 * k, 10.0 * (k + 1));
      w = std::max(w, std::abs(wh.system().energy() / e0 - 1));
    }
    return w;
  };
  const double plain = worst(0), corrected = worst(17);
  INFO("worst relative energy error over 1000 yr at dt = 0.25 yr: " << plain << " plain, " << corrected
                                                                    << " with the order-17 corrector");
  CHECK(corrected < plain / 30);
}

TEST_CASE("a checkpoint names the corrector: no run resumes with another", "[symplectic_corrector]") {
  const keeler::nbody_planets<> system(G, {planet(1e-3)});
  const auto plain = keeler::wisdom_holman(system, {.dt = 0.1}).fingerprint();
  const auto third = keeler::wisdom_holman(system, {.dt = 0.1, .corrector = 3}).fingerprint();
  const auto fifth = keeler::wisdom_holman(system, {.dt = 0.1, .corrector = 5}).fingerprint();
  CHECK(plain != third);
  CHECK(third != fifth);
  CHECK(third.back() == plain.back());  // the masses stay last
}

TEST_CASE("corrector input is checked naming the value", "[symplectic_corrector]") {
  const keeler::nbody_planets<> system(G, {planet(1e-3)});
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(keeler::wisdom_holman(system, {.dt = 0.1, .corrector = 4}),
                    Contains("options.corrector") && Contains("4"));
  auto p = exterior_particles();
  keeler::wisdom_holman wh(system, {.dt = 0.1, .corrector = 3});
  CHECK_THROWS_WITH(wh.integrate(p, 0, 1.05), Contains("t1") && Contains("whole number of steps"));
  auto off_grid = keeler::observe_at(std::vector<double>{0.55}, [](double, const particle_batch<>&) {});
  CHECK_THROWS_WITH(wh.integrate(p, 0, 1.0, off_grid), Contains("observation time") && Contains("step end"));
  // An ephemeris must cover where the corrector's drifts reach (two
  // planets: a lone planet's exact orbit covers every time).
  const keeler::planet_ephemeris<> eph(
      keeler::nbody_planets<>(
          G, {planet(1e-3),
              {G * 1e-4, keeler::state_from_elements(orbital_elements<>{3.0, 0.05, 0.01, 0.2, 0.3, 0.4}, G)}}),
      0, 10);
  keeler::wisdom_holman whe(eph, {.dt = 0.1, .corrector = 17});
  CHECK_THROWS_WITH(whe.integrate(p, 0, 10), Contains("corrector") && Contains("cover"));
}
