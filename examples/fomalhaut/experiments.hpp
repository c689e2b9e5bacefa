// examples/fomalhaut/experiments.hpp — Section 3.3.2's experiments (Fig. 9):
// t_col varied for the beta = 0.2 and 0.4 grains, and the grains released
// gradually over t_col instead of at once.
#pragma once

#include "pipeline.hpp"
#include "text.hpp"

#include <keeler/keeler.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <filesystem>
#include <string>
#include <vector>

namespace fomalhaut {

/// Grains of one beta, one per body of `from` (ids grain_id(parent, k)).
inline keeler::particle_batch<> release(const keeler::particle_batch<>& from, double beta, std::size_t k) {
  keeler::particle_batch<> g;
  g.reserve(from.size());
  for (std::size_t i = 0; i < from.size(); ++i) g.push_back(grain_id(from.id(i), k), from.state(i), beta);
  return g;
}

/// One leg of Step 2's integration from t0 to t1 (years after t_age) in
/// Step 2's chunks of t_col / 10, checkpointed in dir: legs that meet at
/// chunk boundaries give, chunk for chunk, the bits of one run over their
/// whole span (each chunk starts from the checkpointed states), so the
/// state at t_col of a leg to 3 t_col is Step 2's.
inline keeler::particle_batch<> grain_leg(const settings& s, const std::vector<keeler::massive_body<>>& planets,
                                          const keeler::particle_batch<>& start, double t0, double t1,
                                          const fs::path& dir) {
  auto bs = grain_integrator(s, planets);
  const keeler::checkpoint_plan<> plan{
      .dir = dir, .chunk = s.t_col / 10, .fingerprint = {double(s.seed), double(start.size()), s.eps, t0}};
  return run_chunks(bs, start, t0, t1, plan).particles;
}

/// The surface densities of the t_col experiment: grains of each beta
/// (the paper: 0.2 and 0.4) released at t_age and taken at each of t_cols (ascending; chained legs,
/// so the one at Step 2's t_col is Step 2's).
struct tcol_result {
  std::vector<double> betas, t_cols;
  std::vector<std::vector<std::vector<double>>> density;  ///< [beta][t_col][bin]
  std::vector<std::vector<double>> mean_a;                ///< the grains' mean osculating a (about G M (1 - beta))
  /// Per beta: the mean a at the last t_col that the orbit-averaged PR drag
  /// predicts from the grains at Step 2's t_col (NaN if that is the last).
  std::vector<double> pr_predicted_mean_a;
};

inline tcol_result tcol_experiment(const settings& s, const keeler::particle_batch<>& parents,
                                   const std::vector<keeler::massive_body<>>& planets,
                                   const std::vector<double>& beta_list, const std::vector<double>& t_cols,
                                   const fs::path& dir) {
  tcol_result r{beta_list, t_cols, {}, {}, {}};
  for (std::size_t b = 0; b < beta_list.size(); ++b) {
    auto grains = release(parents, beta_list[b], b);
    double t = 0;
    r.density.emplace_back();
    r.mean_a.emplace_back();
    for (std::size_t k = 0; k < t_cols.size(); ++k) {
      grains =
          grain_leg(s, planets, grains, t, t_cols[k], dir / ("beta" + std::to_string(b)) / ("leg" + std::to_string(k)));
      t = t_cols[k];
      r.density.back().push_back(surface_density(s, grains));
      double sum = 0, rate = 0;  // of a, and of the orbit-averaged PR da/dt
      for (std::size_t i = 0; i < grains.size(); ++i) {
        const auto el = keeler::elements_from_state(grains.state(i), gm_star(s) * (1 - beta_list[b]));
        sum += el.a;
        rate += keeler::pr_drag_da_dt(gm_star(s), beta_list[b], el.a, el.e);
      }
      r.mean_a.back().push_back(grains.empty() ? NAN : sum / double(grains.size()));
      if (t == s.t_col) {
        r.pr_predicted_mean_a.push_back(
            grains.empty() ? NAN : r.mean_a.back().back() + rate / double(grains.size()) * (t_cols.back() - s.t_col));
      }
    }
  }
  return r;
}

/// The gradual release (sec. 3.3.2): release i of n at i t_col / n: the
/// parents carried on with beta = 0 (Step 2's integrator: the same planet)
/// to i t_col / n, the grains of beta released from them there and
/// integrated to t_col. Returns each release's surface density at t_col
/// (release 0 is the single release of Step 2).
inline std::vector<std::vector<double>> gradual_release(const settings& s, const keeler::particle_batch<>& parents,
                                                        const std::vector<keeler::massive_body<>>& planets, double beta,
                                                        int n, const fs::path& dir) {
  std::vector<std::vector<double>> out;
  keeler::particle_batch<> carried = parents;
  const double dt = s.t_col / n;
  for (int i = 0; i < n; ++i) {
    const double t_release = i * dt;
    if (i > 0) carried = grain_leg(s, planets, carried, (i - 1) * dt, t_release, dir / ("parents" + std::to_string(i)));
    const auto grains =
        grain_leg(s, planets, release(carried, beta, 0), t_release, s.t_col, dir / ("release" + std::to_string(i)));
    out.push_back(surface_density(s, grains));
  }
  return out;
}

/// The peak-normalized profile.
inline std::vector<double> normalized(std::vector<double> f) {
  const double peak = *std::max_element(f.begin(), f.end());
  if (peak > 0)
    for (double& x : f) x /= peak;
  return f;
}
/// The largest difference of two profiles, each normalized to its peak.
inline double largest_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  const auto na = normalized(a), nb = normalized(b);
  for (std::size_t i = 0; i < na.size(); ++i) d = std::max(d, std::abs(na[i] - nb[i]));
  return d;
}

/// What the example reads off the experiments of sec. 3.3.2 (Fig. 9), 1 M_J
/// only: per beta (0.2, 0.4) and t_col factor, the largest difference of the
/// peak-normalized profile from the one at t_col, the half-maximum radius,
/// the grains' mean a and the mean a that the orbit-averaged PR drag
/// predicts from the t_col grains; Step 2's profile reproduced bit for bit
/// by the leg to t_col; the gradual release.
struct tcol_summary {
  bool experiments = false;
  tcol_result tcol;
  std::vector<std::vector<double>> tcol_largest_difference, tcol_a_half;
  bool tcol_matches_step2 = false;
  double gradual_largest_difference = 0, gradual_a_half = 0, single_a_half = 0;
  double t_experiments = 0;
};

/// Sec. 3.3.2's experiments (Fig. 9) for one model: t_col varied for beta =
/// 0.2 and 0.4, and the gradual release of beta = 0.2 grains.
inline void run_experiments(tcol_summary& r, const settings& s, const fs::path& dir, const step1_result& s1,
                            const std::vector<keeler::beta_profile<double>>& step2_profiles) {
  const auto t0 = std::chrono::steady_clock::now();
  r.experiments = true;
  const std::vector<double> exp_betas = {0.2, 0.4};
  std::vector<double> t_cols;
  t_cols.reserve(s.tcol_factors.size());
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

}  // namespace fomalhaut
