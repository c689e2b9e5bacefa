// The Fomalhaut example's procedure (examples/fomalhaut/fomalhaut.hpp):
// its initial conditions against Chiang et al. (2009) sec. 3.1.1, its
// checkpoints, and the whole pipeline at small scale against the paper's
// inner edge.
#include "fomalhaut/fomalhaut.hpp"

#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace {
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) { return keeler_test::fresh_temp_dir("fomalhaut_" + name); }

const fomalhaut::model& model_1mj() { return fomalhaut::paper_models()[2]; }
}  // namespace

TEST_CASE("Fomalhaut Step 1 initial conditions follow sec. 3.1.1", "[fomalhaut]") {
  fomalhaut::settings s;
  s.particles = 3000;
  const auto& m = model_1mj();
  std::vector<double> inc0;
  const auto b = fomalhaut::parents_start(m, s, &inc0);
  REQUIRE(b.size() == s.particles);
  double a_sum = 0, i_sum = 0, worst_e = 0, worst_varpi = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const auto el = keeler::elements_from_state(b.state(k), fomalhaut::gm_star(s));
    CHECK(el.a >= m.a_min - 1e-9);
    CHECK(el.a <= s.a_max + 1e-9);
    CHECK(el.inc >= 0);
    CHECK(el.inc <= s.i_max);
    CHECK(std::abs(el.inc - inc0[k]) < 1e-12);
    a_sum += el.a, i_sum += el.inc;
    // e = e_forced(a) of eq. (ll), apsides aligned with the planet (varpi = 0).
    worst_e = std::max(worst_e, std::abs(el.e - keeler::forced_eccentricity(m.a_pl, m.e_pl_table, el.a)));
    worst_varpi = std::max(worst_varpi, std::abs(std::remainder(el.Omega + el.omega, 2 * std::numbers::pi)));
  }
  CHECK(worst_e < 1e-13);
  CHECK(worst_varpi < 1e-9);
  // Uniform distributions: means within 4 standard errors.
  const double n = double(b.size());
  CHECK(std::abs(a_sum / n - 130) < 4 * (20 / std::sqrt(12.0)) / std::sqrt(n));
  CHECK(std::abs(i_sum / n - 0.0125) < 4 * (0.025 / std::sqrt(12.0)) / std::sqrt(n));
  // The planet at periastron on the +x axis (varpi_pl = 0), in the x-y plane.
  const auto pl = fomalhaut::planet_start(m, s);
  CHECK(pl.r.x() == Approx(m.a_pl * (1 - m.e_pl_table)).epsilon(1e-13));
  CHECK(std::abs(pl.r.y()) < 1e-12);
  CHECK(pl.r.z() == 0.0);
  CHECK(std::abs(pl.v.x()) < 1e-14);
  // The paper's rule for e_pl (eq. ll at 140.7 au, e = 0.11) gives ~2% more
  // than Table 1 (docs/secular.md).
  CHECK(fomalhaut::e_pl_from_rule(m) == Approx(0.12537).epsilon(1e-4));
}

TEST_CASE("Fomalhaut Step 1 resumes its checkpoint and refuses another seed's", "[fomalhaut]") {
  // The chunked run itself is tested in tests/integrate/ensemble.test.cpp;
  // here: the example's fingerprint covers its initial conditions.
  fomalhaut::settings s;
  s.particles = 100;
  s.chunk = 100 * s.dt;
  s.t_age = 3 * s.chunk;
  const auto& m = fomalhaut::paper_models()[4];
  const fs::path dir = fresh_dir("resume");
  CHECK(fomalhaut::run_step1(m, s, dir, 1).chunks_run == 1);
  const auto rest = fomalhaut::run_step1(m, s, dir);
  CHECK(rest.chunks_run == 2);
  CHECK(rest.t == Approx(s.t_age).epsilon(1e-12));
  fomalhaut::settings other = s;
  other.seed = 7;
  CHECK_THROWS_AS(fomalhaut::run_step1(m, other, dir), keeler::invalid_input);
}

TEST_CASE("Fomalhaut Steps 1-4 at small scale: the 1 M_J planet puts the edge at 133 au", "[fomalhaut]") {
  // The paper's central result (sec. 3.2.2): with a_pl = 109 au, e_pl =
  // 0.123, the half-maximum radius of tau is K05's a_inner = 133 au (their
  // fit uncertainty: +-1 au). Here 2000 parents over 10^6 yr instead of 10^4
  // over 10^8 yr, grains over 10^4 yr: the edge is ~0.6 au further in at
  // 10^6 yr than at 10^8 yr (measured with the example: 132.96 vs 133.57
  // au), so the test allows 133 +- 1.5 au. Sharpness delta (paper 0.034):
  // below 0.06, the 3 M_J model's value; the peak in the birth ring.
  fomalhaut::settings s;
  s.particles = 2000;
  s.t_age = 1e6;
  s.chunk = 1e6;
  s.t_col = 1e4;
  s.threads = 2;
  const auto& m = model_1mj();
  const auto dir = fresh_dir("small");
  const auto s1 = fomalhaut::run_step1(m, s, dir);
  // Stable share after 10^6 yr above the paper's after 10^8 yr (41.9%): the
  // chaotic zone keeps emptying.
  CHECK(double(s1.survivors.size()) / double(s.particles) > 0.419);
  const std::vector<double> betas(fomalhaut::betas.begin(), fomalhaut::betas.end());
  const auto all = fomalhaut::run_step2(m, s, s1.survivors, s1.planet, betas, dir);
  std::vector<keeler::beta_profile<double>> profiles;
  for (std::size_t k = 0; k < betas.size(); ++k) {
    const auto grains = fomalhaut::grains_of(all, k);
    // "few if any dust particles are discarded" (sec. 3.1.2) below 10 M_J.
    CHECK(double(grains.size()) >= 0.99 * double(s1.survivors.size()));
    for (std::size_t i = 0; i < grains.size(); ++i) REQUIRE(grains.beta()[i] == betas[k]);
    profiles.push_back({betas[k], fomalhaut::surface_density(s, grains)});
  }
  const auto edge = fomalhaut::measure_edge(m, s, keeler::optical_depth(profiles, s.q));
  WARN("small-scale 1 M_J run: " << s1.survivors.size() << " of 2000 stable after 1e6 yr; a_half = "
       << edge.tau.a_half << " au, peak at " << edge.tau.a_peak << " au, delta = " << edge.tau.delta
       << ", coefficient " << edge.coefficient);
  CHECK(std::abs(edge.tau.a_half - 133.0) < 1.5);
  CHECK(edge.tau.delta < 0.06);
  CHECK(edge.tau.a_peak > 130);
  CHECK(edge.tau.a_peak < 145);
}
