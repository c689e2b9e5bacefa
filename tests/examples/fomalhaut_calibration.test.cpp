// The calibration of sec. 3.2.2, "a_pl tuned until the half-maximum radius
// is 133 au" (examples/fomalhaut/fomalhaut.hpp, calibrate_a_pl): the root
// finder on synthetic edges a_half(a_pl) with known roots.
#include "fomalhaut/fomalhaut.hpp"

#include <catch2/catch.hpp>

#include <cmath>

namespace {
// An edge that scales with a_pl (a_half = k a_pl, k = 133 / 108.6: the
// chaotic zone's scaling), and with a deterministic ripple of amplitude r
// (the finite particle number's noise, here repeatable).
fomalhaut::calibration_trial edge(double a_pl, double root, double r) {
  const double k = 133.0 / root;
  return {a_pl, 0.12, k * a_pl + r * std::sin(37.0 * a_pl), 0.2, 1000};
}
}  // namespace

TEST_CASE("Fomalhaut calibration finds the root of a smooth edge to its tolerance", "[fomalhaut][calibration]") {
  for (double root : {94.3, 108.6, 120.2}) {
    for (double guess : {root - 3.7, root + 0.4, root + 5.2}) {
      const auto r = fomalhaut::calibrate_a_pl([&](double a) { return edge(a, root, 0.0); }, 133.0, guess, 1.0, 0.05);
      INFO("root " << root << ", guess " << guess);
      CHECK(std::abs(r.a_pl - root) <= 0.025 + 1e-12);  // the middle of a bracket at most 0.05 wide
      CHECK(r.lo <= root + 1e-9);  // the root, to the rounding of k a_pl
      CHECK(r.hi >= root - 1e-9);
      CHECK(r.trials.size() <= 12);
      // The spread: the trial's a_half spread (0.2 au) over the slope 133 / root.
      CHECK(r.a_pl_sd == Approx(0.2 * root / 133.0).epsilon(0.02));
    }
  }
}

TEST_CASE("Fomalhaut calibration brackets a sign change of a noisy edge", "[fomalhaut][calibration]") {
  // With a ripple of 0.3 au (about the noise of 1000 parents), the edge is
  // not monotonic near the root; the bracket returned must still hold a
  // sign change of a_half - 133, and lie within the ripple's reach of the
  // smooth root (0.3 au / slope 1.22 = 0.25 au).
  const double root = 108.6;
  const auto r = fomalhaut::calibrate_a_pl([&](double a) { return edge(a, root, 0.3); }, 133.0, 109.0, 1.0, 0.25);
  const double flo = edge(r.lo, root, 0.3).a_half - 133, fhi = edge(r.hi, root, 0.3).a_half - 133;
  CHECK(flo * fhi <= 0);
  CHECK(r.hi - r.lo <= 0.25 + 1e-12);
  CHECK(std::abs(r.a_pl - root) < 0.25 + 0.125);
}

TEST_CASE("Fomalhaut calibration gives up with a message after its evaluations", "[fomalhaut][calibration]") {
  // An edge that never reaches the target: the bracket search walks on until
  // the evaluations run out, and says so.
  auto flat = [](double a) { return fomalhaut::calibration_trial{a, 0.1, 120.0, 0.1, 10}; };
  CHECK_THROWS_WITH(fomalhaut::calibrate_a_pl(flat, 133.0, 109.0, 1.0, 0.25, 6),
                    Catch::Contains("no root to 0.25") && Catch::Contains("within 6 evaluations"));
  CHECK_THROWS_WITH(fomalhaut::calibrate_a_pl(flat, 133.0, 109.0, 0.0, 0.25), Catch::Contains("step"));
}
