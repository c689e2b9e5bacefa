// The Fomalhaut example: Chiang et al. (2009), Section 3.1, Steps 1-4, and
// the experiments of sec. 3.3, for the models of a run's TOML file
// (config.hpp reads it; fomalhaut.hpp has the procedure).
//
//   fomalhaut [RUN.toml | --preset paper|quick|calibrate|two_planets]
//             [--models 0.1,0.3] [--out DIR] [--threads N] [--particles N]
//             [--t-age YR] [--t-col YR] [--chunk YR] [--seed N]
//             [--e-pl table|rule] [--hill-check end|step]
//             [--experiments on|off] [--calibrate on|off] [--quiet]
//
// A preset is examples/fomalhaut/<preset>.toml; the options override the
// file's values. paper (default): 10^4 parents over 10^8 yr, grains over
// 10^5 yr, all five models of Table 1 and sec. 3.3's experiments. quick:
// the 1 M_J model with 2000 parents over 10^6 yr and grains over 10^4 yr, a
// minute's check of the pipeline (its numbers are not the paper's: 10^6 yr
// does not clear the chaotic zone). calibrate: a_pl found for each model so
// that tau's half maximum is at 133 au (sec. 3.2.2). Finished work is kept
// in DIR (default fomalhaut_out/<preset or file name>): Step 1 checkpoints
// every chunk, Step 2 every tenth of t_col; a rerun goes on from there.
// Outputs per model (DIR/<model name>, M<mass> by default): parents.npy and
// grains_beta<b>.npy (rows id, x, y, z, vx, vy, vz, beta, heliocentric au,
// au/yr), profiles.csv (a, N_beta per beta, tau, K05), parents_averaged.csv
// (time-averaged a, inclinations) and resonances.csv (the planet's
// resonances and the parents there); for all models DIR/summary.csv and
// DIR/report.md (ours beside Table 1 and the paper's text), or for a
// calibration DIR/calibration.csv and DIR/calibration.md. plots.py draws
// the figures from them.
#include "config.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <thread>
#include <tuple>

namespace {

using namespace fomalhaut;

struct options {
  std::string preset;  ///< the config's name (its file's stem)
  fs::path config;
  std::vector<model> models;
  fs::path out;
  settings s;
  bool calibrate = false;  ///< sec. 3.2.2's procedure: a_pl found for each model and seed (Table 1)
  calibration_options calibration;
};

std::string fmt(double v, const char* f = "%.4g") {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// The value of option k as a number, or an error naming it.
double number(const std::string& k, const std::string& v) {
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
std::uint64_t whole(const std::string& k, const std::string& v, double lo, double hi) {
  const double x = number(k, v);
  if (x != std::floor(x) || x < lo || x > hi)
    throw keeler::invalid_input("fomalhaut: " + k + " = " + v + " must be a whole number from " +
                                fmt(lo, "%.0f") + " to " + fmt(hi, "%.0f"));
  return std::uint64_t(x);
}

// The value of option k, one of two words.
bool either(const std::string& k, const std::string& v, const char* yes, const char* no) {
  if (v != yes && v != no) throw keeler::invalid_input("fomalhaut: " + k + " = " + v + " must be " + yes + " or " + no);
  return v == yes;
}

// The presets: the run files beside this program's source.
fs::path preset_file(const std::string& name) {
  const fs::path dir = KEELER_FOMALHAUT_CONFIG_DIR;
  const fs::path f = dir / (name + ".toml");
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

options parse(int argc, char** argv) {
  CLI::App app{"The Fomalhaut example: Chiang et al. (2009), Steps 1-4 and sec. 3.3, for the models of a run's "
               "TOML file (examples/fomalhaut/*.toml)",
               "fomalhaut"};
  std::string config, preset, models, out, threads, particles, t_age, t_col, chunk, seed, e_pl, hill, experiments,
      calibrate;
  bool quiet = false;
  app.add_option("config", config, "a run's TOML file (default: --preset paper)");
  app.add_option("--preset", preset, "paper, quick (a minute's check) or calibrate: examples/fomalhaut/<preset>.toml");
  app.add_option("--models", models, "the models to run, by their first planet's mass (M_J), e.g. 0.3,1");
  app.add_option("--out", out, "output directory (default fomalhaut_out/<preset or file name>)");
  app.add_option("--threads", threads, "threads (default: the file's run.threads, else all cores)");
  app.add_option("--particles", particles, "parents at t = 0 (belt.particles)");
  app.add_option("--t-age", t_age, "Step 1's span, yr (parents.t_age)");
  app.add_option("--t-col", t_col, "Step 2's span, yr (grains.t_col)");
  app.add_option("--chunk", chunk, "yr per Step 1 checkpoint (parents.chunk)");
  app.add_option("--seed", seed, "the parents' random seed (run.seed)");
  app.add_option("--e-pl", e_pl, "table: the file's e of each first planet; rule: eq. (ll)'s");
  app.add_option("--hill-check", hill, "end: at step ends; step: along each step's track (parents.hill_check)");
  app.add_option("--experiments", experiments, "on|off: sec. 3.3's experiments (run.experiments)");
  app.add_option("--calibrate", calibrate, "on|off: find a_pl for a_half = edge.a_inner instead (run.calibrate)");
  app.add_flag("--quiet", quiet, "no progress lines");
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
  if (!config.empty() && !preset.empty())
    throw keeler::invalid_input("fomalhaut: give a run's file or --preset, not both");
  options o;
  o.config = config.empty() ? preset_file(preset.empty() ? "paper" : preset) : fs::path(config);
  unsigned cores = std::max(1u, std::thread::hardware_concurrency());
#ifdef KEELER_FOMALHAUT_MPI
  cores = std::max(1u, cores / unsigned(keeler::mpi::size()));  // ranks x threads = cores (one node)
#endif
  auto rc = read_config(o.config, cores);
  o.preset = rc.name;
  o.s = rc.s;
  o.calibrate = rc.calibrate;
  o.calibration = rc.calibration;
  o.models = rc.models;
  if (!models.empty()) {
    std::vector<model> chosen;
    std::stringstream ss(models);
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
                                    o.config.string() + " (its first planets' masses: " + list + " M_J)");
      }
    }
    if (chosen.empty()) throw keeler::invalid_input("fomalhaut: --models must name at least one mass");
    o.models = chosen;
  }
  if (!out.empty()) o.out = out;
  if (!threads.empty()) o.s.threads = unsigned(whole("--threads", threads, 1, 4096));
  if (!particles.empty()) o.s.particles = std::size_t(whole("--particles", particles, 1, 1e9));
  if (!seed.empty()) o.s.seed = whole("--seed", seed, 0, 0x1p53);  // every integer up to 2^53 is exact
  for (auto [name, text, value] : {std::tuple{"--t-age", &t_age, &o.s.t_age}, {"--t-col", &t_col, &o.s.t_col},
                                   {"--chunk", &chunk, &o.s.chunk}})
    if (!text->empty()) {
      *value = number(name, *text);
      if (!(*value > 0))
        throw keeler::invalid_input(std::string("fomalhaut: ") + name + " = " + fmt(*value, "%g") + " must be > 0 (yr)");
    }
  if (!hill.empty()) o.s.hill_within_step = either("--hill-check", hill, "step", "end");
  if (!experiments.empty()) o.s.experiments = either("--experiments", experiments, "on", "off");
  if (!calibrate.empty()) o.calibrate = either("--calibrate", calibrate, "on", "off");
  if (!e_pl.empty()) o.s.use_table_e_pl = either("--e-pl", e_pl, "table", "rule");
  o.s.progress = !quiet;
  if (o.out.empty()) o.out = fs::path("fomalhaut_out") / o.preset;
  return o;
}


double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct model_result {
  model m;
  double e_pl_used = 0, e_pl_rule = 0;
  std::size_t survivors = 0;
  std::vector<std::size_t> grains;  // per beta of settings::betas
  edge_measures edge;
  double inclination_raised = 0;  // fraction of parents with i - i0 > 0.0025
  double zone_edge = 0;           // a_pl (1 + 2 mu^(2/7)), the chaotic zone's edge (Fig. 5's caption)
  double inside_zone = 0;         // fraction of survivors with <a> inside it
  std::size_t near_edge = 0;      // survivors with <a> in 132-133.1 au (sec. 3.2.2)
  double near_edge_raised = 0;    // the fraction of those with i - i0 > 0.0025 (paper: 10% for 1 M_J)
  std::vector<resonance_count> resonances;  // exterior resonances beyond the zone's edge (Fig. 5)
  double free_e_median = 0, free_e_q90 = 0;  // |e - e_forced(<a>)| of the belt's survivors at t_age (Fig. 6)
  double free_e_inner = 0, free_e_outer = 0;  // medians for <a> in 134-136 and 138-140 au
  std::size_t belt_survivors = 0;             // survivors with <a> < 150 au
  double aligned_15 = 0;                      // the fraction of those with |varpi| <= 15 deg
  double e_max = 0, e_forced_at_e_max = 0;    // the largest e of those at t_age, and e_forced at its <a>
  double tau_width = 0;                       // tau's inner edge, 10% to 90% of its peak (au)
  // Sec. 3.3.3 (circular parents only): the conjunctions with the planet
  // over the window of the 7:6 parents at high e (e >= conj_e), where they
  // happen (|f| from periastron) and how far apart the bodies are then.
  std::size_t conj_count = 0, conj_parents = 0;
  double conj_e = NAN, conj_near_peri = NAN, conj_median_f = NAN, conj_median_sep = NAN, conj_min_sep = NAN;
  double conj_min_sep_all = NAN;  // the closest conjunction of any survivor (au)
  std::vector<keeler::beta_profile<double>> profiles;  // N_beta (Step 3)
  std::vector<double> tau;                              // normalized to its peak
  // Sec. 3.3.1 (Fig. 8): the parents' own surface density at t_age, all of
  // them and those with <a> below fig8_cut (NaN: no cut for this model).
  keeler::profile_measures<> parents_edge, parents_cut_edge;
  double parents_width = 0, parents_cut_width = NAN, a_cut = NAN;
  std::size_t parents_cut = 0;
  // Sec. 3.3.2 (Fig. 9), 1 M_J only: per beta (0.2, 0.4) and t_col factor,
  // the largest difference of the peak-normalized profile from the one at
  // t_col, the half-maximum radius, the grains' mean a and the mean a that
  // the orbit-averaged PR drag predicts from the t_col grains; Step 2's
  // profile reproduced bit for bit by the leg to t_col; the gradual release.
  bool experiments = false;
  tcol_result tcol;
  std::vector<std::vector<double>> tcol_largest_difference, tcol_a_half;
  bool tcol_matches_step2 = false;
  double gradual_largest_difference = 0, gradual_a_half = 0, single_a_half = 0;
  double t_experiments = 0;
  double t_step1 = 0, t_step2 = 0;
};

// The peak-normalized profile.
std::vector<double> normalized(std::vector<double> f) {
  const double peak = *std::max_element(f.begin(), f.end());
  if (peak > 0)
    for (double& x : f) x /= peak;
  return f;
}
double largest_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  const auto na = normalized(a), nb = normalized(b);
  for (std::size_t i = 0; i < na.size(); ++i) d = std::max(d, std::abs(na[i] - nb[i]));
  return d;
}

