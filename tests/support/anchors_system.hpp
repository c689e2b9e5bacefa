// The benchmark system, shared by tests and benchmarks (and run on
// REBOUND by the peer drivers for side-by-side figures): Step 1 of Chiang
// et al. (2009) with a 1 M_J planet: star 2.3 Msun; planet 1 M_J at a = 109 au, e = 0.123, varpi = 0,
// at periastron; test particles with a uniform in 120-140 au, e ~ 0.11 aligned
// with the planet (omega = -Omega), i <= 0.025 rad, Omega and M uniform;
// dt = 15000 d.
#pragma once

#include <keeler/keeler.hpp>

#include <cstdint>
#include <numbers>
#include <random>

namespace keeler_test {

struct anchors {
  static constexpr double star_mass = 2.3;
  static double gm_star() { return keeler::constants::G * star_mass; }
  static double gm_planet() { return keeler::constants::G * keeler::constants::jupiter_mass; }
  static double dt() { return 15000 * keeler::constants::day; }

  /// The planet's heliocentric state at periastron (orbit about G(M* + m)).
  static keeler::cartesian_state<> planet() {
    const keeler::orbital_elements<> el{109.0, 0.123, 0.0, 0.0, 0.0, 0.0};
    return keeler::state_from_elements(el, gm_star() + gm_planet());
  }

  /// n test particles, heliocentric, ids 0..n-1 (elements about G M*).
  /// The draws are sequenced statements through keeler::uniform, so a seed
  /// gives the same particles with every compiler and standard library (in
  /// the order GCC used when they were drawn inside one argument list:
  /// Omega, then M, i, e, a).
  static keeler::particle_batch<> particles(std::size_t n, std::uint64_t seed) {
    constexpr double pi = std::numbers::pi;
    std::mt19937_64 rng(seed);
    keeler::particle_batch<> b;
    b.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double Omega = keeler::uniform(rng, 0.0, 2 * pi);
      const double M = keeler::uniform(rng, 0.0, 2 * pi);
      const double inc = keeler::uniform(rng, 0.0, 0.025);
      const double e = keeler::uniform(rng, 0.09, 0.13);
      const double a = keeler::uniform(rng, 120.0, 140.0);
      const auto el = keeler::orbital_elements<>::from_mean_anomaly(a, e, inc, Omega, -Omega, M);
      b.push_back(std::int64_t(k), keeler::state_from_elements(el, gm_star()));
    }
    return b;
  }
};

}  // namespace keeler_test
