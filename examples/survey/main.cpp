// The survey example: a grid of planet-belt models from a config file
// (survey.hpp has the model; examples/survey/*.toml are configs), run one
// after the other in one process, or — built as survey_mpi — shared out to
// the ranks of mpirun, each rank taking the next model when it is free
// (keeler::mpi::survey). Both write the same files.
//
//   survey CONFIG [--out DIR]
//   mpirun -np 4 survey_mpi CONFIG [--out DIR]
//
// Outputs: DIR/model_<k>/ per model (survivors.npy, removals.npy,
// result.csv) and DIR/summary.csv (one row per model in model order; a
// model that could not run has status "failed" and its message). A killed
// survey run again goes on: finished models are read back, the model that
// was running resumes from its checkpoint. Exit status: 0 when every model
// ran, 3 when some failed (the summary says which), 2 for a bad config or
// command line, 1 for a file that cannot be written.
#include "survey.hpp"

#ifdef KEELER_SURVEY_MPI
#include <keeler/parallel/mpi.hpp>
#endif

#include <CLI/CLI.hpp>

#include <chrono>
#include <iostream>

int main(int argc, char** argv) {
#ifdef KEELER_SURVEY_MPI
  keeler::mpi::session mpi(argc, argv);
  const bool root = keeler::mpi::rank() == 0;
#else
  const bool root = true;
#endif
  CLI::App app{"keeler survey: a grid of planet-belt models from a TOML config"};
  std::string config, out;
  app.add_option("config", config, "the survey's TOML file (examples/survey/*.toml)")->required();
  app.add_option("--out", out, "output directory (default: survey_out/<config's name>)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return root ? (app.exit(e) == 0 ? 0 : 2) : 2;
  }
  try {
    const auto s = survey::read_settings(config);
    if (out.empty()) out = (survey::fs::path("survey_out") / survey::fs::path(config).stem()).string();
#ifdef KEELER_SURVEY_MPI
    keeler::mpi::collectively(MPI_COMM_WORLD, [&] {
      if (root) keeler::make_writable_directory(out, "survey: output directory");
    });
#else
    keeler::make_writable_directory(out, "survey: output directory");
#endif
    const auto ms = survey::models(s);
    const auto run = [&](std::size_t k) { return survey::run_model(s, ms[k], out); };
    std::vector<std::string> rows;
    std::size_t failed = 0;
#ifdef KEELER_SURVEY_MPI
    const auto entries = keeler::mpi::survey(ms.size(), run);
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const auto& e = entries[k];
      std::cout << "model " << k << " (rank " << e.rank << ", " << e.seconds
                << " s): " << (e.ok ? "ok" : "failed: " + e.text) << "\n";
      rows.push_back(e.ok ? e.text : survey::failed_row(ms[k], e.text));
      failed += !e.ok;
    }
#else
    for (const auto& m : ms) {
      const auto w0 = std::chrono::steady_clock::now();
      try {
        rows.push_back(run(m.index));
        std::cout << "model " << m.index << " ("
                  << std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count() << " s): ok\n";
      } catch (const std::exception& e) {
        rows.push_back(survey::failed_row(m, e.what()));
        std::cout << "model " << m.index << ": failed: " << e.what() << "\n";
        ++failed;
      }
    }
#endif
    if (!root) return 0;
    survey::write_summary(out, rows);
    std::cout << ms.size() - failed << " of " << ms.size() << " models ran; summary: " << out << "/summary.csv\n";
    return failed ? 3 : 0;
  } catch (const keeler::invalid_input& e) {
    if (root) std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
}
