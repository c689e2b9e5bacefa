// planet_belt: one planet and a belt of test particles, the paper's 1 M_J
// model at small scale (Chiang et al. 2009, sec. 3.1.1): 2000 particles
// with a uniform in 120-140 au on their Laplace-Lagrange forced orbits,
// the planet at a = 109 au, e = 0.123, integrated with the Wisdom-Holman map
// (dt = 15000 d) for 10^6 yr; particles entering the Hill sphere or passing
// 1000 au are removed.
//
//   planet_belt [years]
//
// Prints a histogram of the survivors' semimajor axes (the chaotic zone
// empties inside ~130 au) and their mean eccentricity against the forced
// value. Exits nonzero if the zone inside 127 au still holds more than 2% of
// the survivors.
#include <keeler/keeler.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>

int main(int argc, char** argv) {
  const double t_end = argc > 1 ? std::stod(argv[1]) : 1e6;
  const double gm = keeler::constants::G * 2.3, gm_pl = keeler::constants::G * keeler::constants::jupiter_mass;
  const double a_pl = 109.0, e_pl = 0.123;
  const auto planet = keeler::state_from_elements(keeler::orbital_elements<>{a_pl, e_pl, 0, 0, 0, 0}, gm + gm_pl);
  std::mt19937_64 rng(1);
  auto u = [&rng] { return keeler::uniform(rng, 0.0, 1.0); };  // the same draws for every compiler
  keeler::particle_batch<> belt;
  for (int k = 0; k < 2000; ++k) {
    const double a = 120 + 20 * u(), Omega = 2 * std::numbers::pi * u();
    const double M = 2 * std::numbers::pi * u(), inc = 0.025 * u();  // sequenced
    const auto el = keeler::orbital_elements<>::from_mean_anomaly(a, keeler::forced_eccentricity(a_pl, e_pl, a), inc,
                                                                  Omega, 2 * std::numbers::pi - Omega, M);
    belt.push_back(k, keeler::state_from_elements(el, gm));
  }
  keeler::wisdom_holman wh(keeler::nbody_planets<>(gm, {{gm_pl, planet}}),
                           {.dt = 15000 * keeler::constants::day, .threads = 2}, keeler::no_force{},
                           keeler::hill_or_distance(1000.0));
  auto left = belt;
  wh.integrate(left, 0.0, t_end);
  int hist[10] = {};
  std::size_t inside = 0;
  double de = 0;
  for (std::size_t i = 0; i < left.size(); ++i) {
    const auto el = keeler::elements_from_state(left.state(i), gm);
    const int bin = int((el.a - 120) / 2.5);
    if (bin >= 0 && bin < 10) ++hist[bin];
    inside += el.a < 127;
    de += el.e - keeler::forced_eccentricity(a_pl, e_pl, el.a);
  }
  std::printf("# 1 M_J at %.0f au, e = %.3f; %zu of 2000 belt particles left after %.0e yr\n", a_pl, e_pl, left.size(),
              t_end);
  std::printf("# %9s %6s\n", "a_au", "count");
  for (int b = 0; b < 10; ++b) std::printf("  %4.1f-%4.1f %6d\n", 120 + 2.5 * b, 122.5 + 2.5 * b, hist[b]);
  std::printf("# mean e - e_forced(a) of the survivors: %.4f\n", de / double(left.size()));
  std::printf("# share with a < 127 au: %.4f\n", double(inside) / double(left.size()));
  return double(inside) < 0.02 * double(left.size()) ? EXIT_SUCCESS : EXIT_FAILURE;
}
