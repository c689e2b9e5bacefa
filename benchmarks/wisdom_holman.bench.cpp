// Wisdom-Holman benchmarks on the benchmark system (tests/support/anchors_system.hpp):
// star 2.3 Msun, planet 1 M_J at a = 109 au, e = 0.123, test particles with
// a in 120-140 au, e ~ 0.11, i <= 0.025; dt = 15000 d; Hill-sphere and
// r_max = 1000 au removal on, as in the paper's Step 1.
//
// BM_wisdom_holman_step/N          one thread, N particles
// BM_wisdom_holman_step_threads/N  two threads (N = 1000 and 10^4)
// BM_wisdom_holman_scalar_reference/N  the same map written the plain way,
//   one particle at a time: per step, the planet's Kepler drift, then for
//   each particle the scalar kepler_drift about G M_star (heliocentric, as
//   swift_whm), the kick from the planet's direct and indirect terms and
//   the Hill-sphere and r_max checks; a latency-bound stand-in for REBOUND's
//   WHFast (docs/benchmarks.md compares the two), built with the same flags
//   in the same run, so that the ratio
//   BM_wisdom_holman_step / this holds on the machine at hand.
// BM_wisdom_holman_unbound/P        10^4 particles, P% of them (every
//   particle whose index mod 100 < P) made hyperbolic by scaling the
//   velocity by 1.6 (v^2 = 2.56 v_c^2 > 2 v_c^2 for these nearly circular
//   orbits): 0, 10, 50 and 100%. No removal, so that the mix stays what it
//   is: the unbound particles recede, and their drift takes the
//   universal-variable lanes each step.
// BM_wisdom_holman_no_removal/N     the benchmark system without removal:
//   particles scattered by the planet stay, some on e >= 0.7 or unbound
//   orbits (universal_per_step says how many a step).
// Counter ns_per_particle_step: wall time per particle per step, counting
// the particles left at the start of each 256-step call (both forms: the
// scalar loop skips its removed particles, the map has dropped them).
#include <keeler/keeler.hpp>

#include "support/anchors_system.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <vector>

namespace {
using keeler_test::anchors;

template <class Removal>
void run(benchmark::State& st, keeler::particle_batch<> particles, unsigned threads, Removal removal) {
  const double dt = anchors::dt();
  keeler::wisdom_holman wh(keeler::nbody_planets<>(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}}),
                           {.dt = dt, .threads = threads, .segment_steps = 256}, keeler::no_force{}, removal);
  constexpr std::uint64_t steps_per_iteration = 256;
  double t = 0;
  auto advance = [&] {
    const auto s = wh.integrate(particles, t, t + steps_per_iteration * dt);
    t += steps_per_iteration * dt;
    return s;
  };
  advance();  // warm up: caches
  double elapsed = 0, particle_steps = 0, universal = 0, scalar = 0, steps = 0;
  for (auto _ : st) {
    const double n = double(particles.size());
    const auto t0 = std::chrono::steady_clock::now();
    const auto s = advance();
    elapsed += std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    particle_steps += n * steps_per_iteration;
    universal += double(s.universal_drifts), scalar += double(s.scalar_drifts), steps += double(s.steps);
  }
  st.counters["ns_per_particle_step"] = elapsed / particle_steps;
  st.counters["particles_left"] = double(particles.size());
  st.counters["universal_per_step"] = universal / steps;
  st.counters["scalar_universal_per_step"] = scalar / steps;
}

keeler::particle_batch<> benchmark_particles(benchmark::State& st) {
  return anchors::particles(std::size_t(st.range(0)), 2026);
}

void BM_wisdom_holman_step(benchmark::State& st) {
  run(st, benchmark_particles(st), 1, keeler::hill_or_distance(1000.0));
}
void BM_wisdom_holman_step_threads(benchmark::State& st) {
  run(st, benchmark_particles(st), 2, keeler::hill_or_distance(1000.0));
}
void BM_wisdom_holman_no_removal(benchmark::State& st) { run(st, benchmark_particles(st), 1, keeler::no_removal{}); }

