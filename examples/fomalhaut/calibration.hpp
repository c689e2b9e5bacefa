// examples/fomalhaut/calibration.hpp — the paper's procedure for the
// planet's orbit (sec. 3.2.2): a_pl tuned until tau's half-maximum radius is
// at K05's 133 au, each evaluation Steps 1-4, by a bracketing root finder.
#pragma once

#include "pipeline.hpp"
#include "text.hpp"

#include <keeler/keeler.hpp>

#include <boost/math/tools/roots.hpp>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <numeric>
#include <sstream>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

namespace fomalhaut {

/// Steps 1-4 reduced to what the calibration needs: the number of stable
/// parents and the half-maximum radius of tau (Step 2 for every beta of the
/// paper, eq. linearcombo). Checkpointed in dir like run_model's steps.
struct edge_run {
  std::size_t survivors = 0;
  double a_half = 0;
  /// The standard deviation of a_half over bootstrap resamples of the
  /// parents (each parent's grains, all beta, drawn together; NaN without).
  double a_half_sd = NAN;
};

/// Steps 1-4 of model m; with bootstrap > 0, also the spread that the finite
/// number of parents gives a_half: the survivors drawn with replacement
/// (keeler::uniform, the same draws everywhere) `bootstrap` times, each
/// draw's tau measured (Efron & Tibshirani 1993, ch. 6).
inline edge_run edge_of(const model& m, const settings& s, const fs::path& dir, int bootstrap = 0) {
  const auto s1 = run_step1(m, s, dir, std::size_t(-1), /*progress=*/true);  // lines if s.progress
  const std::vector<double>& beta_list = s.betas;
  const auto all = run_step2(s, s1.survivors, s1.planets, beta_list, dir);
  std::vector<keeler::beta_profile<double>> profiles;
  for (std::size_t k = 0; k < beta_list.size(); ++k)
    profiles.push_back({beta_list[k], surface_density(s, grains_of(all, k))});
  edge_run r{s1.survivors.size(), keeler::measure_profile(grid(s), keeler::optical_depth(profiles, s.q)).a_half, NAN};
  const std::size_t n = s1.survivors.size();
  if (bootstrap <= 0 || n < 2) return r;
  std::unordered_map<std::int64_t, std::size_t> parent;
  for (std::size_t i = 0; i < n; ++i) parent[s1.survivors.id(i)] = i;
  std::vector<std::size_t> owner(all.size());
  std::vector<keeler::orbital_elements<>> wires(all.size());
  std::vector<std::vector<std::size_t>> of_beta(beta_list.size());  // each beta's grains, in order
  for (std::size_t i = 0; i < all.size(); ++i) {
    owner[i] = parent.at(all.id(i) / 100);  // grain_id: parent id * 100 + beta index
    wires[i] = keeler::grain_elements(all, i, gm_star(s));
    of_beta.at(beta_index(all.id(i))).push_back(i);
  }
  const auto g = grid(s);
  std::mt19937_64 rng(s.seed ^ 0xb0075ull);
  double sum = 0, sum2 = 0;
  for (int b = 0; b < bootstrap; ++b) {
    std::vector<double> count(n, 0.0);
    for (std::size_t j = 0; j < n; ++j) count[std::min(n - 1, std::size_t(keeler::uniform(rng, 0.0, double(n))))] += 1;
    std::vector<keeler::beta_profile<double>> drawn;
    for (std::size_t k = 0; k < beta_list.size(); ++k) {
      keeler::wire_binner<> wb(g, s.segments);
      for (const std::size_t i : of_beta[k])
        if (count[owner[i]] > 0) wb.add(wires[i], count[owner[i]]);
      drawn.push_back({beta_list[k], wb.surface_density()});
    }
    const double a = keeler::measure_profile(g, keeler::optical_depth(drawn, s.q)).a_half;
    sum += a, sum2 += a * a;
  }
  const double mean = sum / bootstrap;
  r.a_half_sd = std::sqrt(std::max(0.0, (sum2 - bootstrap * mean * mean) / (bootstrap - 1)));
  return r;
}

/// One evaluation of the calibration: a trial a_pl, the e_pl used there,
/// and the edge it gave.
struct calibration_trial {
  double a_pl = 0, e_pl = 0, a_half = 0;
  double a_half_sd = NAN;  ///< bootstrap spread of a_half (edge_run)
  std::size_t survivors = 0;
};

struct calibration_result {
  double a_pl = NAN;          ///< the root: the middle of the last bracket
  double lo = NAN, hi = NAN;  ///< the last bracket (a_half - target changes sign in it)
  /// The spread of the root that the parents' finite number gives: the
  /// bootstrap spread of a_half at the trial nearest the root over the slope
  /// a_half / a_pl (the chaotic zone, and with it the edge, scales with a_pl).
  double a_pl_sd = NAN;
  std::vector<calibration_trial> trials;  ///< in the order evaluated
};

/// The root of a_half(a_pl) = target by Boost.Math's toms748_solve (Alefeld,
/// Potra & Shi 1995: bracketing, so a noisy a_half cannot send it off).
/// The bracket is found first: from guess and guess + step (toward the
/// target, on the assumption that a_half grows with a_pl: the chaotic zone
/// scales with a_pl), moving by step until the sign changes; then toms748
/// narrows it to `tolerance` au. evaluate(a_pl) returns a calibration_trial;
/// at most max_evaluations calls. A bracket not found throws, naming the
/// range tried.
template <class Evaluate>
calibration_result calibrate_a_pl(Evaluate&& evaluate, double target, double guess, double step, double tolerance,
                                  int max_evaluations = 12) {
  keeler::detail::require(step > 0, "calibrate_a_pl", "step", step, "must be > 0 (au)");
  keeler::detail::require(tolerance > 0, "calibrate_a_pl", "tolerance", tolerance, "must be > 0 (au)");
  calibration_result r;
  auto f = [&](double a) {
    if (int(r.trials.size()) >= max_evaluations)
      throw keeler::numerical_failure("calibrate_a_pl: no root to " + std::to_string(tolerance) + " au within " +
                                      std::to_string(max_evaluations) + " evaluations");
    r.trials.push_back(evaluate(a));
    return r.trials.back().a_half - target;
  };
  double a0 = guess, f0 = f(a0);
  if (f0 == 0) {
    r.a_pl = r.lo = r.hi = a0;
    return r;
  }
  const double dir = f0 < 0 ? 1.0 : -1.0;  // a_half below the target: move the planet out
  double a1 = a0 + dir * step, f1 = f(a1);
  while (f1 * f0 > 0) {
    a0 = a1, f0 = f1;
    a1 = a0 + dir * step;
    f1 = f(a1);
  }
  double lo = std::min(a0, a1), hi = std::max(a0, a1);
  double flo = lo == a0 ? f0 : f1, fhi = lo == a0 ? f1 : f0;
  if (flo == 0 || fhi == 0) {
    r.a_pl = r.lo = r.hi = flo == 0 ? lo : hi;
    return r;
  }
  std::uintmax_t iterations = std::uintmax_t(std::max(1, max_evaluations - int(r.trials.size())));
  const auto [l, h] = boost::math::tools::toms748_solve(
      f, lo, hi, flo, fhi, [tolerance](double x, double y) { return std::abs(y - x) <= tolerance; }, iterations);
  r.lo = l, r.hi = h, r.a_pl = (l + h) / 2;
  const calibration_trial* near = &r.trials.front();
  for (const auto& x : r.trials)
    if (std::abs(x.a_pl - r.a_pl) < std::abs(near->a_pl - r.a_pl)) near = &x;
  r.a_pl_sd = near->a_half_sd * near->a_pl / near->a_half;
  return r;
}

/// e_pl at a trial a_pl: eq. (ll)'s rule (e_forced = 0.11 at 140.7 au),
/// scaled by Table 1's e_pl over the rule's at Table 1's a_pl, so that the
/// trial at Table 1's a_pl has Table 1's e_pl (the table's values lie ~2%
/// below the rule's, docs/secular.md); `rule_only`: the rule itself.
inline double calibration_e_pl(const model& m, const settings& s, double a_pl, bool rule_only) {
  model trial = m;
  trial.a_pl = a_pl;
  const double rule = e_pl_from_rule(trial, s);
  return rule_only ? rule : rule * m.e_pl_table / e_pl_from_rule(m, s);
}

/// How the calibration searches (a config's [calibration] table).
struct calibration_options {
  int seeds = 2;            ///< seeds from settings::seed on, one calibration each
  double step = 1.0;        ///< au: the first trial's distance from the model's a_pl
  double tolerance = 0.25;  ///< au: the final bracket's width
  int bootstrap = 40;       ///< resamples of the parents for a_half's spread
  bool rule_only = false;   ///< e_pl from eq. (ll)'s rule itself (not scaled to Table 1's)
  double guess = NAN;       ///< au: the first trial (NaN: the model's a_pl)
};

/// The paper's procedure for one model and seed: a_pl found so that tau's
/// half-maximum radius is s.a_inner_k05, each evaluation Steps 1-4 at the
/// trial a_pl (checkpointed under dir / "a<a_pl>", so a rerun reads them).
inline calibration_result calibrate_model(const model& m, const settings& s, const fs::path& dir,
                                          const calibration_options& c = {}) {
  return calibrate_a_pl(
      [&](double a_pl) {
        model trial = m;
        trial.a_pl = a_pl;
        trial.e_pl_table = calibration_e_pl(m, s, a_pl, c.rule_only);
        settings st = s;
        st.use_table_e_pl = true;  // the trial's e_pl
        char name[32];
        std::snprintf(name, sizeof name, "a%.4f", a_pl);
        const auto e = edge_of(trial, st, dir / name, c.bootstrap);
        return calibration_trial{a_pl, trial.e_pl_table, e.a_half, e.a_half_sd, e.survivors};
      },
      s.a_inner_k05, std::isnan(c.guess) ? m.a_pl : c.guess, c.step, c.tolerance);
}

/// One model's calibration for every seed: its row of calibration.md (md)
/// and its trials in calibration.csv's columns (t).
inline void calibrate_seeds(const model& m, const settings& base, const calibration_options& c, const fs::path& out,
                            std::ostringstream& md, keeler::csv_table& t) {
  const double mass = m.m_pl_mj;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> found;
  double var = 0;
  md << "| " << m.m_pl_mj << " | " << m.a_pl << " |";
  for (int k = 0; k < c.seeds; ++k) {
    settings s = base;
    s.seed = base.seed + std::uint64_t(k);
    const auto dir = out / model_name(m) / ("seed" + std::to_string(s.seed));
    std::cout << "\n== calibration: " << mass << " M_J, seed " << s.seed << "\n";
    const auto r = calibrate_model(m, s, dir, c);
    for (const auto& x : r.trials) {
      std::cout << "  a_pl = " << fmt(x.a_pl, "%.3f") << " au, e_pl = " << fmt(x.e_pl, "%.4f") << ": " << x.survivors
                << " parents, a_half = " << fmt(x.a_half, "%.3f") << " +- " << fmt(x.a_half_sd, "%.3f") << " au\n";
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
     << fmt(mean - m.a_pl, "%+.2f") << " | " << fmt(seconds_since(t0), "%.0f") << " |\n";
}

/// Sec. 3.2.2's calibration for every model and seed: a_pl from toms748 on
/// a_half(a_pl) - 133 au, each evaluation Steps 1-4; out/calibration.csv
/// has every trial, out/calibration.md the a_pl found beside Table 1's.
inline void run_calibration(const std::vector<model>& models, const settings& s, const calibration_options& c,
                            const fs::path& out) {
  keeler::csv_table t;
  t.names = {"m_pl_mj", "seed", "a_pl", "e_pl", "survivors", "a_half", "a_half_sd", "root", "root_sd"};
  t.columns.assign(t.names.size(), {});
  std::ostringstream md;
  md << "# Calibration (sec. 3.2.2): a_pl tuned until tau's half-maximum radius is " << s.a_inner_k05 << " au\n\n"
     << s.particles << " parents over " << fmt(s.t_age, "%g") << " yr, grains over " << fmt(s.t_col, "%g")
     << " yr; e_pl at each trial a_pl from eq. (ll)'s rule scaled to Table 1's e_pl at "
     << "Table 1's a_pl; toms748 on a_half(a_pl) - " << s.a_inner_k05 << " au to a bracket of 0.25 au; " << c.seeds
     << " seeds from " << s.seed << ". Per seed: a_pl +- the bootstrap spread (40 "
     << "resamples of the parents: the spread of a_half over the slope a_half / a_pl) and the evaluations used. "
     << "Mean: of the seeds, +- the bootstrap spread over sqrt(seeds); the seeds' half range beside it "
     << "(for two seeds, the standard error of their mean).\n\n| M_pl (M_J) | Table 1 a_pl (au) |";
  for (int k = 0; k < c.seeds; ++k) md << " seed " << s.seed + std::uint64_t(k) << " |";
  md << " mean | seeds' half range | minus Table 1 | wall time (s) |\n|---|---|";
  for (int k = 0; k < c.seeds; ++k) md << "---|";
  md << "---|---|---|---|\n";
  for (const auto& m : models) calibrate_seeds(m, s, c, out, md, t);
  on_root([&] {
    keeler::write_csv((out / "calibration.csv").string(), t);
    keeler::replace_file((out / "calibration.md").string(), "calibration", [&](std::ostream& f) { f << md.str(); });
  });
  std::cout << "\ncalibration: " << (out / "calibration.md").string() << "\n";
}

}  // namespace fomalhaut
