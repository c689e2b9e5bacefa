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
  // What Table 1's a_pl is good to: the paper matched the edge to K05's
  // a_inner = 133 au, itself uncertain by +-1 au, which is +-0.8 au in a_pl
  // (a_half scales as a_pl; docs/fomalhaut.md, "Calibration"). The root
  // must lie within that of 109 au, widened by 3 of its statistical
  // uncertainty: the bootstrap spread of the root (~0.25 au at ~500
  // survivors) and Table 1's rounding of a_pl to 0.5 au (sd 0.144 au), in
  // quadrature. (Measured: 108.50 au with drift revision 1, 108.35 with 2,
  // 108.10 with 3, each +-0.2: one chaotic realization of 1000 parents
  // and another; the paper-scale calibration gives 108.34 +- 0.13.)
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
  CHECK(std::abs(r.a_pl - 109.0) < 0.8 + 3 * sigma);
  CHECK(r.hi - r.lo <= c.tolerance + 1e-12);
  // The trial at e_pl scaled: at 109 au it would be Table 1's 0.123.
  CHECK(fomalhaut::calibration_e_pl(m, s, 109.0, false) == Approx(0.123).epsilon(1e-12));
}