void BM_wisdom_holman_unbound(benchmark::State& st) {
  auto p = anchors::particles(10000, 2026);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::int64_t(i % 100) < st.range(0)) p.assign(i, {p.position(i), 1.6 * p.velocity(i)});
  run(st, std::move(p), 1, keeler::no_removal{});
}

// Fixed iteration counts (/1000: 100 calls, 25600 steps; /10000: 20 calls,
// 5120 steps, all from the same start), the same for the map on one and on
// two threads and for the scalar loop, so that all three time the same span
// of the same system: with counts chosen by time, the faster runs went on
// longer, to later states with fewer particles left and more of them on the
// universal solver, and the ratios compared different work.
constexpr int iterations_1000 = 100, iterations_10000 = 20;
BENCHMARK(BM_wisdom_holman_step)->Arg(1000)->Iterations(iterations_1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_wisdom_holman_step)->Arg(10000)->Iterations(iterations_10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_wisdom_holman_no_removal)->Arg(1000)->Iterations(iterations_1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_wisdom_holman_no_removal)->Arg(10000)->Iterations(iterations_10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_wisdom_holman_unbound)
    ->Arg(0)
    ->Arg(10)
    ->Arg(50)
    ->Arg(100)
    ->Iterations(iterations_10000)
    ->Unit(benchmark::kMillisecond);

void BM_wisdom_holman_scalar_reference(benchmark::State& st) {
  const auto start = anchors::particles(std::size_t(st.range(0)), 2026);
  const std::size_t n = start.size();
  const double dt = anchors::dt(), gm_s = anchors::gm_star(), gm_p = anchors::gm_planet();
  std::vector<keeler::vec3<>> r(n), v(n);
  std::vector<unsigned char> gone(n, 0);
  for (std::size_t i = 0; i < n; ++i) r[i] = start.position(i), v[i] = start.velocity(i);
  const auto p0 = anchors::planet();
  keeler::vec3<> rp = p0.r, vp = p0.v;
  const double hill = std::cbrt(gm_p / (3 * gm_s)) * 109.0, hill2 = hill * hill, rmax2 = 1e6;
  constexpr int steps_per_iteration = 256;
  double elapsed = 0, particle_steps = 0;
  for (auto _ : st) {
    std::size_t live = 0;  // per live particle, as the map counts (its removed particles are gone)
    for (auto g : gone) live += g == 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps_per_iteration; ++k) {
      benchmark::DoNotOptimize(keeler::kepler_drift(rp, vp, dt, gm_s + gm_p));
      const keeler::vec3<> indirect = gm_p * rp / (rp.squaredNorm() * rp.norm());
      for (std::size_t i = 0; i < n; ++i) {
        if (gone[i]) continue;
        const auto res = keeler::kepler_drift(r[i], v[i], dt, gm_s);
        if (!res.ok()) gone[i] = 1;
        const keeler::vec3<> d = rp - r[i];
        const double d2 = d.squaredNorm();
        v[i] += dt * (gm_p * d / (d2 * std::sqrt(d2)) - indirect);
        if (d2 < hill2 || r[i].squaredNorm() > rmax2) gone[i] = 1;
      }
    }
    elapsed += std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    particle_steps += double(live) * steps_per_iteration;
    benchmark::ClobberMemory();
  }
  std::size_t left = 0;
  for (auto g : gone) left += g == 0;
  st.counters["ns_per_particle_step"] = elapsed / particle_steps;
  st.counters["particles_left"] = double(left);
}
BENCHMARK(BM_wisdom_holman_scalar_reference)->Arg(1000)->Iterations(iterations_1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_wisdom_holman_scalar_reference)->Arg(10000)->Iterations(iterations_10000)->Unit(benchmark::kMillisecond);
// Two threads on few particles too: ~550 left of 1000, two chunks, where
// what each pass of the threads costs to start shows most.
BENCHMARK(BM_wisdom_holman_step_threads)
    ->Arg(1000)
    ->Iterations(iterations_1000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_wisdom_holman_step_threads)
    ->Arg(10000)
    ->Iterations(iterations_10000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
}  // namespace
