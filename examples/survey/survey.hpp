// examples/survey/survey.hpp — a parameter survey of planet-belt models,
// each the first step of Chiang et al. (2009, Sec. 3.1.1) for one planet:
// a belt of test particles on the planet's forced orbits (or circular
// ones), a star and one planet integrated together with the Wisdom-Holman
// map, particles removed in the planet's Hill sphere or beyond r_max. The
// models are every combination of the config's planet masses, semimajor
// axes, eccentricities and seeds (survey.toml has the keys). Each model's
// files go to OUT/model_<k>/: checkpoint/ while it runs, then
// survivors.npy, removals.npy and result.csv (its summary row, written
// last: a model with a result.csv is done and is not run again).
#pragma once

#include "../common/config_file.hpp"

#include <keeler/keeler.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace survey {

namespace fs = std::filesystem;

struct settings {
  double m_star = 1.0;        ///< M_sun
  double r_star = 0.00465;    ///< au (the Sun's radius)
  std::size_t particles = 0;  ///< per model
  double a_min = 0, a_max = 0, i_max = 0;
  bool forced = true;  ///< e, varpi: the planet's forced values (eq. ll); false: circular
  double t_end = 0, dt = 0, chunk = 0, r_max = 0;
  unsigned threads = 1;
  std::vector<double> masses, a_pl, e_pl;  ///< M_J, au, -
  std::vector<double> seeds;
};

/// The settings of a config file; keeler::invalid_input naming the file,
/// the key and the rule for a missing, unknown or out-of-range value.
inline settings read_settings(const fs::path& file) {
  keeler_examples::config_file c(
      file, {"star.mass", "star.radius", "belt.particles", "belt.a_min", "belt.a_max", "belt.i_max", "belt.forced",
             "run.t_end", "run.dt", "run.chunk", "run.r_max", "run.threads", "grid.planet_mass", "grid.planet_a",
             "grid.planet_e", "grid.seed"});
  settings s;
  const double inf = HUGE_VAL;
  s.m_star = c.number("star.mass", 0, 1e3, "must be > 0 (M_sun)", std::nullopt, true);
  s.r_star = c.number("star.radius", 0, 1, "must be in (0, 1] (au)", 0.00465, true);
  s.particles = std::size_t(c.whole("belt.particles", 1, 1e8, "must be from 1 to 10^8"));
  s.a_min = c.number("belt.a_min", 0, inf, "must be > 0 (au)", std::nullopt, true);
  s.a_max = c.number("belt.a_max", s.a_min, inf, "must be > belt.a_min (au)", std::nullopt, true);
  s.i_max = c.number("belt.i_max", 0, std::numbers::pi / 2, "must be in [0, pi/2] (rad)", 0.0);
  s.forced = c.flag("belt.forced", true);
  s.t_end = c.number("run.t_end", 0, 1e11, "must be a number of years in (0, 1e11]", std::nullopt, true);
  s.dt = c.number("run.dt", 0, s.t_end, "must be a step in (0, run.t_end] (yr)", std::nullopt, true);
  s.chunk = c.number("run.chunk", 0, inf, "must be > 0 (yr per checkpoint)", s.t_end / 10, true);
  s.r_max = c.number("run.r_max", s.a_max, inf, "must be > belt.a_max (au)", 10 * s.a_max, true);
  s.threads = unsigned(c.whole("run.threads", 1, 4096, "must be from 1 to 4096", 1.0));
  s.masses = c.numbers("grid.planet_mass", 0, 1e3, "must be > 0 (M_J)", true);
  s.a_pl = c.numbers("grid.planet_a", 0, inf, "must be > 0 (au)", true);
  s.e_pl = c.numbers("grid.planet_e", 0, 0.999999, "must be in [0, 1)");
  s.seeds = c.numbers("grid.seed", 0, 0x1p53, "must be whole numbers from 0 to 2^53");
  for (std::size_t i = 0; i < s.seeds.size(); ++i)
    if (s.seeds[i] != std::floor(s.seeds[i])) {
      char v[40];
      std::snprintf(v, sizeof v, "%.10g", s.seeds[i]);
      throw keeler::invalid_input(file.string() + ": grid.seed[" + std::to_string(i) + "] = " + v +
                                  " must be a whole number");
    }
  return s;
}

