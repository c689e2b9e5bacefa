#include <keeler/secular/forced_orbit.hpp>

#include <keeler/integrate/observer.hpp>
#include <keeler/integrate/wisdom_holman.hpp>

#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

TEST_CASE("the exact forced eccentricity tends to Laplace-Lagrange as e_pl -> 0", "[forced_orbit]") {
  const double a_pl = 109, a = 140.7;
  double prev_dev = 0;
  for (double e_pl : {0.005, 0.01, 0.02, 0.04}) {
    const auto r = keeler::exact_forced_eccentricity(a_pl, e_pl, a);
    const double dev = r.e / r.e_laplace_lagrange - 1;
    INFO("e_pl = " << e_pl << ": exact " << r.e << ", L-L " << r.e_laplace_lagrange << ", relative difference " << dev
                   << " (" << r.quadrature_points << " points, " << r.root_iterations << " root iterations)");
    // The difference is of relative order e^2: doubling e_pl multiplies it by 4.
    if (prev_dev != 0) CHECK(dev / prev_dev == Approx(4).epsilon(0.05));
    prev_dev = dev;
  }
}

TEST_CASE("a Wisdom-Holman orbit started on the exact forced orbit oscillates less", "[forced_orbit]") {
  // Star 2.3 Msun, 1 M_J planet at 100 au with e_pl = 0.3 on its fixed orbit
  // (one planet: its Jacobi orbit is exactly Keplerian); two particles at
  // 270 au, aligned with it, one started on the L-L forced e and one on the
  // exact value, integrated over two secular periods. A particle's e vector
  // circles its true forced value, so (1) the time average of e cos(varpi)
  // is that value, and (2) the particle started on it oscillates least. At
  // e_pl = 0.3 L-L is 5% off, well above the few-1e-3 shifts that nearby
  // mean-motion resonances cause at this a (period ratio 4.4; near 3:1, at
  // 215 au, the resonant shift is larger than the nonlinear correction).
  const double G = keeler::constants::G, gm_s = G * 2.3, gm_p = G * keeler::constants::jupiter_mass;
  const double a_pl = 100, e_pl = 0.3, a = 270;
  const auto fo = keeler::exact_forced_eccentricity(a_pl, e_pl, a);
  const auto planet = keeler::state_from_elements(keeler::orbital_elements<>{a_pl, e_pl, 0, 0, 0, 0}, gm_s + gm_p);
  keeler::particle_batch<> tp;
  tp.push_back(0, keeler::state_from_elements(
                      keeler::orbital_elements<>{a, fo.e_laplace_lagrange, 0, 0, 0, std::numbers::pi}, gm_s));
  tp.push_back(1, keeler::state_from_elements(keeler::orbital_elements<>{a, fo.e, 0, 0, 0, std::numbers::pi}, gm_s));
  const double dt = 15000 * keeler::constants::day;
  keeler::wisdom_holman wh(keeler::nbody_planets<>(gm_s, {{gm_p, planet}}), {.dt = dt});
  keeler::laplace_lagrange<> ll(2.3, {keeler::secular_planet<>{keeler::constants::jupiter_mass, a_pl, e_pl}});
  const double t_sec = 2 * std::numbers::pi / ll.free_precession(a);
  double emin[2] = {1, 1}, emax[2] = {0, 0}, k_sum = 0;
  const auto samples = std::uint64_t(2 * t_sec / dt / 8);
  // Every 8 steps over two secular periods, through an observer.
  wh.integrate(tp, 0.0, double(samples) * 8 * dt,
               keeler::observe_every(8 * dt, [&](double t, const keeler::particle_batch<>& p) {
                 if (t == 0) return;
                 for (int i = 0; i < 2; ++i) {
                   const auto el = keeler::elements_from_state(p.state(std::size_t(i)), gm_s);
                   emin[i] = std::min(emin[i], el.e), emax[i] = std::max(emax[i], el.e);
                   if (i == 0) k_sum += el.e * std::cos(el.Omega + el.omega);
                 }
               }));
  const double k_mean = k_sum / double(samples);
  INFO("a = 270 au, e_pl = 0.3: L-L " << fo.e_laplace_lagrange << ", exact " << fo.e
                                      << ", WH time-averaged e cos(varpi) " << k_mean << "; e range from L-L start "
                                      << emin[0] << "-" << emax[0] << ", from exact start " << emin[1] << "-"
                                      << emax[1]);
  CHECK(std::abs(k_mean - fo.e) < 0.2 * std::abs(k_mean - fo.e_laplace_lagrange));
  CHECK(emax[1] - emin[1] < emax[0] - emin[0]);
}

TEST_CASE("Table 1 with the exact forced eccentricity", "[forced_orbit]") {
  // The e_pl that gives an exact forced e of 0.11 at 140.7 au, beside the L-L
  // one: the nonlinear correction lowers the forced e for a given e_pl, so it
  // raises e_pl, moving further from the paper's table (docs/secular.md).
  struct row {
    double a_pl, e_table;
  };
  for (const auto& r : {row{120, 0.115}, row{115.5, 0.118}, row{109, 0.123}, row{101.5, 0.130}, row{94, 0.138}}) {
    const double e_ll = keeler::planet_eccentricity_for_forced(r.a_pl, 0.11, 140.7);
    auto miss = [&](double e_pl) { return keeler::exact_forced_eccentricity(r.a_pl, e_pl, 140.7).e - 0.11; };
    std::uintmax_t it = 50;
    const auto [lo, hi] = boost::math::tools::toms748_solve(miss, 0.9 * e_ll, 1.1 * e_ll,
                                                            boost::math::tools::eps_tolerance<double>(40), it);
    const double e_exact = 0.5 * (lo + hi);
    INFO("a_pl = " << r.a_pl << ": e_pl for e_forced(140.7 au) = 0.11: L-L " << e_ll << ", exact " << e_exact
                   << ", table " << r.e_table);
    CHECK(e_exact > e_ll);
    CHECK(e_exact / e_ll - 1 < 0.01);
  }
}

TEST_CASE("invalid forced-orbit input throws naming the value", "[forced_orbit]") {
  CHECK_THROWS_WITH(keeler::exact_forced_eccentricity(109.0, 0.123, 120.0),
                    Catch::Contains("must exceed the planet's apoapsis"));
}
