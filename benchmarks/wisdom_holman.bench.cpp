// Wisdom-Holman benchmarks on the ANCHORS test system (../shared/ANCHORS.md):
// star 2.3 Msun, planet 1 M_J at a = 109 au, e = 0.123, test particles with
// a in 120-140 au, e ~ 0.11, i <= 0.025; dt = 15000 d; Hill-sphere and
// r_max = 1000 au removal on, as in the paper's Step 1.
//
// BM_wisdom_holman_step/N          one thread, N particles
// BM_wisdom_holman_step_threads/N  two threads
// Counter ns_per_particle_step: wall time per particle per step.
#include <keeler/keeler.hpp>

#include "support/anchors_system.hpp"

#include <benchmark/benchmark.h>

#include <chrono>

namespace {
using keeler_test::anchors;

void run(benchmark::State& st, unsigned threads) {
  auto particles = anchors::particles(std::size_t(st.range(0)), 2026);
  const double dt = anchors::dt();
  keeler::wisdom_holman wh(keeler::nbody_planets<>(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}}),
                           {.dt = dt, .threads = threads, .segment_steps = 256}, keeler::no_force{},
                           keeler::hill_or_distance(1000.0));
  constexpr std::uint64_t steps_per_iteration = 256;
  double t = 0;
  auto advance = [&] {
    const auto s = wh.integrate(particles, t, t + steps_per_iteration * dt);
    t += steps_per_iteration * dt;
    return s;
  };
  advance();  // warm up: caches
  double elapsed = 0, particle_steps = 0, universal = 0, steps = 0;
  for (auto _ : st) {
    const double n = double(particles.size());
    const auto t0 = std::chrono::steady_clock::now();
    const auto s = advance();
    elapsed += std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    particle_steps += n * steps_per_iteration;
    universal += double(s.universal_drifts), steps += double(s.steps);
  }
  st.counters["ns_per_particle_step"] = elapsed / particle_steps;
  st.counters["particles_left"] = double(particles.size());
  st.counters["universal_per_step"] = universal / steps;
}

void BM_wisdom_holman_step(benchmark::State& st) { run(st, 1); }
void BM_wisdom_holman_step_threads(benchmark::State& st) { run(st, 2); }

BENCHMARK(BM_wisdom_holman_step)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_wisdom_holman_step_threads)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();
}  // namespace
