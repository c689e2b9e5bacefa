// kepler_sweep — the Kepler drift over many random conics.
//
//   kepler_sweep [--count N] [--seed S] [--threads T] [--first I]
//
// Conic i of seed S is a pure function of (S, i) (splitmix64 of a counter,
// so any range can be rerun alone: --first I --count 1 reproduces one case).
// Two families, half each:
//   * Cartesian: |r| = 10^U(-3, 5) au, |v| = 10^U(-2, log10 30) times the
//     circular speed, both directions isotropic;
//   * elements: periapsis q = 10^U(-3, 5) au and e one of: U(0, 0.99);
//     1 - 10^U(-14, -2) (e -> 1-); exactly 1; 1 + 10^U(-14, -2);
//     10^U(log10 1.01, 4) (to e = 10^4); isotropic orientation, true anomaly
//     uniform over the conic, halved until |r| <= 10^5 au.
// GM = 4 pi^2 10^U(-6, 1) au^3/yr^2; dt = +-10^U(-6, 6) periods, the period
// 2 pi sqrt(a^3/GM) of an ellipse, or of the circular orbit at |r0|.
//
// For each conic, with eps the double epsilon:
//   * the drift converges and the state is finite;
//   * energy:   |E1 - E0| / (v0^2/2 + GM/r0 + v1^2/2 + GM/r1) / eps,
//     the change against the round-off of the terms E is made of, over
//     r_max / r_min (below);
//   * angular momentum: |h1 - h0| / (r0 v0 + r1 v1) / eps, likewise;
//   * forward then back: |r_back - r0| / (kappa r0) / eps. For one leg,
//     kappa = (r_max / r0) (r_max / r_min) with r_min, r_max the extreme
//     radii of the arc (r0, r1, and q or Q where the arc passes them): an
//     error eps r_max made at the far end is eps r_max / r_min of the near
//     one, the cancellation in r1 = f r0 + g v0. An ellipse multiplies this
//     by sqrt((1 + e)/(1 - e)) (1 + 1.5 n |dt|): an error eps in a shifts
//     the mean anomaly by 1.5 eps n dt, and a phase error dM moves the body
//     by up to a sqrt((1 + e)/(1 - e)) dM (at periapsis). The round trip of
//     a hyperbolic flyby has one more r_max / r_min: the return leg turns
//     the first leg's error in the impact parameter into an error of the
//     asymptote's direction, magnified by r_max / q;
//   * batched = scalar: the same conic through the batched drift (all
//     conics of a block share dt = 1 after the rescaling v -> v dt,
//     GM -> GM dt^2, the same orbit up to rounding) against the scalar
//     drift of the same rescaled input: |r_batch - r_scalar| / (kappa r) / eps.
// Prints the count, failures, the worst of each measure with the conic that
// gave it (hex floats: paste into a unit test), and exits non-zero when a
// drift failed or a measure exceeds its bound (keeler_test::sweep::bound).
#include "support/kepler_sweep.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <mutex>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

namespace {
using namespace keeler_test::sweep;

struct worst {
  double value = 0;
  std::uint64_t index = 0;
  void see(double x, std::uint64_t i) {
    if (x > value || x != x) value = x, index = i;
  }
};

struct stats {
  std::uint64_t tried = 0, failed = 0, universal = 0;
  std::array<std::uint64_t, 6> per_family{};
  worst energy, angular, back, batch;
  std::vector<std::uint64_t> failures;  // the first few
  void merge(const stats& o) {
    tried += o.tried, failed += o.failed, universal += o.universal;
    for (int k = 0; k < 6; ++k) per_family[k] += o.per_family[k];
    for (auto [a, b] : {std::pair{&energy, &o.energy}, {&angular, &o.angular}, {&back, &o.back}, {&batch, &o.batch}})
      if (b->value > a->value || b->value != b->value) *a = *b;
    for (auto f : o.failures)
      if (failures.size() < 20) failures.push_back(f);
  }
};

void sweep(std::uint64_t seed, std::uint64_t first, std::uint64_t last, stats& st) {
  constexpr std::size_t block = 256;
  keeler::particle_batch<double> batch;
  std::vector<double> gm_scaled;
  std::vector<conic> conics;
  std::vector<std::uint64_t> idx;
  auto flush_batch = [&] {
    if (batch.size() == 0) return;
    auto copy = batch;
    const auto res = keeler::kepler_drift(copy, 1.0, std::span<const double>(gm_scaled));
    std::size_t next_failed = 0;
    for (std::size_t j = 0; j < copy.size(); ++j) {
      const bool batch_failed = next_failed < res.failed.size() && res.failed[next_failed] == j;
      if (batch_failed) ++next_failed;
      vec r = batch.position(j), v = batch.velocity(j);
      const bool scalar_ok = keeler::kepler_drift(r, v, 1.0, gm_scaled[j]).ok();
      if (batch_failed != !scalar_ok) {
        st.batch.see(std::numeric_limits<double>::infinity(), idx[j]);
        continue;
      }
      if (!scalar_ok) continue;  // counted by the scalar sweep
      conic scaled = conics[j];
      scaled.v *= scaled.dt, scaled.gm *= scaled.dt * scaled.dt, scaled.dt = 1;
      const arc ar = arc_of(scaled, r, v);
      st.batch.see((copy.position(j) - r).norm() / (kappa(scaled, ar) * scaled.r.norm()) / eps, idx[j]);
    }
    batch = {}, gm_scaled.clear(), conics.clear(), idx.clear();
  };
  for (std::uint64_t i = first; i < last; ++i) {
    const conic c = draw_conic(seed, i);
    ++st.tried, ++st.per_family[c.family];
    const measures m = measure(c);
    st.universal += m.used_universal;
    if (!m.ok) {  // failed (or not finite), forward or back
      ++st.failed;
      if (st.failures.size() < 20) st.failures.push_back(i);
      continue;
    }
    st.energy.see(m.energy, i);
    st.angular.see(m.angular, i);
    st.back.see(m.back, i);
    // The batched drift of the rescaled conic (dt = 1 for the whole block).
    const vec v_scaled = c.v * c.dt;
    const double gm_s = c.gm * c.dt * c.dt;
    if (std::isfinite(gm_s) && gm_s > 0 && v_scaled.allFinite()) {
      batch.push_back(i, c.r, v_scaled);
      gm_scaled.push_back(gm_s), conics.push_back(c), idx.push_back(i);
      if (batch.size() == block) flush_batch();
    }
  }
  flush_batch();
}

void print_conic(const char* what, std::uint64_t seed, const worst& w) {
  const conic c = draw_conic(seed, w.index);
  std::printf("  %-16s %10.3g eps  (conic %llu, %s)\n", what, w.value, (unsigned long long)w.index,
              family_name[c.family]);
  std::printf("      r = {%a, %a, %a}, v = {%a, %a, %a}, gm = %a, dt = %a\n", c.r.x(), c.r.y(), c.r.z(), c.v.x(),
              c.v.y(), c.v.z(), c.gm, c.dt);
}
}  // namespace

