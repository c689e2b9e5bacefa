// The Fomalhaut example: Chiang et al. (2009), Section 3.1, Steps 1-4, for
// the paper's five planet masses (fomalhaut.hpp has the procedure).
//
//   fomalhaut [--preset paper|quick] [--models 0.1,0.3,1,3,10] [--out DIR]
//             [--threads N] [--particles N] [--t-age YR] [--t-col YR]
//             [--chunk YR] [--seed N] [--e-pl table|rule] [--hill-check end|step]
//
// paper (default): 10^4 parents over 10^8 yr, grains over 10^5 yr, all five
// models. quick: the 1 M_J model with 2000 parents over 10^6 yr and grains
// over 10^4 yr, a minute's check of the pipeline (its numbers are not the
// paper's: 10^6 yr does not clear the chaotic zone). Finished work is kept in
// DIR (default fomalhaut_out/<preset>): Step 1 checkpoints every chunk, each
// beta's grains when done; a rerun goes on from there. Outputs per model
// (DIR/M<mass>): parents.npy and grains_beta<b>.npy (rows id, x, y, z, vx,
// vy, vz, heliocentric au, au/yr), profiles.csv (a, N_beta per beta, tau,
// K05), parents_averaged.csv (time-averaged a, inclinations) and
// resonances.csv (the planet's resonances and the parents there); for all models DIR/summary.csv and DIR/report.md (ours beside Table
// 1 and the paper's text). plots.py draws the figures from them.
#include "fomalhaut.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <numbers>
#include <stdexcept>
#include <thread>

namespace {

using namespace fomalhaut;

struct options {
  std::string preset = "paper";
  std::vector<double> masses;
  fs::path out;
  settings s;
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

std::vector<double> parse_list(const std::string& v) {
  std::vector<double> out;
  std::stringstream ss(v);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(number("--models", item));
  return out;
}

options parse(int argc, char** argv) {
  options o;
  std::map<std::string, std::string> kv;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--help" || k == "-h") {
      std::cout << "usage: fomalhaut [--preset paper|quick] [--models 0.1,0.3,1,3,10] [--out DIR]\n"
                   "                 [--threads N] [--particles N] [--t-age YR] [--t-col YR]\n"
                   "                 [--chunk YR] [--seed N] [--e-pl table|rule] [--hill-check end|step]\n";
#ifdef KEELER_FOMALHAUT_MPI
      MPI_Finalize();  // std::exit skips the session's destructor
#endif
      std::exit(0);
    }
    if (k.rfind("--", 0) != 0 || i + 1 >= argc)
      throw keeler::invalid_input("fomalhaut: argument '" + k + "' must be an option followed by a value");
    if (kv.count(k)) throw keeler::invalid_input("fomalhaut: option " + k + " given twice");
    kv[k] = argv[++i];
  }
  o.preset = kv.count("--preset") ? kv["--preset"] : "paper";
  if (o.preset == "paper") {
    o.masses = {0.1, 0.3, 1, 3, 10};
  } else if (o.preset == "quick") {
    o.masses = {1};
    o.s.particles = 2000;
    o.s.t_age = 1e6;
    o.s.chunk = 2.5e5;
    o.s.t_col = 1e4;
  } else {
    throw keeler::invalid_input("fomalhaut: --preset = " + o.preset + " must be paper or quick");
  }
  o.s.threads = std::max(1u, std::thread::hardware_concurrency());
#ifdef KEELER_FOMALHAUT_MPI
  o.s.threads = std::max(1u, o.s.threads / unsigned(keeler::mpi::size()));  // ranks x threads = cores (one node)
#endif
  for (const auto& [k, v] : kv) {
    if (k == "--preset") continue;
    else if (k == "--models") o.masses = parse_list(v);
    else if (k == "--out") o.out = v;
    else if (k == "--threads") o.s.threads = unsigned(whole(k, v, 1, 4096));
    else if (k == "--particles") o.s.particles = std::size_t(whole(k, v, 1, 1e9));
    else if (k == "--t-age") o.s.t_age = number(k, v);
    else if (k == "--t-col") o.s.t_col = number(k, v);
    else if (k == "--chunk") o.s.chunk = number(k, v);
    else if (k == "--seed") o.s.seed = whole(k, v, 0, 0x1p53);  // every integer up to 2^53 is exact
    else if (k == "--hill-check") {
      if (v != "end" && v != "step")
        throw keeler::invalid_input("fomalhaut: --hill-check = " + v + " must be end or step");
      o.s.hill_within_step = v == "step";
    } else if (k == "--e-pl") {
      if (v != "table" && v != "rule") throw keeler::invalid_input("fomalhaut: --e-pl = " + v + " must be table or rule");
      o.s.use_table_e_pl = v == "table";
    } else {
      throw keeler::invalid_input("fomalhaut: unknown option " + k);
    }
  }
  if (o.out.empty()) o.out = fs::path("fomalhaut_out") / o.preset;
  for (double m : o.masses) {
    bool known = false;
    for (const auto& pm : paper_models()) known |= pm.m_pl_mj == m;
    if (!known)
      throw keeler::invalid_input("fomalhaut: --models value " + fmt(m, "%g") +
                                  " must be one of the paper's masses 0.1, 0.3, 1, 3, 10 (M_J)");
  }
  for (auto [name, value] : {std::pair{"--t-age", o.s.t_age}, {"--t-col", o.s.t_col}, {"--chunk", o.s.chunk}})
    if (!(value > 0))
      throw keeler::invalid_input(std::string("fomalhaut: ") + name + " = " + fmt(value, "%g") + " must be > 0 (yr)");
  if (o.masses.empty()) throw keeler::invalid_input("fomalhaut: --models must name at least one mass");
  return o;
}