// Sec. 3.3.2's experiments (Fig. 9) for one model: t_col varied for beta =
// 0.2 and 0.4, and the gradual release of beta = 0.2 grains.
void run_experiments(model_result& r, const settings& s, const fs::path& dir, const step1_result& s1,
                     const std::vector<keeler::beta_profile<double>>& step2_profiles) {
  const auto t0 = std::chrono::steady_clock::now();
  r.experiments = true;
  const std::vector<double> exp_betas = {0.2, 0.4};
  std::vector<double> t_cols;
  for (double f : s.tcol_factors) t_cols.push_back(f * s.t_col);
  std::sort(t_cols.begin(), t_cols.end());
  const auto standard = std::size_t(std::find(t_cols.begin(), t_cols.end(), s.t_col) - t_cols.begin());
  if (standard == t_cols.size()) throw keeler::invalid_input("fomalhaut: tcol_factors must contain 1 (Step 2's t_col)");
  r.tcol = tcol_experiment(s, s1.survivors, s1.planets, exp_betas, t_cols, dir / "tcol");
  const auto g = grid(s);
  for (std::size_t b = 0; b < exp_betas.size(); ++b) {
    r.tcol_largest_difference.emplace_back();
    r.tcol_a_half.emplace_back();
    for (std::size_t k = 0; k < t_cols.size(); ++k) {
      r.tcol_largest_difference.back().push_back(largest_difference(r.tcol.density[b][k], r.tcol.density[b][standard]));
      r.tcol_a_half.back().push_back(keeler::measure_profile(g, r.tcol.density[b][k]).a_half);
    }
  }
  // Step 2's beta = 0.2 profile, from the same chunks: the same bits.
  for (const auto& p : step2_profiles)
    if (p.beta == 0.2) r.tcol_matches_step2 = p.density == r.tcol.density[0][standard];
  const auto releases = gradual_release(s, s1.survivors, s1.planets, 0.2, s.releases, dir / "gradual");
  std::vector<double> sum(g.size(), 0.0);
  for (const auto& f : releases)
    for (std::size_t i = 0; i < g.size(); ++i) sum[i] += f[i];
  r.gradual_largest_difference = largest_difference(sum, releases[0]);
  r.gradual_a_half = keeler::measure_profile(g, sum).a_half;
  r.single_a_half = keeler::measure_profile(g, releases[0]).a_half;
  keeler::csv_table t;
  t.names = {"a"};
  for (double b : exp_betas)
    for (double tc : t_cols) t.names.push_back(fmt(b, "N_beta%g") + fmt(tc, "_t%g"));
  t.names.push_back("N_beta0.2_single");
  t.names.push_back("N_beta0.2_gradual");
  t.columns.assign(t.names.size(), {});
  for (std::size_t i = 0; i < g.size(); ++i) {
    std::size_t q = 0;
    t.columns[q++].push_back(g.centre(i));
    for (std::size_t b = 0; b < exp_betas.size(); ++b)
      for (std::size_t k = 0; k < t_cols.size(); ++k) t.columns[q++].push_back(r.tcol.density[b][k][i]);
    t.columns[q++].push_back(releases[0][i]);
    t.columns[q++].push_back(sum[i]);
  }
  on_root([&] { keeler::write_csv((dir / "tcol_profiles.csv").string(), t); });
  r.t_experiments = seconds_since(t0);
  std::cout << "Sec. 3.3.2: t_col x " << s.tcol_factors.size() << " and " << s.releases << " releases ("
            << fmt(r.t_experiments, "%.1f") << " s)\n";
}

