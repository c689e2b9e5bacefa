// The calibration of sec. 3.2.2 run for real at small scale: the 1 M_J
// model, started 2 au off Table 1's a_pl, must come back to it. Its own
// executable (label "long", ~1 min; the sanitizer build leaves it out).
#include "fomalhaut/fomalhaut.hpp"

#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <cmath>

TEST_CASE("Fomalhaut calibration at small scale lands on Table 1's a_pl for 1 M_J", "[fomalhaut][calibration]") {
  // 1000 parents over 10^7 yr, grains over 10^4 yr, one seed. Started at
  // a_pl = 111 au (Table 1: 109), e_pl from the rule scaled to Table 1's.
  // The uncertainty: the bootstrap spread of the root (~0.25 au at ~500
  // survivors) and Table 1's own rounding of a_pl to 0.5 au (a uniform error
  // of +-0.25 au: sd 0.144 au), added in quadrature; the root must lie within
  // 3 of them of 109 au. (At this scale the paper-scale run's edge at 109 au,
  // 133.54 au, predicts a root near 108.6 au, docs/fomalhaut.md.)
  auto m = fomalhaut::paper_models()[2];
  fomalhaut::settings s;
  s.particles = 1000, s.t_age = 1e7, s.t_col = 1e4, s.threads = 2;
  fomalhaut::calibration_options c;
  c.guess = 111.0;
  const auto r = fomalhaut::calibrate_model(m, s, keeler_test::fresh_temp_dir("fomalhaut_calibration"), c);
  for (const auto& x : r.trials)
    INFO("a_pl " << x.a_pl << " au, e_pl " << x.e_pl << ": " << x.survivors << " parents, a_half " << x.a_half << " +- "
                 << x.a_half_sd);
  const double sigma = std::hypot(r.a_pl_sd, 0.25 / std::sqrt(3.0));
  INFO("a_pl = " << r.a_pl << " +- " << r.a_pl_sd << " au (bracket " << r.lo << "-" << r.hi << "), " << r.trials.size()
                 << " evaluations");
  CHECK(r.a_pl_sd > 0.05);  // 1000 parents cannot pin the edge better
  CHECK(r.a_pl_sd < 0.6);
  CHECK(std::abs(r.a_pl - 109.0) < 3 * sigma);
  CHECK(r.hi - r.lo <= c.tolerance + 1e-12);
  // The trial at e_pl scaled: at 109 au it would be Table 1's 0.123.
  CHECK(fomalhaut::calibration_e_pl(m, s, 109.0, false) == Approx(0.123).epsilon(1e-12));
}
