// examples/fomalhaut/command_line.hpp — the Fomalhaut program's command
// line (CLI11): a run's TOML file or a preset, and the options that override
// the file's values, each checked with a message that names it.
//
//   fomalhaut [RUN.toml | --preset paper|quick|calibrate|two_planets]
//             [--models 0.1,0.3] [--out DIR] [--threads N] [--particles N]
//             [--t-age YR] [--t-col YR] [--chunk YR] [--seed N]
//             [--e-pl table|rule] [--hill-check end|step]
//             [--experiments on|off] [--calibrate on|off] [--quiet]
#pragma once

#include "config.hpp"
#include "text.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

namespace fomalhaut {

/// A run as the command line asks for it.
struct options {
  std::string preset;  ///< the config's name (its file's stem)
  fs::path config;
  std::vector<model> models;
  fs::path out;
  settings s;
  bool calibrate = false;  ///< sec. 3.2.2's procedure: a_pl found for each model and seed (Table 1)
  calibration_options calibration;
};

/// The command line's values as given (empty: not given).
struct arguments {
  std::string config, preset, models, out, threads, particles, t_age, t_col, chunk, seed, e_pl, hill, experiments,
      calibrate;
  bool quiet = false;
};

// The value of option k as a number, or an error naming it.
inline double number(const std::string& k, const std::string& v) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (v.empty() || used != v.size() || !std::isfinite(x))
    throw keeler::invalid_input("fomalhaut: " + k + " = " + v + " must be a number");
  return x;
}

// The value of option k as a whole number in [lo, hi], or an error naming
// the value and the rule (a negative count must not wrap to 2^64 - 5).
inline std::uint64_t whole(const std::string& k, const std::string& v, double lo, double hi) {
  const double x = number(k, v);
  if (x != std::floor(x) || x < lo || x > hi)
    throw keeler::invalid_input("fomalhaut: " + k + " = " + v + " must be a whole number from " + fmt(lo, "%.0f") +
                                " to " + fmt(hi, "%.0f"));
  return std::uint64_t(x);
}

// The value of option k, one of two words.
inline bool either(const std::string& k, const std::string& v, const char* yes, const char* no) {
  if (v != yes && v != no) throw keeler::invalid_input("fomalhaut: " + k + " = " + v + " must be " + yes + " or " + no);
  return v == yes;
}

// The presets: the run files beside this program's source.
inline fs::path preset_file(const std::string& name) {
  const fs::path dir = KEELER_FOMALHAUT_CONFIG_DIR;
  fs::path f = dir / (name + ".toml");
  if (name.find('/') == std::string::npos && fs::exists(f)) return f;
  std::vector<std::string> names;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw keeler::invalid_input("fomalhaut: --preset = " + name + " must be one of " + list + " (the files " +
                              dir.string() + "/<preset>.toml)");
}

/// The arguments read by CLI11; --help prints the options and exits.
inline arguments read_arguments(int argc, char** argv) {
  CLI::App app{
      "The Fomalhaut example: Chiang et al. (2009), Steps 1-4 and sec. 3.3, for the models of a run's "
      "TOML file (examples/fomalhaut/*.toml)",
      "fomalhaut"};
  arguments a;
  app.add_option("config", a.config, "a run's TOML file (default: --preset paper)");
  app.add_option("--preset", a.preset,
                 "paper, quick (a minute's check) or calibrate: examples/fomalhaut/<preset>.toml");
  app.add_option("--models", a.models, "the models to run, by their first planet's mass (M_J), e.g. 0.3,1");
  app.add_option("--out", a.out, "output directory (default fomalhaut_out/<preset or file name>)");
  app.add_option("--threads", a.threads, "threads (default: the file's run.threads, else all cores)");
  app.add_option("--particles", a.particles, "parents at t = 0 (belt.particles)");
  app.add_option("--t-age", a.t_age, "Step 1's span, yr (parents.t_age)");
  app.add_option("--t-col", a.t_col, "Step 2's span, yr (grains.t_col)");
  app.add_option("--chunk", a.chunk, "yr per Step 1 checkpoint (parents.chunk)");
  app.add_option("--seed", a.seed, "the parents' random seed (run.seed)");
  app.add_option("--e-pl", a.e_pl, "table: the file's e of each first planet; rule: eq. (ll)'s");
  app.add_option("--hill-check", a.hill, "end: at step ends; step: along each step's track (parents.hill_check)");
  app.add_option("--experiments", a.experiments, "on|off: sec. 3.3's experiments (run.experiments)");
  app.add_option("--calibrate", a.calibrate, "on|off: find a_pl for a_half = edge.a_inner instead (run.calibrate)");
  app.add_flag("--quiet", a.quiet, "no progress lines");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
#ifdef KEELER_FOMALHAUT_MPI
    MPI_Finalize();  // std::exit skips the session's destructor
#endif
    std::exit(0);
  } catch (const CLI::ParseError& e) {
    throw keeler::invalid_input(std::string("fomalhaut: ") + e.what());
  }
  if (!a.config.empty() && !a.preset.empty())
    throw keeler::invalid_input("fomalhaut: give a run's file or --preset, not both");
  return a;
}