model_result run_model(const model& m, const settings& s, const fs::path& dir) {
  model_result r;
  r.m = m;
  r.e_pl_used = e_pl(m, s);
  r.e_pl_rule = e_pl_from_rule(m, s);
  std::cout << "\n== " << model_name(m) << ": " << m.m_pl_mj << " M_J, a_pl = " << m.a_pl << " au, e_pl = " << r.e_pl_used
            << (s.use_table_e_pl ? "" : " (eq. ll rule)");
  for (const auto& p : m.others) std::cout << "; and " << p.m_mj << " M_J at " << p.a << " au, e = " << p.e;
  std::cout
            << (s.circular_parents ? ", parents on circular orbits (sec. 3.3.3)" : "") << "\n";
  // Step 1.
  auto t0 = std::chrono::steady_clock::now();
  const auto s1 = run_step1(m, s, dir, std::size_t(-1), /*progress=*/true);
  r.t_step1 = seconds_since(t0);
  r.survivors = s1.survivors.size();
  write_batch(dir / "parents.npy", s1.survivors);
  if (s1.chunks_run > 0)  // new parents: earlier grains are stale
    on_root([&] {
      fs::remove_all(dir / "step2");
      fs::remove(dir / "grains_beta0.1_t10000.npy");
      fs::remove(dir / "trajectory_beta0.1.npy");
    });
  std::cout << "Step 1: " << r.survivors << " of " << s.particles << " parents stable after " << s1.t
            << " yr (" << fmt(r.t_step1, "%.1f") << " s" << (s1.chunks_run == 0 ? ", from checkpoint" : "")
            << ")\n";
  {
    // Inclination changes (Fig. 7) and time-averaged semimajor axes (Fig. 5).
    std::vector<double> inc0;
    const auto start = parents_start(m, s, &inc0);
    write_batch(dir / "parents_start.npy", start);  // t = 0, for Fig. 6
    std::vector<conjunction> conj;
    const auto mean_a = time_averaged_a(s, s1, s.circular_parents ? &conj : nullptr);
    const double mu = gm_planet(m) / gm_star(s);
    r.zone_edge = m.a_pl * (1 + 2 * std::pow(mu, 2.0 / 7.0));
    keeler::csv_table avg;
    avg.names = {"id", "a_mean", "a", "e", "inc0", "inc", "delta_i"};
    avg.columns.assign(avg.names.size(), {});
    // Free eccentricities (Fig. 6): |e - e_forced(<a>)| (forced along varpi =
    // 0, eq. ll), and the apsidal angles about the planet's (varpi = 0), of
    // the belt's survivors (<a> < 150 au: the few scattered far out, with
    // large e, would dominate a mean); medians overall and in two bands of
    // <a>, to tell a dispersion that grows with M_pl from selection by survival.
    std::vector<double> all, inner, outer;
    std::size_t raised = 0, inside = 0, near = 0, near_raised = 0, aligned = 0;
    const forced_field forced_of(m, s);
    for (std::size_t i = 0; i < s1.survivors.size(); ++i) {
      const auto el = keeler::elements_from_state(s1.survivors.state(i), gm_star(s));
      const double i0 = inc0[std::size_t(s1.survivors.id(i))], di = el.inc - i0;
      raised += di > 0.0025;
      inside += mean_a[i] < r.zone_edge;
      if (mean_a[i] >= 132.0 && mean_a[i] <= 133.1) near += 1, near_raised += di > 0.0025;
      const double row[] = {double(s1.survivors.id(i)), mean_a[i], el.a, el.e, i0, el.inc, di};
      for (std::size_t q = 0; q < avg.names.size(); ++q) avg.columns[q].push_back(row[q]);
      if (!(mean_a[i] < 150)) continue;
      const double varpi = std::remainder(el.Omega + el.omega, 2 * std::numbers::pi);
      const auto forced = forced_of(mean_a[i]);
      const double ef = forced.e;
      const double free = std::hypot(el.e * std::cos(varpi) - ef * std::cos(forced.varpi),
                                     el.e * std::sin(varpi) - ef * std::sin(forced.varpi));
      all.push_back(free);
      if (mean_a[i] >= 134 && mean_a[i] < 136) inner.push_back(free);
      if (mean_a[i] >= 138 && mean_a[i] < 140) outer.push_back(free);
      aligned += std::abs(std::remainder(varpi - forced.varpi, 2 * std::numbers::pi)) <= 15 * std::numbers::pi / 180;
      if (el.e > r.e_max) r.e_max = el.e, r.e_forced_at_e_max = ef;
    }
    const auto quantile = [](std::vector<double> v, double q) {
      if (v.empty()) return double(NAN);
      std::sort(v.begin(), v.end());
      return v[std::size_t(q * double(v.size() - 1))];
    };
    r.free_e_median = quantile(all, 0.5), r.free_e_q90 = quantile(all, 0.9);
    r.free_e_inner = quantile(inner, 0.5), r.free_e_outer = quantile(outer, 0.5);
    r.belt_survivors = all.size();
    r.aligned_15 = all.empty() ? 0.0 : double(aligned) / double(all.size());
    r.inclination_raised = r.survivors ? double(raised) / double(r.survivors) : 0.0;
    r.inside_zone = r.survivors ? double(inside) / double(r.survivors) : 0.0;
    r.near_edge = near;
    r.near_edge_raised = near ? double(near_raised) / double(near) : 0.0;
    r.resonances = resonance_counts(m, s, mean_a, m.a_min, 160.0);  // empty bins inside the zone expect nothing
    if (!conj.empty()) {
      // The paper's case: a 7:6 parent (a = 128 au) at its largest e
      // (2 e_forced ~ 0.22): conjunctions "never occur at periastron ...
      // at apoapse, when the bodies are well separated by about 27 AU".
      const double a76 = resonance_a(m, s, 7, 6);
      r.conj_e = 0.8 * 2 * forced_of(a76).e;
      std::vector<double> f, sep;
      std::vector<char> seen(s1.survivors.size(), 0);
      keeler::csv_table ct;
      ct.names = {"id", "a_mean", "t", "e", "f", "separation"};
      ct.columns.assign(ct.names.size(), {});
      for (const auto& c : conj) {
        for (std::size_t q = 0; const double v : {double(s1.survivors.id(c.parent)), mean_a[c.parent], c.t, c.e, c.f, c.separation})
          ct.columns[q++].push_back(v);
        r.conj_min_sep_all = std::isnan(r.conj_min_sep_all) ? c.separation : std::min(r.conj_min_sep_all, c.separation);
        if (std::abs(mean_a[c.parent] - a76) > 0.15 || c.e < r.conj_e) continue;
        f.push_back(std::abs(c.f)), sep.push_back(c.separation);
        r.conj_parents += !seen[c.parent], seen[c.parent] = 1;
      }
      on_root([&] { keeler::write_csv((dir / "conjunctions.csv").string(), ct); });
      r.conj_count = f.size();
      if (!f.empty()) {
        std::size_t near = 0;
        for (double x : f) near += x < std::numbers::pi / 4;
        r.conj_near_peri = double(near) / double(f.size());
        std::sort(f.begin(), f.end());
        std::sort(sep.begin(), sep.end());
        r.conj_median_f = f[f.size() / 2], r.conj_median_sep = sep[sep.size() / 2], r.conj_min_sep = sep.front();
      }
    }
    keeler::csv_table res;
    res.names = {"p", "q", "a", "count", "expected"};
    res.columns.assign(res.names.size(), {});
    for (const auto& x : r.resonances)
      for (std::size_t q = 0; const double v : {double(x.p), double(x.q), x.a, x.count, x.expected})
        res.columns[q++].push_back(v);
    on_root([&] {
      keeler::write_csv((dir / "parents_averaged.csv").string(), avg);
      keeler::write_csv((dir / "resonances.csv").string(), res);
    });
    // Fig. 8: the parents' surface density, all and with <a> < the cut.
    keeler::particle_batch<> cut;
    r.a_cut = m.fig8_cut;
    for (std::size_t i = 0; i < s1.survivors.size(); ++i)
      if (mean_a[i] < r.a_cut) cut.push_back(s1.survivors, i);
    r.parents_cut = cut.size();
    const auto g = grid(s);
    keeler::csv_table pp;
    pp.names = {"a", "N_parents", "N_parents_cut"};
    pp.columns.assign(3, {});
    if (!s1.survivors.empty()) {
      const auto all_density = surface_density(s, s1.survivors);
      const auto cut_density = cut.empty() ? std::vector<double>(g.size(), 0.0) : surface_density(s, cut);
      r.parents_edge = keeler::measure_profile(g, all_density);
      r.parents_width = rise_width(g, all_density);
      if (!cut.empty()) r.parents_cut_edge = keeler::measure_profile(g, cut_density), r.parents_cut_width = rise_width(g, cut_density);
      for (std::size_t i = 0; i < g.size(); ++i)
        for (std::size_t q = 0; const double v : {g.centre(i), all_density[i], cut_density[i]}) pp.columns[q++].push_back(v);
    }
    on_root([&] { keeler::write_csv((dir / "parents_profile.csv").string(), pp); });
  }
  // Steps 2 and 3: all beta in one run, then each beta's wires.
  t0 = std::chrono::steady_clock::now();
  // Fig. 6 wants the beta = 0.1 grains observed from their release on: a
  // Step 2 whose observations are not on the disk is run again from the start.
  grain_record rec;
  const fs::path snap_file = dir / "grains_beta0.1_t10000.npy", traj_file = dir / "trajectory_beta0.1.npy";
  if (!fs::exists(snap_file) || !fs::exists(traj_file)) on_root([&] { fs::remove_all(dir / "step2"); });
  const auto& betas = s.betas;
  const auto all_grains = run_step2(s, s1.survivors, s1.planets, betas, dir, nullptr, &rec);
  on_root([&] {  // on every rank (a collective); the record is filled on rank 0, and only if Step 2 was computed
    if (rec.trajectory.empty()) return;
    const auto rows = keeler::batch_rows(rec.snapshot);
    keeler::write_npy(snap_file.string(), rows.data, rows.shape);
    keeler::write_npy(traj_file.string(), rec.trajectory, {rec.trajectory.size() / 9, 9});
  });
  std::vector<keeler::beta_profile<double>> profiles;
  for (std::size_t k = 0; k < betas.size(); ++k) {
    const double beta = betas[k];
    const auto grains = grains_of(all_grains, k);
    write_batch(dir / fmt(beta, "grains_beta%g.npy"), grains);
    r.grains.push_back(grains.size());
    profiles.push_back({beta, surface_density(s, grains)});
  }
  r.t_step2 = seconds_since(t0);
  std::cout << "Step 2: grains left after " << s.t_col << " yr per beta:";
  for (const auto n : r.grains) std::cout << " " << n;
  std::cout << " (" << fmt(r.t_step2, "%.1f") << " s)\n";
  const auto tau = keeler::optical_depth(profiles, s.q);
  // Step 4.
  r.edge = measure_edge(m, s, tau);
  r.tau_width = rise_width(grid(s), tau);
  r.profiles = profiles;
  r.tau = normalized(tau);
  std::cout << "Step 4: half-maximum radius " << fmt(r.edge.tau.a_half, "%.2f") << " au (edge.a_inner, K05's for Fomalhaut: "
            << s.a_inner_k05 << "), peak at " << fmt(r.edge.tau.a_peak, "%.2f") << " au, delta = "
            << fmt(r.edge.tau.delta, "%.3f") << ", (a_half - a_pl) / (mu^(2/7) a_pl) = "
            << fmt(r.edge.coefficient, "%.3f") << ", " << fmt(r.edge.hill_separation, "%.2f") << " R_H\n";
  // profiles.csv
  const auto g = grid(s);
  const auto k05 = keeler::k05_profile(g, s.a_inner_k05);
  keeler::csv_table t;
  t.names.push_back("a");
  for (double b : betas) t.names.push_back(fmt(b, "N_beta%g"));
  t.names.push_back("tau");
  t.names.push_back("k05");
  t.columns.assign(t.names.size(), {});
  const double tau_peak = r.edge.tau.peak;
  for (std::size_t i = 0; i < g.size(); ++i) {
    t.columns[0].push_back(g.centre(i));
    for (std::size_t k = 0; k < betas.size(); ++k) t.columns[k + 1].push_back(profiles[k].density[i]);
    t.columns[betas.size() + 1].push_back(tau[i] / tau_peak);
    t.columns[betas.size() + 2].push_back(k05[i]);
  }
  on_root([&] { keeler::write_csv((dir / "profiles.csv").string(), t); });
  on_root([&] {  // the planet at t_age (the frame of Figs. 1, 4 and 11)
    keeler::csv_table pl;
    pl.names = {"x", "y", "z", "vx", "vy", "vz"};
    for (double v : {s1.planet.r.x(), s1.planet.r.y(), s1.planet.r.z(), s1.planet.v.x(), s1.planet.v.y(), s1.planet.v.z()})
      pl.columns.push_back({v});
    keeler::write_csv((dir / "planet.csv").string(), pl);
  });
  if (s.experiments && !s.circular_parents && m.tcol && !s.tcol_factors.empty() && s.releases > 0 && r.survivors > 0)
    run_experiments(r, s, dir, s1, profiles);
  return r;
}