int main(int argc, char** argv) {
  std::uint64_t count = 1000000, seed = 1, first = 0;
  unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto value = [&]() -> std::uint64_t {
      if (a + 1 >= argc) {
        std::fprintf(stderr, "kepler_sweep: %s needs a value\n", arg.c_str());
        std::exit(2);
      }
      char* end = nullptr;
      const char* text = argv[++a];
      const double x = std::strtod(text, &end);  // accepts 1e8
      if (end == text || *end != '\0' || !(x >= 0) || x > 1e15 || x != std::floor(x)) {
        std::fprintf(stderr, "kepler_sweep: %s %s: must be a whole number >= 0\n", arg.c_str(), text);
        std::exit(2);
      }
      return std::uint64_t(x);
    };
    if (arg == "--count")
      count = value();
    else if (arg == "--seed")
      seed = value();
    else if (arg == "--first")
      first = value();
    else if (arg == "--threads")
      threads = unsigned(std::max<std::uint64_t>(1, value()));
    else {
      std::fprintf(stderr, "kepler_sweep: unknown option %s (--count, --seed, --first, --threads)\n", arg.c_str());
      return 2;
    }
  }
  std::vector<stats> per(threads);
  std::vector<std::thread> pool;
  std::atomic<std::uint64_t> next{first};
  const std::uint64_t end = first + count, chunk = 4096;
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (;;) {
        const std::uint64_t b = next.fetch_add(chunk);
        if (b >= end) break;
        sweep(seed, b, std::min(end, b + chunk), per[t]);
      }
    });
  for (auto& th : pool) th.join();
  stats st;
  for (const auto& p : per) st.merge(p);
  std::sort(st.failures.begin(), st.failures.end());
  std::printf("kepler_sweep: seed %llu, conics %llu..%llu: %llu tried (", (unsigned long long)seed,
              (unsigned long long)first, (unsigned long long)(end - 1), (unsigned long long)st.tried);
  for (int k = 0; k < 6; ++k)
    std::printf("%s%s %llu", k ? ", " : "", family_name[k], (unsigned long long)st.per_family[k]);
  std::printf("), %llu through the universal solver\n", (unsigned long long)st.universal);
  std::printf("  failed or not finite: %llu\n", (unsigned long long)st.failed);
  for (auto i : st.failures) {
    const conic c = draw_conic(seed, i);
    std::printf("  failure: conic %llu (%s) r = {%a, %a, %a}, v = {%a, %a, %a}, gm = %a, dt = %a\n",
                (unsigned long long)i, family_name[c.family], c.r.x(), c.r.y(), c.r.z(), c.v.x(), c.v.y(), c.v.z(),
                c.gm, c.dt);
  }
  std::printf("worst (bound %g eps each):\n", bound);
  print_conic("energy", seed, st.energy);
  print_conic("ang. momentum", seed, st.angular);
  print_conic("forward-back", seed, st.back);
  print_conic("batch-scalar", seed, st.batch);
  const bool pass = st.failed == 0 && st.energy.value <= bound && st.angular.value <= bound && st.back.value <= bound &&
                    st.batch.value <= bound;
  std::printf("%s\n", pass ? "PASS" : "FAIL");
  return pass ? 0 : 1;
}