double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct model_result {
  model m;
  double e_pl_used = 0, e_pl_rule = 0;
  std::size_t survivors = 0;
  std::array<std::size_t, 8> grains{};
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
  double t_step1 = 0, t_step2 = 0;
};

model_result run_model(const model& m, const settings& s, const fs::path& dir) {
  model_result r;
  r.m = m;
  r.e_pl_used = e_pl(m, s);
  r.e_pl_rule = e_pl_from_rule(m);
  std::cout << "\n== " << m.m_pl_mj << " M_J: a_pl = " << m.a_pl << " au, e_pl = " << r.e_pl_used
            << (s.use_table_e_pl ? " (Table 1)" : " (eq. ll rule)") << "\n";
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
    const auto mean_a = time_averaged_a(m, s, s1);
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
      const double ef = keeler::forced_eccentricity(m.a_pl, e_pl(m, s), mean_a[i]);
      const double free = std::hypot(el.e * std::cos(varpi) - ef, el.e * std::sin(varpi));
      all.push_back(free);
      if (mean_a[i] >= 134 && mean_a[i] < 136) inner.push_back(free);
      if (mean_a[i] >= 138 && mean_a[i] < 140) outer.push_back(free);
      aligned += std::abs(varpi) <= 15 * std::numbers::pi / 180;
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
  }
  // Steps 2 and 3: all beta in one run, then each beta's wires.
  t0 = std::chrono::steady_clock::now();
  // Fig. 6 wants the beta = 0.1 grains observed from their release on: a
  // Step 2 whose observations are not on the disk is run again from the start.
  grain_record rec;
  const fs::path snap_file = dir / "grains_beta0.1_t10000.npy", traj_file = dir / "trajectory_beta0.1.npy";
  if (!fs::exists(snap_file) || !fs::exists(traj_file)) on_root([&] { fs::remove_all(dir / "step2"); });
  const auto all_grains = run_step2(m, s, s1.survivors, s1.planet, std::vector<double>(betas.begin(), betas.end()), dir,
                                    nullptr, &rec);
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
    r.grains[k] = grains.size();
    profiles.push_back({beta, surface_density(s, grains)});
  }
  r.t_step2 = seconds_since(t0);
  std::cout << "Step 2: grains left after " << s.t_col << " yr per beta:";
  for (std::size_t k = 0; k < betas.size(); ++k) std::cout << " " << r.grains[k];
  std::cout << " (" << fmt(r.t_step2, "%.1f") << " s)\n";
  const auto tau = keeler::optical_depth(profiles, s.q);
  // Step 4.
  r.edge = measure_edge(m, s, tau);
  std::cout << "Step 4: half-maximum radius " << fmt(r.edge.tau.a_half, "%.2f") << " au (K05: "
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
  return r;
}

void write_summary(const fs::path& out, const options& o, const std::vector<model_result>& rs) {
  keeler::csv_table t;
  t.names = {"m_pl_mj", "a_pl", "e_pl_used", "e_pl_table", "e_pl_rule", "survivors", "survivors_paper"};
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
  md << "# Fomalhaut: Chiang et al. (2009), Steps 1-4, preset `" << o.preset << "`\n\n"
     << "N_tp(0) = " << o.s.particles << ", t_age = " << o.s.t_age << " yr, t_col = " << o.s.t_col
     << " yr, dt = 15000 d, BS eps = " << o.s.eps << ", seed " << o.s.seed << ", e_pl from "
     << (o.s.use_table_e_pl ? "Table 1" : "eq. (ll) at 140.7 au") << ", Hill sphere checked "
     << (o.s.hill_within_step ? "along each step's track" : "at step ends") << ".\n\n";
  if (o.s.particles != 10000 || o.s.t_age != 1e8 || o.s.t_col != 1e5)
    md << "**Not the paper's setup** (10^4 parents, 10^8 yr, t_col = 10^5 yr): the counts and edges below "
          "are not comparable with Table 1's.\n\n";
  md
     << "| M_pl (M_J) | a_pl (au) | e_pl Table 1 | e_pl eq. (ll) | stable parents, paper | ours |"
        " grains per beta 0 ... 0.4, paper | ours |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rs) {
    md << "| " << r.m.m_pl_mj << " | " << r.m.a_pl << " | " << r.m.e_pl_table << " | " << fmt(r.e_pl_rule, "%.4f")
       << " | " << r.m.survivors_paper << " | " << r.survivors << " | ";
    for (std::size_t k = 0; k < 8; ++k) md << (k ? ", " : "") << r.m.grains_paper[k];
    md << " | ";
    for (std::size_t k = 0; k < 8; ++k) md << (k ? ", " : "") << r.grains[k];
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
  md << "\nWall time: ";
  for (const auto& r : rs)
    md << r.m.m_pl_mj << " M_J " << fmt(r.t_step1, "%.1f") << " s (Step 1) + " << fmt(r.t_step2, "%.1f")
       << " s (Steps 2-3); ";
  md << "on " << o.s.threads << " threads (steps read from an earlier run's files take ~0 s).\n";
  keeler::replace_file((out / "report.md").string(), "report", [&](std::ostream& f) { f << md.str(); });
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
    std::cout << "Fomalhaut (Chiang et al. 2009), preset " << o.preset << ": " << o.s.particles
              << " parents, t_age = " << o.s.t_age << " yr, t_col = " << o.s.t_col << " yr, " << o.s.threads
              << " threads, output in " << o.out.string() << "\n";
    std::vector<model_result> rs;
    for (double mass : o.masses)
      for (const auto& m : paper_models())
        if (m.m_pl_mj == mass) rs.push_back(run_model(m, o.s, o.out / fmt(mass, "M%g")));
    on_root([&] { write_summary(o.out, o, rs); });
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