void write_summary(const fs::path& out, const options& o, const std::vector<model_result>& rs,
                   const std::optional<model_result>& resonant) {
  keeler::csv_table t;
  t.names = {"m_pl_mj", "a_pl", "e_pl_used", "e_pl_table", "e_pl_rule", "survivors", "survivors_paper"};
  const auto& betas = o.s.betas;
  for (double b : betas) t.names.push_back(fmt(b, "grains_beta%g"));
  for (const char* n : {"a_half", "a_peak", "delta", "coefficient", "hill_separation", "apocentre",
                        "inclination_raised", "seconds_step1", "seconds_step2"})
    t.names.push_back(n);
  t.columns.assign(t.names.size(), {});
  for (const auto& r : rs) {
    std::vector<double> row = {r.m.m_pl_mj, r.m.a_pl, r.e_pl_used, r.m.e_pl_table, r.e_pl_rule,
                               double(r.survivors), double(r.m.survivors_paper)};
    for (auto n : r.grains) row.push_back(double(n));
    for (double v : {r.edge.tau.a_half, r.edge.tau.a_peak, r.edge.tau.delta, r.edge.coefficient,
                     r.edge.hill_separation, r.edge.apocentre, r.inclination_raised, r.t_step1, r.t_step2})
      row.push_back(v);
    for (std::size_t q = 0; q < row.size(); ++q) t.columns[q].push_back(row[q]);
  }
  keeler::write_csv((out / "summary.csv").string(), t);

  std::ostringstream md;
  md << "# Fomalhaut: Chiang et al. (2009), Steps 1-4, run `" << o.preset << "` (" << o.config.lexically_proximate(fs::current_path()).string() << ")\n\n"
     << "N_tp(0) = " << o.s.particles << ", t_age = " << o.s.t_age << " yr, t_col = " << o.s.t_col
     << " yr, dt = " << fmt(o.s.dt / keeler::constants::day, "%g") << " d, BS eps = " << o.s.eps << ", seed " << o.s.seed << ", e_pl from "
     << (o.s.use_table_e_pl ? "the run's file (Table 1 for the paper)" : "eq. (ll)'s rule") << ", Hill sphere checked "
     << (o.s.hill_within_step ? "along each step's track" : "at step ends") << ".\n\n";
  md << "Models (their output directories):";
  for (const auto& r : rs) {
    md << " `" << model_name(r.m) << "` (" << r.m.m_pl_mj << " M_J at " << r.m.a_pl << " au, e " << r.e_pl_used;
    for (const auto& p : r.m.others) md << "; " << p.m_mj << " M_J at " << p.a << " au, e " << p.e << ", varpi " << p.varpi;
    md << ")" << (&r == &rs.back() ? ".\n\n" : ",");
  }
  if (o.s.particles != 10000 || o.s.t_age != 1e8 || o.s.t_col != 1e5)
    md << "**Not the paper's setup** (10^4 parents, 10^8 yr, t_col = 10^5 yr): the counts and edges below "
          "are not comparable with Table 1's.\n\n";
  md
     << "| M_pl (M_J) | a_pl (au) | e_pl Table 1 | e_pl eq. (ll) | stable parents, paper | ours |"
        " grains per beta 0 ... 0.4, paper | ours |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rs) {
    md << "| " << r.m.m_pl_mj << " | " << r.m.a_pl << " | " << r.m.e_pl_table << " | " << fmt(r.e_pl_rule, "%.4f")
       << " | " << (r.m.survivors_paper >= 0 ? std::to_string(r.m.survivors_paper) : std::string("—")) << " | "
       << r.survivors << " | ";
    for (std::size_t k = 0; k < r.m.grains_paper.size(); ++k) md << (k ? ", " : "") << r.m.grains_paper[k];
    if (r.m.grains_paper.empty()) md << "—";
    md << " | ";
    for (std::size_t k = 0; k < r.grains.size(); ++k) md << (k ? ", " : "") << r.grains[k];
    md << " |\n";
  }
  md << "\n| M_pl (M_J) | half-maximum radius (au; paper 133) | peak (au) | delta (paper 0.034 for <= 1 M_J) |"
        " (a_half - a_pl)/(mu^(2/7) a_pl) (paper 2.0 +- 6%) | (a_half - a_pl)/R_H (paper 3.7-4.5) |"
        " apocentre a_pl(1+e_pl) (au) | parents with i raised > 0.0025 (paper < 10%) |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rs)
    md << "| " << r.m.m_pl_mj << " | " << fmt(r.edge.tau.a_half, "%.2f") << " | " << fmt(r.edge.tau.a_peak, "%.2f")
       << " | " << fmt(r.edge.tau.delta, "%.3f") << " | " << fmt(r.edge.coefficient, "%.3f") << " | "
       << fmt(r.edge.hill_separation, "%.2f") << " | " << fmt(r.edge.apocentre, "%.1f") << " | "
       << fmt(100 * r.inclination_raised, "%.1f") << "% |\n";
  md << "\nTime-averaged semimajor axes <a> of the stable parents over " << o.s.t_window
     << " yr after t_age (Fig. 5) and their inclination changes (Fig. 7). A resonance p:q is listed as a gap when "
        "the parents within 0.15 au of it number less than half of what the band within 1 au of it predicts "
        "(at least 3 expected), as occupied when more than 1.5 times; count / expected in brackets "
        "(`M<mass>/resonances.csv` has all).\n\n"
        "| M_pl (M_J) | chaotic zone edge a_pl (1 + 2 mu^(2/7)) (au) | survivors with <a> inside it (paper: none) |"
        " i raised > 0.0025 (paper < 10%) | <a> in 132-133.1 au: parents, raised (paper: 10% for 1 M_J) |"
        " gaps at resonances (paper: gaps at MMRs) | occupied resonances |\n|---|---|---|---|---|---|---|\n";
  for (const auto& r : rs) {
    std::string gaps, full;
    for (const auto& x : r.resonances) {
      if (x.expected < 3) continue;
      const double ratio = x.count / x.expected;
      const std::string item = std::to_string(x.p) + ":" + std::to_string(x.q) + " at " + fmt(x.a, "%.1f") +
                               " au (" + fmt(x.count, "%.0f") + "/" + fmt(x.expected, "%.1f") + ")";
      if (ratio < 0.5) gaps += (gaps.empty() ? "" : ", ") + item;
      if (ratio > 1.5) full += (full.empty() ? "" : ", ") + item;
    }
    md << "| " << r.m.m_pl_mj << " | " << fmt(r.zone_edge, "%.1f") << " | " << fmt(100 * r.inside_zone, "%.1f")
       << "% | " << fmt(100 * r.inclination_raised, "%.1f") << "% | " << r.near_edge << ", "
       << fmt(100 * r.near_edge_raised, "%.1f") << "% | " << (gaps.empty() ? "none" : gaps) << " | "
       << (full.empty() ? "none" : full) << " |\n";
  }
  md << "\nEccentricity vectors at t_age (Fig. 6) of the survivors with <a> < 150 au: the free eccentricity "
        "|e - e_forced(<a>)| (forced from eq. ll at each parent's <a>, along varpi = 0) and the apsidal alignment "
        "(paper: \"deviating by less than +-15 deg in most cases\", the free eccentricities' dispersion growing "
        "with M_pl).\n\n"
        "| M_pl (M_J) | survivors, <a> < 150 au | free e: median | 90% | median, <a> 134-136 au | median, <a> 138-140 au |"
        " abs(varpi) <= 15 deg |\n|---|---|---|---|---|---|---|\n";
  for (const auto& r : rs)
    md << "| " << r.m.m_pl_mj << " | " << r.belt_survivors << " | " << fmt(r.free_e_median, "%.4f") << " | "
       << fmt(r.free_e_q90, "%.4f") << " | " << fmt(r.free_e_inner, "%.4f") << " | " << fmt(r.free_e_outer, "%.4f")
       << " | " << fmt(100 * r.aligned_15, "%.1f") << "% |\n";
  md << "\nThe parents' own surface density at t_age (Fig. 8, sec. 3.3.1): the inner edge of all stable parents, "
        "and of those with the smallest <a> only (the paper's cuts: < 132 au for 0.3 M_J, < 136 au for 10 M_J). "
        "Width: from 10% to 90% of the peak. Q06 predicts the 10 M_J edge (10/0.3)^(3/7) = 4.5 times more "
        "diffuse; the paper finds that for the cut profiles, and not for all parents.\n\n"
        "| M_pl (M_J) | a_half (au) | a_peak (au) | delta | width (au) | cut: <a> below (au) | parents | delta | "
        "width (au) |\n|---|---|---|---|---|---|---|---|---|\n";
  const model_result* low = nullptr;
  const model_result* high = nullptr;
  for (const auto& r : rs) {
    if (r.m.m_pl_mj == 0.3) low = &r;
    if (r.m.m_pl_mj == 10.0) high = &r;
    const bool has_cut = r.parents_cut > 0;
    md << "| " << r.m.m_pl_mj << " | " << fmt(r.parents_edge.a_half, "%.2f") << " | "
       << fmt(r.parents_edge.a_peak, "%.2f") << " | " << fmt(r.parents_edge.delta, "%.3f") << " | "
       << fmt(r.parents_width, "%.2f") << " | " << (std::isnan(r.a_cut) ? std::string("—") : fmt(r.a_cut, "%.0f"))
       << " | " << (has_cut ? std::to_string(r.parents_cut) : std::string("—")) << " | "
       << (has_cut ? fmt(r.parents_cut_edge.delta, "%.3f") : std::string("—")) << " | "
       << (has_cut ? fmt(r.parents_cut_width, "%.2f") : std::string("—")) << " |\n";
  }
  if (low && high && low->parents_cut > 0 && high->parents_cut > 0)
    md << "\n10 M_J over 0.3 M_J (Q06: 4.5): all parents delta " << fmt(high->parents_edge.delta / low->parents_edge.delta, "%.2f")
       << "x, width " << fmt(high->parents_width / low->parents_width, "%.2f") << "x; cut delta "
       << fmt(high->parents_cut_edge.delta / low->parents_cut_edge.delta, "%.2f") << "x, width "
       << fmt(high->parents_cut_width / low->parents_cut_width, "%.2f") << "x.\n";
  {
    // The claims of sec. 3.2.1 on the profiles (Figs. 2 and 3).
    const auto g = grid(o.s);
    const auto k05 = keeler::k05_profile(g, o.s.a_inner_k05);
    auto mean_over = [&](const std::vector<double>& f, double a0, double a1) {
      double sum = 0, n = 0;
      for (std::size_t i = 0; i < g.size(); ++i)
        if (g.centre(i) >= a0 && g.centre(i) < a1 && !std::isnan(f[i])) sum += f[i], n += 1;
      return n > 0 ? sum / n : NAN;
    };
    md << "\nThe profiles' claims (secs. 3.2.1-3.2.2, Figs. 2 and 3): delta of every N_beta (paper: for <= 1 M_J "
          "\"comparably sharp\"), the largest difference of N_0.00625 from N_0 (peak-normalized) and the shift of its "
          "half-maximum radius (paper: nearly identical), and tau against K05: the mean of tau / K05 over 140-158 au (K05's outer edge; paper: 10 M_J about twice K05 at 140-160 au), "
          "the mean tau (peak 1) over 110-120 au (paper: 10 M_J's tail inside 120 au).\n\n| M_pl (M_J) |";
    for (double b : betas) md << " delta N_" << b << " |";
    md << " N_0.00625 - N_0 | tau / K05, 140-160 au | tau, 110-120 au |\n|---|";
    for (std::size_t k = 0; k < betas.size(); ++k) md << "---|";
    md << "---|---|---|\n";
    for (const auto& r : rs) {
      if (r.profiles.size() != betas.size()) continue;
      md << "| " << r.m.m_pl_mj << " |";
      for (const auto& p : r.profiles) md << " " << fmt(keeler::measure_profile(g, p.density).delta, "%.3f") << " |";
      std::vector<double> ratio(g.size(), NAN);
      for (std::size_t i = 0; i < g.size(); ++i)
        if (k05[i] > 0) ratio[i] = r.tau[i] / k05[i];
      md << " " << fmt(largest_difference(r.profiles[1].density, r.profiles[0].density), "%.3f") << ", a_half "
         << fmt(keeler::measure_profile(g, r.profiles[1].density).a_half - keeler::measure_profile(g, r.profiles[0].density).a_half, "%+.2f")
         << " au | "
         << fmt(mean_over(ratio, 140, 160), "%.2f") << " | " << fmt(mean_over(r.tau, 110, 120), "%.4f") << " |\n";
    }
    double identical = 0;
    std::string pair;
    for (const auto& a : rs)
      for (const auto& b : rs)
        if (a.m.m_pl_mj < b.m.m_pl_mj && b.m.m_pl_mj <= 1.0 && !a.tau.empty() && !b.tau.empty()) {
          double d = 0;
          for (std::size_t i = 0; i < a.tau.size(); ++i) d = std::max(d, std::abs(a.tau[i] - b.tau[i]));
          if (d >= identical) identical = d, pair = fmt(a.m.m_pl_mj, "%g") + " and " + fmt(b.m.m_pl_mj, "%g") + " M_J";
        }
    if (!pair.empty())
      md << "\nThe <= 1 M_J tau profiles (paper: \"practically identical\"): the largest difference between two of "
            "them (peak-normalized, over the grid) is "
         << fmt(identical, "%.3f") << ", between " << pair << ".\n";
    // Which beta carry 10 M_J's excess at 140-160 au: each term's share of tau there.
    const model_result* ten = nullptr;
    const model_result* one = nullptr;
    for (const auto& r : rs) {
      if (r.m.m_pl_mj == 10.0 && r.profiles.size() == betas.size()) ten = &r;
      if (r.m.m_pl_mj == 1.0 && r.profiles.size() == betas.size()) one = &r;
    }
    if (ten && one) {
      md << "\nEach beta's share of tau over 140-160 au, 10 M_J against 1 M_J (the terms of eq. linearcombo, "
            "keeler::optical_depth_terms; beta = 0 carries the small-grain sum too):\n\n| |";
      for (double b : betas) md << " " << b << " |";
      md << "\n|---|";
      for (std::size_t k = 0; k < betas.size(); ++k) md << "---|";
      md << "\n";
      for (const model_result* r : {one, ten}) {
        const auto terms = keeler::optical_depth_terms(r->profiles, o.s.q);
        std::vector<double> share;
        double total = 0;
        for (const auto& t : terms) share.push_back(mean_over(t, 140, 160)), total += share.back();
        md << "| " << r->m.m_pl_mj << " M_J |";
        for (std::size_t k = 0; k < betas.size(); ++k) md << " " << fmt(100 * share[k] / total, "%.1f") << "% |";
        md << "\n";
      }
    }
  }
  for (const auto& r : rs) {
    if (!r.experiments) continue;
    md << "\nt_col and the gradual release (Fig. 9, sec. 3.3.2), " << r.m.m_pl_mj
       << " M_J: grains released at t_age and taken at each t_col (paper: \"practically identical\", but for a ~1 au "
          "inward shift of beta = 0.2 at 3x10^5 yr by PR drag). Difference: the largest over the grid of the "
          "peak-normalized profile minus the one at t_col = "
       << fmt(o.s.t_col, "%g") << " yr.\n\n| beta | t_col (yr) | grains | a_half (au) | largest difference | mean a (au) |\n"
       << "|---|---|---|---|---|---|\n";
    for (std::size_t b = 0; b < r.tcol.betas.size(); ++b)
      for (std::size_t k = 0; k < r.tcol.t_cols.size(); ++k) {
        double n = 0;
        for (double x : r.tcol.density[b][k]) n += x;
        md << "| " << r.tcol.betas[b] << " | " << fmt(r.tcol.t_cols[k], "%g") << " | " << fmt(n, "%.4g") << " | "
           << fmt(r.tcol_a_half[b][k], "%.2f") << " | " << fmt(r.tcol_largest_difference[b][k], "%.3f") << " | "
           << fmt(r.tcol.mean_a[b][k], "%.2f") << " |\n";
      }
    md << "\n(grains: the sum of the binned surface density, in the grid's units.) ";
    const std::size_t last = r.tcol.t_cols.size() - 1;
    std::size_t standard = 0;
    while (standard < last && r.tcol.t_cols[standard] != o.s.t_col) ++standard;
    for (std::size_t b = 0; b < r.tcol.betas.size(); ++b)
      md << "beta = " << r.tcol.betas[b] << ": from t_col to " << fmt(r.tcol.t_cols[last], "%g")
         << " yr the mean a moved by " << fmt(r.tcol.mean_a[b][last] - r.tcol.mean_a[b][standard], "%.2f")
         << " au (orbit-averaged PR drag, Burns et al. 1979 eq. 47, from the grains at t_col: "
         << fmt(r.tcol.pr_predicted_mean_a[b] - r.tcol.mean_a[b][standard], "%.2f") << " au) and a_half by "
         << fmt(r.tcol_a_half[b][last] - r.tcol_a_half[b][standard], "%.2f") << " au. ";
    md << "The leg to t_col gives Step 2's beta = 0.2 profile " << (r.tcol_matches_step2 ? "bit for bit" : "NOT bit for bit")
       << ".\n\nGradual release of beta = 0.2 grains at " << o.s.releases
       << " times over t_col (the parents carried on with beta = 0 to each): the largest difference of the "
          "peak-normalized sum from the single release "
       << fmt(r.gradual_largest_difference, "%.3f") << " (paper: \"nearly indistinguishable\"); a_half "
       << fmt(r.gradual_a_half, "%.2f") << " au against " << fmt(r.single_a_half, "%.2f") << " au. ("
       << fmt(r.t_experiments, "%.1f") << " s.)\n";
  }
  if (resonant) {
    const model_result& q = *resonant;
    const model_result* standard = nullptr;
    for (const auto& r : rs)
      if (r.m.resonant && !standard) standard = &r;
    md << "\nResonant parents (Figs. 10, 11, sec. 3.3.3): the 0.3 M_J model with parents started on circular orbits "
          "(osculating e = 0, a free eccentricity equal to the forced one): "
       << q.survivors << " of " << o.s.particles << " stable after " << fmt(o.s.t_age, "%g") << " yr";
    if (standard) md << " (forced start: " << standard->survivors << ")";
    md << ". The paper's resonances (\"7:6, 6:5, 5:4, 9:7, and 4:3\"), parents with <a> within their band "
          "against the count the band would hold at the belt's mean density:\n\n| resonance | a (au) | parents | "
          "expected | ratio |\n|---|---|---|---|---|\n";
    for (const auto& x : q.resonances)
      for (auto [p, qq] : {std::pair{7, 6}, {6, 5}, {5, 4}, {9, 7}, {4, 3}})
        if (x.p == p && x.q == qq)
          md << "| " << p << ":" << qq << " | " << fmt(x.a, "%.1f") << " | " << fmt(x.count, "%.0f") << " | "
             << fmt(x.expected, "%.1f") << " | " << (x.expected > 0 ? fmt(x.count / x.expected, "%.2f") : std::string("—")) << " |\n";
    // Occupied: at least 5 parents and more than 1.5 times the
    // neighbourhood's count (here mostly empty: or than 1.5).
    std::string full;
    auto in_resonances = [](const model_result& x) {
      double n = 0;
      for (const auto& c : x.resonances) n += c.count;
      return x.survivors ? 100 * n / double(x.survivors) : 0.0;
    };
    for (const auto& x : q.resonances)
      if (x.count >= 5 && x.count > 1.5 * std::max(x.expected, 1.0))
        full += (full.empty() ? "" : ", ") + std::to_string(x.p) + ":" + std::to_string(x.q) + " at " +
                fmt(x.a, "%.1f") + " (" + fmt(x.count, "%.0f") + ")";
    md << "\nAll occupied (>= 5 parents and > 1.5 times the neighbourhood's count, or 1.5): "
       << (full.empty() ? "none" : full) << "; " << fmt(in_resonances(q), "%.1f")
       << "% of the survivors have <a> within 0.15 au of an exterior p:q resonance (p <= 13, order <= 4)";
    if (standard) md << " (forced start: " << fmt(in_resonances(*standard), "%.1f") << "%)";
    md << ". The largest e of a survivor at t_age: "
       << fmt(q.e_max, "%.3f") << ", against 2 e_forced = " << fmt(2 * q.e_forced_at_e_max, "%.3f")
       << " at its <a> (paper: max e = 2 e_forced ~ 0.22). tau: a_half " << fmt(q.edge.tau.a_half, "%.2f")
       << " au, delta " << fmt(q.edge.tau.delta, "%.3f") << ", edge width (10% to 90%) " << fmt(q.tau_width, "%.1f")
       << " au";
    if (standard)
      md << "; the forced start: " << fmt(standard->edge.tau.a_half, "%.2f") << " au, " << fmt(standard->edge.tau.delta, "%.3f")
         << ", " << fmt(standard->tau_width, "%.1f") << " au (paper: the resonant profile \"far too broad\")";
    md << ".\n\nConjunctions with the planet during the " << fmt(o.s.t_window, "%g") << " yr window after t_age "
          "(`resonant_" << model_name(q.m) << "/conjunctions.csv`; paper: for a 7:6 parent at its largest e, \"conjunctions never "
          "occur at periastron ... they occur instead 180 degrees away, at apoapse, when the bodies are well separated by "
          "about 27 AU\"): of the 7:6 parents (<a> within 0.15 au of " << fmt(resonance_a(q.m, o.s, 7, 6), "%.1f")
       << " au) with e >= " << fmt(q.conj_e, "%.3f") << " (0.8 x 2 e_forced), " << q.conj_parents << " parents had "
       << q.conj_count << " conjunctions; within 45 deg of the parent's periastron: "
       << fmt(100 * q.conj_near_peri, "%.1f") << "%; median |f| " << fmt(q.conj_median_f * 180 / std::numbers::pi, "%.0f")
       << " deg; separation median " << fmt(q.conj_median_sep, "%.1f") << " au, least " << fmt(q.conj_min_sep, "%.1f")
       << " au. The closest conjunction of any survivor: " << fmt(q.conj_min_sep_all, "%.1f") << " au ("
       << fmt(q.conj_min_sep_all / (std::cbrt(q.m.m_pl_mj * keeler::constants::jupiter_mass / o.s.m_star / 3) * q.m.a_pl), "%.1f")
       << " R_H). Wall time " << fmt(q.t_step1, "%.1f") << " s + " << fmt(q.t_step2, "%.1f") << " s.\n";
  }
  md << "\nWall time: ";
  for (const auto& r : rs)
    md << r.m.m_pl_mj << " M_J " << fmt(r.t_step1, "%.1f") << " s (Step 1) + " << fmt(r.t_step2, "%.1f")
       << " s (Steps 2-3); ";
  md << "on " << o.s.threads << " threads (steps read from an earlier run's files take ~0 s).\n";
  keeler::replace_file((out / "report.md").string(), "report", [&](std::ostream& f) { f << md.str(); });
}


