// examples/fomalhaut/ranks.hpp — one process or many: the example's switch
// between running in this process (fomalhaut) and over the ranks of mpirun
// (fomalhaut_mpi, built with KEELER_FOMALHAUT_MPI), and the file writes that
// only rank 0 makes. Everything else in the example is the same for both.
#pragma once

#include <keeler/keeler.hpp>
#ifdef KEELER_FOMALHAUT_MPI
#include <keeler/parallel/mpi.hpp>
#endif

#include <filesystem>

namespace fomalhaut {

namespace fs = std::filesystem;

/// A chunked, checkpointed run from t0 to t1: in this process, or over the
/// ranks of mpirun (fomalhaut_mpi) with the results on every rank.
/// An observer, if given, sees the whole batch at its times (over MPI: on
/// rank 0 only).
template <class Integrator, class Observer = keeler::no_observer>
keeler::checkpointed_run<> run_chunks(Integrator& integ, const keeler::particle_batch<>& start, double t0, double t1,
                                      const keeler::checkpoint_plan<>& plan, Observer&& obs = Observer{}) {
#ifdef KEELER_FOMALHAUT_MPI
  return keeler::mpi::run_distributed(integ, start, t0, t1, plan, MPI_COMM_WORLD, obs,
                                      keeler::mpi::results::everywhere);
#else
  return keeler::run_checkpointed(integ, start, t0, t1, plan, obs);
#endif
}

/// True on the process that writes the files and prints (rank 0).
inline bool root() {
#ifdef KEELER_FOMALHAUT_MPI
  return keeler::mpi::rank() == 0;
#else
  return true;
#endif
}

/// Runs f (writing a file, removing a directory) on rank 0 only; the other
/// ranks wait for it, and if it throws every rank throws.
template <class F>
void on_root(F&& f) {
#ifdef KEELER_FOMALHAUT_MPI
  keeler::mpi::collectively(MPI_COMM_WORLD, [&] {
    if (root()) f();
  });
#else
  f();
#endif
}

// ---- files -----------------------------------------------------------------

/// Rows (id, x, y, z, vx, vy, vz, beta) in a .npy file (keeler::batch_rows).
inline void write_batch(const fs::path& path, const keeler::particle_batch<>& b) {
  const auto rows = keeler::batch_rows(b);
  on_root(
      [&] { keeler::write_npy(path.string(), rows.data, rows.shape); });  // a failure or a crash leaves the old file
}

inline keeler::particle_batch<> read_batch(const fs::path& path) {
  return keeler::batch_from_rows(keeler::read_npy<double>(path.string()));
}

}  // namespace fomalhaut