/// The models named by --models (masses of their first planets, comma-separated) among the file's.
inline std::vector<model> chosen_models(const std::string& list_text, const run_config& rc, const fs::path& config) {
  std::vector<model> chosen;
  std::stringstream ss(list_text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const double m = number("--models", item);
    bool found = false;
    for (const auto& x : rc.models)
      if (x.m_pl_mj == m) chosen.push_back(x), found = true;
    if (!found) {
      std::string list;
      for (const auto& x : rc.models) list += (list.empty() ? "" : ", ") + fmt(x.m_pl_mj, "%g");
      throw keeler::invalid_input("fomalhaut: --models value " + fmt(m, "%g") + " matches no model of " +
                                  config.string() + " (its first planets' masses: " + list + " M_J)");
    }
  }
  if (chosen.empty()) throw keeler::invalid_input("fomalhaut: --models must name at least one mass");
  return chosen;
}

/// The run: the file's values, overridden by the command line's.
inline options parse(int argc, char** argv) {
  const arguments a = read_arguments(argc, argv);
  options o;
  o.config = a.config.empty() ? preset_file(a.preset.empty() ? "paper" : a.preset) : fs::path(a.config);
  unsigned cores = std::max(1u, std::thread::hardware_concurrency());
#ifdef KEELER_FOMALHAUT_MPI
  cores = std::max(1u, cores / unsigned(keeler::mpi::size()));  // ranks x threads = cores (one node)
#endif
  auto rc = read_config(o.config, cores);
  o.preset = rc.name;
  o.s = rc.s;
  o.calibrate = rc.calibrate;
  o.calibration = rc.calibration;
  o.models = a.models.empty() ? rc.models : chosen_models(a.models, rc, o.config);
  if (!a.out.empty()) o.out = a.out;
  if (!a.threads.empty()) o.s.threads = unsigned(whole("--threads", a.threads, 1, 4096));
  if (!a.particles.empty()) o.s.particles = std::size_t(whole("--particles", a.particles, 1, 1e9));
  if (!a.seed.empty()) o.s.seed = whole("--seed", a.seed, 0, 0x1p53);  // every integer up to 2^53 is exact
  for (auto [name, text, value] : {std::tuple{"--t-age", &a.t_age, &o.s.t_age},
                                   {"--t-col", &a.t_col, &o.s.t_col},
                                   {"--chunk", &a.chunk, &o.s.chunk}})
    if (!text->empty()) {
      *value = number(name, *text);
      if (!(*value > 0))
        throw keeler::invalid_input(std::string("fomalhaut: ") + name + " = " + fmt(*value, "%g") +
                                    " must be > 0 (yr)");
    }
  if (!a.hill.empty()) o.s.hill_within_step = either("--hill-check", a.hill, "step", "end");
  if (!a.experiments.empty()) o.s.experiments = either("--experiments", a.experiments, "on", "off");
  if (!a.calibrate.empty()) o.calibrate = either("--calibrate", a.calibrate, "on", "off");
  if (!a.e_pl.empty()) o.s.use_table_e_pl = either("--e-pl", a.e_pl, "table", "rule");
  o.s.progress = !a.quiet;
  if (o.out.empty()) o.out = fs::path("fomalhaut_out") / o.preset;
  return o;
}

}  // namespace fomalhaut