// Sec. 3.2.2's calibration for every model and seed: a_pl from toms748 on
// a_half(a_pl) - 133 au, each evaluation Steps 1-4; calibration.csv has
// every trial, calibration.md the a_pl found beside Table 1's.
void run_calibration(const options& o) {
  keeler::csv_table t;
  t.names = {"m_pl_mj", "seed", "a_pl", "e_pl", "survivors", "a_half", "a_half_sd", "root", "root_sd"};
  t.columns.assign(t.names.size(), {});
  std::ostringstream md;
  md << "# Calibration (sec. 3.2.2): a_pl tuned until tau's half-maximum radius is " << o.s.a_inner_k05
     << " au\n\n" << o.s.particles << " parents over " << fmt(o.s.t_age, "%g") << " yr, grains over "
     << fmt(o.s.t_col, "%g") << " yr; e_pl at each trial a_pl from eq. (ll)'s rule scaled to Table 1's e_pl at "
     << "Table 1's a_pl; toms748 on a_half(a_pl) - " << o.s.a_inner_k05 << " au to a bracket of 0.25 au; "
     << o.calibration.seeds << " seeds from " << o.s.seed << ". Per seed: a_pl +- the bootstrap spread (40 "
     << "resamples of the parents: the spread of a_half over the slope a_half / a_pl) and the evaluations used. "
     << "Mean: of the seeds, +- the bootstrap spread over sqrt(seeds); the seeds' half range beside it "
     << "(for two seeds, the standard error of their mean).\n\n| M_pl (M_J) | Table 1 a_pl (au) |";
  for (int k = 0; k < o.calibration.seeds; ++k) md << " seed " << o.s.seed + std::uint64_t(k) << " |";
  md << " mean | seeds' half range | minus Table 1 | wall time (s) |\n|---|---|";
  for (int k = 0; k < o.calibration.seeds; ++k) md << "---|";
  md << "---|---|---|---|\n";
  for (const auto& m : o.models) {
          const double mass = m.m_pl_mj;
      const auto t0 = std::chrono::steady_clock::now();
      std::vector<double> found;
      double var = 0;
      md << "| " << m.m_pl_mj << " | " << m.a_pl << " |";
      for (int k = 0; k < o.calibration.seeds; ++k) {
        settings s = o.s;
        s.seed = o.s.seed + std::uint64_t(k);
        const auto dir = o.out / model_name(m) / ("seed" + std::to_string(s.seed));
        std::cout << "\n== calibration: " << mass << " M_J, seed " << s.seed << "\n";
        const auto r = calibrate_model(m, s, dir, o.calibration);
        for (const auto& x : r.trials) {
          std::cout << "  a_pl = " << fmt(x.a_pl, "%.3f") << " au, e_pl = " << fmt(x.e_pl, "%.4f") << ": "
                    << x.survivors << " parents, a_half = " << fmt(x.a_half, "%.3f") << " +- "
                    << fmt(x.a_half_sd, "%.3f") << " au\n";
          for (std::size_t q = 0; const double v : {mass, double(s.seed), x.a_pl, x.e_pl, double(x.survivors), x.a_half,
                                                    x.a_half_sd, r.a_pl, r.a_pl_sd})
            t.columns[q++].push_back(v);
        }
        std::cout << "  a_pl = " << fmt(r.a_pl, "%.3f") << " +- " << fmt(r.a_pl_sd, "%.3f") << " au (bracket "
                  << fmt(r.lo, "%.3f") << "-" << fmt(r.hi, "%.3f") << ")\n";
        found.push_back(r.a_pl);
        var += r.a_pl_sd * r.a_pl_sd;
        md << " " << fmt(r.a_pl, "%.2f") << " +- " << fmt(r.a_pl_sd, "%.2f") << " (" << r.trials.size() << ") |";
      }
      const double mean = std::accumulate(found.begin(), found.end(), 0.0) / double(found.size());
      const auto [lo, hi] = std::minmax_element(found.begin(), found.end());
      const double sem = std::sqrt(var) / double(found.size());  // sqrt(mean variance / seeds)
      md << " " << fmt(mean, "%.2f") << " +- " << fmt(sem, "%.2f") << " | " << fmt((*hi - *lo) / 2, "%.2f") << " | "
         << fmt(mean - m.a_pl, "%+.2f") << " | "
         << fmt(seconds_since(t0), "%.0f") << " |\n";
    }
  on_root([&] {
    keeler::write_csv((o.out / "calibration.csv").string(), t);
    keeler::replace_file((o.out / "calibration.md").string(), "calibration", [&](std::ostream& f) { f << md.str(); });
  });
  std::cout << "\ncalibration: " << (o.out / "calibration.md").string() << "\n";
}

}  // namespace