/// One model of the survey.
struct model {
  std::size_t index = 0;
  double m_pl = 0, a_pl = 0, e_pl = 0;  ///< M_J, au, -
  std::uint64_t seed = 0;
};

/// Every combination, planet mass outermost, seed innermost.
inline std::vector<model> models(const settings& s) {
  std::vector<model> out;
  for (double m : s.masses)
    for (double a : s.a_pl)
      for (double e : s.e_pl)
        for (double seed : s.seeds) out.push_back({out.size(), m, a, e, std::uint64_t(seed)});
  return out;
}

inline std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

/// A value for a message (6 digits).
inline std::string show(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

inline const char* summary_header() {
  return "model,planet_mass_mj,planet_a,planet_e,seed,status,survivors,removed_hill,removed_far,"
         "survival_fraction,a_min_survivor,a_q05_survivor,chaotic_zone_coefficient,message";
}

/// The first columns of a model's row.
inline std::string row_start(const model& m) {
  return std::to_string(m.index) + "," + num(m.m_pl) + "," + num(m.a_pl) + "," + num(m.e_pl) + "," +
         std::to_string(m.seed) + ",";
}

/// The row of a model that failed: its message in quotes.
inline std::string failed_row(const model& m, std::string message) {
  std::replace(message.begin(), message.end(), '"', '\'');
  std::replace(message.begin(), message.end(), '\n', ' ');
  return row_start(m) + "failed,,,,,,,,\"" + message + "\"";
}

inline double gm_star(const settings& s) { return keeler::constants::G * s.m_star; }
inline double gm_planet(const model& m) { return keeler::constants::G * m.m_pl * keeler::constants::jupiter_mass; }

/// The model's belt (ids 0 .. N-1): a uniform in [a_min, a_max], i uniform in
/// [0, i_max], Omega and M uniform, e and varpi forced by the planet
/// (eq. ll of the paper: keeler::forced_eccentricity) or 0.
inline keeler::particle_batch<> belt(const settings& s, const model& m) {
  constexpr double two_pi = 2 * std::numbers::pi;
  std::mt19937_64 rng(m.seed);
  auto u = [&rng](double lo, double hi) { return keeler::uniform(rng, lo, hi); };
  keeler::particle_batch<> b;
  b.reserve(s.particles);
  for (std::size_t k = 0; k < s.particles; ++k) {
    const double a = u(s.a_min, s.a_max), inc = u(0, s.i_max), Omega = u(0, two_pi), M = u(0, two_pi);
    const double e = s.forced ? keeler::forced_eccentricity(m.a_pl, m.e_pl, a) : 0.0;
    const double omega = Omega > 0 ? two_pi - Omega : 0.0;  // varpi = 0, the planet's
    b.push_back(std::int64_t(k),
                keeler::state_from_elements(keeler::orbital_elements<>::from_mean_anomaly(a, e, inc, Omega, omega, M),
                                            gm_star(s)));
  }
  return b;
}

/// Refuses a model that cannot be run, naming the value and the rule.
inline void check_model(const settings& s, const model& m) {
  const std::string who = "model " + std::to_string(m.index) + ": ";
  const double q = m.a_pl * (1 - m.e_pl);
  if (q <= s.r_star)
    throw keeler::invalid_input(who + "the planet's periastron a (1 - e) = " + show(q) +
                                " au is inside the star (radius " + show(s.r_star) + " au)");
  const double period = 2 * std::numbers::pi * std::sqrt(std::pow(m.a_pl, 3) / (gm_star(s) + gm_planet(m)));
  if (s.dt > period / 10)
    throw keeler::invalid_input(who + "run.dt = " + show(s.dt) +
                                " yr must be at most a tenth of the planet's period (" + show(period) +
                                " yr) for the Wisdom-Holman map");
  if (m.a_pl * (1 + m.e_pl) >= s.a_min && m.a_pl * (1 - m.e_pl) <= s.a_max)
    throw keeler::invalid_input(who + "the planet's orbit (" + show(q) + " to " + show(m.a_pl * (1 + m.e_pl)) +
                                " au) must not cross the belt (" + show(s.a_min) + " to " + show(s.a_max) + " au)");
}

/// Everything a model's results depend on, as a line of result.csv.
inline std::string fingerprint(const settings& s, const model& m) {
  std::string f = "fingerprint";
  for (double v : {m.m_pl, m.a_pl, m.e_pl, double(m.seed), s.m_star, s.r_star, double(s.particles), s.a_min, s.a_max,
                   s.i_max, double(s.forced), s.t_end, s.dt, s.chunk, s.r_max})
    f.push_back(','), f.append(num(v));
  return f;
}

/// Runs model m (or reads it back if it is done) in out/model_<k>/ and
/// returns its summary row; throws if it cannot be run.
inline std::string run_model(const settings& s, const model& m, const fs::path& out) {
  const fs::path dir = out / ("model_" + std::to_string(m.index));
  if (fs::exists(dir / "result.csv")) {
    std::ifstream in(dir / "result.csv");
    std::string header, row, fp;
    std::getline(in, header), std::getline(in, row), std::getline(in, fp);
    if (header != summary_header() || row.empty() || fp != fingerprint(s, m))
      throw keeler::invalid_input("model " + std::to_string(m.index) + ": '" + dir.string() +
                                  "' holds the results of another survey or model: remove it or use another --out");
    return row;  // done: an earlier run's row
  }
  check_model(s, m);
  keeler::make_writable_directory(dir, "survey: model directory");
  const double chunk = std::max(1.0, std::round(s.chunk / s.dt)) * s.dt;  // whole steps per chunk
  const auto planet =
      keeler::state_from_elements(keeler::orbital_elements<>{m.a_pl, m.e_pl, 0, 0, 0, 0}, gm_star(s) + gm_planet(m));
  keeler::wisdom_holman wh(keeler::nbody_planets<>(gm_star(s), {{gm_planet(m), planet}}),
                           {.dt = s.dt, .threads = s.threads}, keeler::no_force{}, keeler::hill_or_distance(s.r_max));
  const auto run = keeler::run_checkpointed(
      wh, belt(s, m), 0.0, s.t_end,
      {.dir = dir / "checkpoint",
       .chunk = chunk,
       .fingerprint = {m.m_pl, m.a_pl, m.e_pl, double(m.seed), s.a_min, s.a_max, s.i_max, double(s.forced)}});
  const auto& p = run.particles;
  const auto rows = keeler::batch_rows(p);
  keeler::write_npy((dir / "survivors.npy").string(), rows.data, rows.shape);
  const auto rem = keeler::detail::removal_rows(run.removals);
  keeler::write_npy((dir / "removals.npy").string(), rem.data, rem.shape);

  std::size_t hill = 0, far = 0;
  for (const auto& r : run.removals) (r.cause == keeler::removal_cause::hill_sphere ? hill : far) += 1;
  std::vector<double> a;
  for (std::size_t i = 0; i < p.size(); ++i) a.push_back(keeler::elements_from_state(p.state(i), gm_star(s)).a);
  std::sort(a.begin(), a.end());
  const double a_min = a.empty() ? NAN : a.front();
  const double a_q05 = a.empty() ? NAN : a[std::size_t(0.05 * double(a.size() - 1))];
  const double mu = gm_planet(m) / gm_star(s);
  // The chaotic zone's width in units of mu^(2/7) a_pl (the paper's eq. mine).
  const double coefficient = (a_q05 - m.a_pl) / (std::pow(mu, 2.0 / 7.0) * m.a_pl);
  std::string row = row_start(m) + "ok," + std::to_string(p.size()) + "," + std::to_string(hill) + "," +
                    std::to_string(far) + "," + num(double(p.size()) / double(s.particles)) + "," + num(a_min) + "," +
                    num(a_q05) + "," + num(coefficient) + ",";
  keeler::replace_file((dir / "result.csv").string(), "survey: model result", [&](std::ostream& f) {
    f << summary_header() << "\n" << row << "\n" << fingerprint(s, m) << "\n";
  });
  return row;
}

/// OUT/summary.csv: one row per model, in model order.
inline void write_summary(const fs::path& out, const std::vector<std::string>& rows) {
  keeler::replace_file((out / "summary.csv").string(), "survey: summary", [&](std::ostream& f) {
    f << summary_header() << "\n";
    for (const auto& r : rows) f << r << "\n";
  });
}

}  // namespace survey
