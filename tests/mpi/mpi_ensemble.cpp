// tests/mpi/mpi_ensemble.cpp — one small ensemble, run either in one
// process (keeler::run_checkpointed, no MPI call at all) or over the ranks
// of mpirun (keeler::mpi::run_distributed); tests/mpi/run.sh compares the
// two byte for byte.
//
//   mpi_ensemble serial|mpi wh|bs OUT CHECKPOINT [threads] [slow_ms]
//
// wh: 1201 test particles from 3.5 to 12 au among a Jupiter and a Saturn
// that the Wisdom-Holman map integrates with them (nbody_planets), 3000 yr
// in 30 chunks; many are removed in the planets' Hill spheres, some thrown
// out past 60 au. bs: 241 grains of beta 0, 0.05, 0.2 with radiation
// pressure and PR drag near Jupiter on its fixed orbit (Bulirsch-Stoer),
// 300 yr in 10 chunks. Each writes into OUT: particles.npy (the survivors'
// rows), removals.npy (the records' rows), profile.npy (the survivors'
// wires binned on an eccentric grid) and observed.npy (rows t, id, x ..
// beta of the whole batch at observation times). slow_ms: a pause after
// each committed chunk, so that a test can kill the job mid-run.
#include <keeler/keeler.hpp>
#include <keeler/parallel/mpi.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <numbers>
#include <random>
#include <string>
#include <thread>

namespace {

namespace fs = std::filesystem;

keeler::particle_batch<> belt(std::size_t n, double a0, double a1, double gm, std::uint64_t seed,
                              const std::vector<double>& betas) {
  std::mt19937_64 rng(seed);
  auto u = [&](double lo, double hi) { return keeler::uniform(rng, lo, hi); };
  keeler::particle_batch<> b;
  for (std::size_t k = 0; k < n; ++k) {
    const double two_pi = 2 * std::numbers::pi;
    const auto el = keeler::orbital_elements<>::from_mean_anomaly(u(a0, a1), u(0, 0.15), u(0, 0.05), u(0, two_pi),
                                                                  u(0, two_pi), u(0, two_pi));
    b.push_back(std::int64_t(k), keeler::state_from_elements(el, gm), betas[k % betas.size()]);
  }
  return b;
}

struct outputs {
  keeler::particle_batch<> particles;
  std::vector<keeler::removal_record<>> removals;
  std::vector<double> observed;
};

void write(const fs::path& out, const outputs& o, double gm_star) {
  keeler::make_writable_directory(out, "mpi_ensemble: output directory");
  const auto p = keeler::batch_rows(o.particles);
  keeler::write_npy((out / "particles.npy").string(), p.data, p.shape);
  const auto r = keeler::detail::removal_rows(o.removals);
  keeler::write_npy((out / "removals.npy").string(), r.data, r.shape);
  keeler::wire_binner<> wb(keeler::eccentric_grid<>(0.05, 0.0, 2.0, 14.0, 0.25), 200);
  wb.add(o.particles, gm_star);
  const auto d = wb.surface_density();
  keeler::write_npy((out / "profile.npy").string(), d, {d.size()});
  keeler::write_npy((out / "observed.npy").string(), o.observed, {o.observed.size() / 9, 9});
}

template <class Integrator>
outputs run(Integrator& integ, const keeler::particle_batch<>& start, double t1, double chunk, bool distributed,
            const fs::path& ckpt, int slow_ms, const std::vector<double>& obs_times) {
  outputs o;
  auto obs = keeler::observe_at(obs_times, [&](double t, const keeler::particle_batch<>& b) {
    const auto rows = keeler::batch_rows(b);
    for (std::size_t i = 0; i < b.size(); ++i) {
      o.observed.push_back(t);
      o.observed.insert(o.observed.end(), rows.data.begin() + std::ptrdiff_t(8 * i),
                        rows.data.begin() + std::ptrdiff_t(8 * i + 8));
    }
  });
  const keeler::checkpoint_plan<> plan{
      .dir = ckpt, .chunk = chunk, .fingerprint = {2026.0}, .on_chunk = [&](const keeler::chunk_report<>&) {
        if (slow_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(slow_ms));
      }};
  const auto r = distributed ? keeler::mpi::run_distributed(integ, start, 0.0, t1, plan, MPI_COMM_WORLD, obs)
                             : keeler::run_checkpointed(integ, start, 0.0, t1, plan, obs);
  o.particles = r.particles;
  o.removals = r.removals;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::cerr << "usage: mpi_ensemble serial|mpi wh|bs OUT CHECKPOINT [threads] [slow_ms]\n";
    return 2;
  }
  const std::string mode = argv[1], kind = argv[2];
  const fs::path out = argv[3], ckpt = argv[4];
  const unsigned threads = argc > 5 ? unsigned(std::atoi(argv[5])) : 1;
  const int slow_ms = argc > 6 ? std::atoi(argv[6]) : 0;
  const bool distributed = mode == "mpi";
  if (!distributed && mode != "serial") {
    std::cerr << "mpi_ensemble: mode " << mode << " must be serial or mpi\n";
    return 2;
  }
  std::optional<keeler::mpi::session> mpi;
  if (distributed) mpi.emplace(argc, argv);
  try {
    namespace c = keeler::constants;
    const double gm = c::G;  // the Sun
    const auto jupiter = keeler::state_from_elements(keeler::orbital_elements<>{5.2, 0.048, 0.02, 1.75, 0.26, 0.3},
                                                     gm + c::G * c::jupiter_mass);
    const auto saturn = keeler::state_from_elements(keeler::orbital_elements<>{9.55, 0.054, 0.04, 1.98, 1.6, 2.1},
                                                    gm + c::G * 0.2994 * c::jupiter_mass);
    outputs o;
    if (kind == "wh") {
      keeler::wisdom_holman wh(
          keeler::nbody_planets<>(gm, {{c::G * c::jupiter_mass, jupiter}, {c::G * 0.2994 * c::jupiter_mass, saturn}}),
          {.dt = 0.6, .threads = threads}, keeler::no_force{}, keeler::hill_or_distance(60.0));
      o = run(wh, belt(1201, 3.5, 12.0, gm, 7, {0.0}), 3000.0, 100.0, distributed, ckpt, slow_ms,
              {0.0, 1000.3, 2990.0});
    } else if (kind == "bs") {
      keeler::bulirsch_stoer bs(keeler::fixed_orbit_planets<>(gm, {{c::G * c::jupiter_mass, jupiter}}),
                                {.eps_rel = 1e-9, .threads = threads}, keeler::radiation_force<>{},
                                keeler::hill_or_distance(100.0));
      o = run(bs, belt(241, 4.0, 9.0, gm, 11, {0.0, 0.05, 0.2}), 300.0, 30.0, distributed, ckpt, slow_ms,
              {15.5, 150.0});
    } else {
      std::cerr << "mpi_ensemble: integrator " << kind << " must be wh or bs\n";
      return 2;
    }
    if (!distributed || keeler::mpi::rank() == 0) write(out, o, gm);
  } catch (const std::exception& e) {
    std::cerr << "mpi_ensemble: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