int main(int argc, char** argv) {
#ifdef KEELER_FOMALHAUT_MPI
  keeler::mpi::session mpi(argc, argv);
  if (!root()) std::cout.setstate(std::ios::failbit);  // rank 0 prints; the others' lines would repeat its
#endif
  try {
    std::cout.setf(std::ios::unitbuf);  // progress lines appear at once, also in a log
    const options o = parse(argc, argv);
    on_root([&] { keeler::make_writable_directory(o.out, "fomalhaut: output directory"); });
    std::cout << "Fomalhaut (Chiang et al. 2009), run " << o.preset << " (" << o.config.string() << "): " << o.s.particles
              << " parents, t_age = " << o.s.t_age << " yr, t_col = " << o.s.t_col << " yr, " << o.s.threads
              << " threads, output in " << o.out.string() << "\n";
    if (o.calibrate) {
      run_calibration(o);
      return 0;
    }
    std::vector<model_result> rs;
    for (const auto& m : o.models) rs.push_back(run_model(m, o.s, o.out / model_name(m)));
    // Sec. 3.3.3 (Figs. 10, 11): the model marked resonant (the paper: 0.3
    // M_J) again with circular parents.
    std::optional<model_result> resonant;
    for (const auto& m : o.models)
      if (o.s.experiments && !o.s.circular_parents && m.resonant && !resonant) {
        settings sc = o.s;
        sc.circular_parents = true;
        resonant = run_model(m, sc, o.out / ("resonant_" + model_name(m)));
      }
    on_root([&] { write_summary(o.out, o, rs, resonant); });
    std::cout << "\nreport: " << (o.out / "report.md").string() << "\n";
    return 0;
  } catch (const keeler::invalid_input& e) {  // a bad option: nothing was run
    if (!root()) return 2;  // rank 0 says it
    std::cerr << e.what() << "\n(fomalhaut --help lists the options)\n";
    return 2;
  } catch (const std::exception& e) {  // files: what was finished is kept in the output directory
    if (!root()) return 1;  // every rank throws the same error (keeler::mpi::collectively); rank 0 says it
    std::cerr << e.what() << "\n";
    return 1;
  }
}
