// Kepler drift benchmarks on the benchmark system (tests/support/anchors_system.hpp):
// 10^4 particles, a uniform in 120-140 au, e ~ 0.11 aligned with the planet,
// i <= 0.025 rad, about a 2.3 Msun star, dt = 15000 d.
//
// BM_kepler_drift_scalar: the scalar kepler_drift called once per particle.
// BM_kepler_drift_batch:  the batched (vectorized) drift over the SoA batch.
// Both report ns_per_particle (wall time per particle drift).
#include <keeler/keeler.hpp>

#include "bench_util.hpp"
#include "support/anchors_system.hpp"

#include <benchmark/benchmark.h>

namespace {
const double gm_star = keeler_test::anchors::gm_star();
const double dt = keeler_test::anchors::dt();

void BM_kepler_drift_scalar(benchmark::State& st) {
  auto batch = keeler_test::anchors::particles(std::size_t(st.range(0)), 2026);
  const std::size_t n = batch.size();
  const double ns = keeler_bench::timed_loop(st, [&] {
    for (std::size_t i = 0; i < n; ++i) {
      keeler::vec3<> r = batch.position(i), v = batch.velocity(i);
      const auto res = keeler::kepler_drift(r, v, dt, gm_star);
      benchmark::DoNotOptimize(res);
      batch.x()[i] = r.x(), batch.y()[i] = r.y(), batch.z()[i] = r.z();
      batch.vx()[i] = v.x(), batch.vy()[i] = v.y(), batch.vz()[i] = v.z();
    }
    benchmark::ClobberMemory();
  });
  st.counters["ns_per_particle"] = ns / (double(n) * double(st.iterations()));
}
BENCHMARK(BM_kepler_drift_scalar)->Arg(10000)->Unit(benchmark::kMicrosecond);

void BM_kepler_drift_batch(benchmark::State& st) {
  auto batch = keeler_test::anchors::particles(std::size_t(st.range(0)), 2026);
  std::size_t universal = 0;
  const double ns = keeler_bench::timed_loop(st, [&] {
    const auto rep = keeler::kepler_drift(batch, dt, gm_star);
    universal += rep.universal;
    benchmark::ClobberMemory();
  });
  st.counters["ns_per_particle"] = ns / (double(batch.size()) * double(st.iterations()));
  st.counters["universal_share"] = double(universal) / (double(batch.size()) * double(st.iterations()));
}
BENCHMARK(BM_kepler_drift_batch)->Arg(10000)->Unit(benchmark::kMicrosecond);
}  // namespace
