// Strong scaling of the MPI layer (keeler/parallel/mpi.hpp) on the
// benchmark system (tests/support/anchors_system.hpp; Step 1 of Chiang et al. 2009): 10^4
// test particles, star + 1 M_J planet, dt = 15000 d, Hill-sphere and
// r_max removal. Each iteration is keeler::mpi::integrate_distributed over
// 1024 steps from the same start: split, integrate the rank's share (with
// `threads` threads), gather to rank 0 — what one checkpoint chunk costs
// (a chunk of the paper's run is 24350 steps, so the gather weighs less
// there). Run it on 1 and on 2 ranks and compare:
//
//   mpirun -np 1 build/benchmarks/keeler_mpi_benchmarks
//   mpirun -np 2 build/benchmarks/keeler_mpi_benchmarks
//
// Counters: ns_per_particle_step (wall time of the slowest rank, from the
// split to the gathered result, per particle per step) and ranks.
#include <keeler/keeler.hpp>
#include <keeler/parallel/mpi.hpp>

#include "bench_util.hpp"
#include "support/anchors_system.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <sstream>

namespace {
using keeler_test::anchors;

void BM_distributed_wisdom_holman(benchmark::State& st) {
  const auto start = anchors::particles(std::size_t(st.range(0)), 2026);
  const unsigned threads = unsigned(st.range(1));
  const double dt = anchors::dt();
  constexpr std::uint64_t steps = 1024;
  keeler::wisdom_holman wh(keeler::nbody_planets<>(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}}),
                           {.dt = dt, .threads = threads, .segment_steps = 256}, keeler::no_force{},
                           keeler::hill_or_distance(1000.0));
  double elapsed = 0, particle_steps = 0;
  for (auto _ : st) {
    wh.reset_system(keeler::nbody_planets<>(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}}));
    MPI_Barrier(MPI_COMM_WORLD);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = keeler::mpi::integrate_distributed(wh, start, 0.0, double(steps) * dt);
    double mine = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), slowest = 0;
    MPI_Allreduce(&mine, &slowest, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    st.SetIterationTime(slowest);
    elapsed += slowest * 1e9;
    particle_steps += double(start.size()) * double(steps);
    benchmark::DoNotOptimize(r.particles.size());
  }
  st.counters["ns_per_particle_step"] = elapsed / particle_steps;
  st.counters["ranks"] = keeler::mpi::size();
  st.counters["threads_per_rank"] = threads;
}

// Fixed iterations: every rank must run the same number (they meet in
// collective calls), which Google Benchmark's own choice would not ensure.
BENCHMARK(BM_distributed_wisdom_holman)
    ->Args({10000, 1})
    ->Args({10000, 2})
    ->Iterations(8)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
}  // namespace

int main(int argc, char** argv) {
  keeler::mpi::session mpi(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (keeler::mpi::rank() == 0) {
    keeler_bench::add_context();
    benchmark::AddCustomContext("mpi_ranks", std::to_string(keeler::mpi::size()));
    benchmark::RunSpecifiedBenchmarks();
  } else {  // the other ranks run the same benchmarks and report nothing
    std::ostringstream sink;
    benchmark::ConsoleReporter quiet;
    quiet.SetOutputStream(&sink);
    quiet.SetErrorStream(&sink);
    benchmark::RunSpecifiedBenchmarks(&quiet);
  }
  benchmark::Shutdown();
  return 0;
}
