// Bulirsch-Stoer down to the double-precision floor: test particles
// perturbed by the ANCHORS planet over ten orbits, against a reference
// integrated in long double (64-bit mantissa) by Boost.Odeint's
// Runge-Kutta-Fehlberg 7(8) at a tolerance of 1e-19, an independent method
// whose own error is bounded here by its distance from a 1e-17 run. Both see
// the same planet (the fixed-orbit table, in double: its error against the
// exact Kepler orbit is tested in systems/fixed_orbits.test.cpp), so the
// difference is the integrator's alone.
#include <keeler/forces/radiation.hpp>
#include <keeler/integrate/bulirsch_stoer.hpp>
#include <keeler/systems/fixed_orbits.hpp>

#include "support/anchors_system.hpp"

#include <boost/numeric/odeint.hpp>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace {
using keeler_test::anchors;
using LD = long double;
using state6 = std::vector<LD>;  // (std::array trips GCC's maybe-uninitialized in odeint's copies)
using fixed = keeler::fixed_orbit_planets<>;

struct floor_setup {
  double beta;
  fixed planets{anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}}};
  keeler::particle_batch<> start;
  double t_end = 0;

  explicit floor_setup(double b) : beta(b) {
    // Eight grains at a = 140-145 au, e = 0.11, outside the planet's chaotic
    // zone (which would amplify any error), ten orbits of the first.
    for (int k = 0; k < 8; ++k) {
      const auto el =
          keeler::orbital_elements<>::from_mean_anomaly(140.0 + 0.7 * k, 0.11, 0.01, 0.3 + k, -0.3 - k, 1.0 + 2.3 * k);
      start.push_back(k, keeler::state_from_elements(el, anchors::gm_star()), beta);
    }
    t_end = 10 * 2 * std::numbers::pi * std::sqrt(std::pow(140.0, 3) / (anchors::gm_star() * (1 - beta)));
  }

  // The heliocentric equation of motion in long double: the star, the
  // planet (direct and indirect terms), radiation pressure and PR drag
  // (Burns, Lamy & Soter 1979, eq. 5, to first order in v/c).
  state6 reference(std::size_t k, LD tol) const {
    const LD gms = anchors::gm_star(), gmp = anchors::gm_planet();
    const LD inv_c = LD(1) / keeler::constants::c_v<LD>;
    auto rhs = [&](const state6& y, state6& d, LD t) {
      const double td = double(t);
      double px, py, pz, inv_r3;
      planets.planet_positions(0, 1, &td, &px, &py, &pz, &inv_r3);
      const LD r2 = y[0] * y[0] + y[1] * y[1] + y[2] * y[2], r = std::sqrt(r2);
      const LD dx = px - y[0], dy = py - y[1], dz = pz - y[2];
      const LD d2 = dx * dx + dy * dy + dz * dz, g = gmp / (d2 * std::sqrt(d2));
      const LD rp2 = LD(px) * px + LD(py) * py + LD(pz) * pz, h = gmp / (rp2 * std::sqrt(rp2));
      const LD hx = y[0] / r, hy = y[1] / r, hz = y[2] / r, vr = y[3] * hx + y[4] * hy + y[5] * hz;
      const LD fr = gms * beta / r2, fs = -gms / (r2 * r);
      d[0] = y[3], d[1] = y[4], d[2] = y[5];
      d[3] = fs * y[0] + g * dx - h * px + fr * (hx - (vr * hx + y[3]) * inv_c);
      d[4] = fs * y[1] + g * dy - h * py + fr * (hy - (vr * hy + y[4]) * inv_c);
      d[5] = fs * y[2] + g * dz - h * pz + fr * (hz - (vr * hz + y[5]) * inv_c);
    };
    namespace odeint = boost::numeric::odeint;
    const auto s = start.state(k);
    state6 y{s.r[0], s.r[1], s.r[2], s.v[0], s.v[1], s.v[2]};
    auto stepper = odeint::make_controlled(tol, tol, odeint::runge_kutta_fehlberg78<state6, LD>());
    odeint::integrate_adaptive(stepper, rhs, y, LD(0), LD(t_end), LD(1));
    return y;
  }

  static double distance(const state6& ref, const keeler::vec3<>& r) {
    LD d2 = 0, n2 = 0;
    for (int q = 0; q < 3; ++q) d2 += (ref[q] - r[q]) * (ref[q] - r[q]), n2 += ref[q] * ref[q];
    return double(std::sqrt(d2 / n2));
  }
};

// The median and the largest relative position error of the eight grains.
std::pair<double, double> errors(const floor_setup& s, const std::vector<state6>& ref, double eps) {
  keeler::bulirsch_stoer<fixed, keeler::radiation_force<>> bs(s.planets, {.eps_rel = eps, .eps_abs = 0});
  auto b = s.start;
  bs.integrate(b, 0, s.t_end);
  std::vector<double> e;
  for (std::size_t k = 0; k < b.size(); ++k) e.push_back(floor_setup::distance(ref[k], b.position(k)));
  std::sort(e.begin(), e.end());
  return {0.5 * (e[3] + e[4]), e.back()};
}
}  // namespace

TEST_CASE("Bulirsch-Stoer reaches the double-precision floor over ten orbits", "[bulirsch_stoer]") {
  for (const double beta : {0.0, 0.1}) {
    const floor_setup s(beta);
    std::vector<state6> ref;
    double ref_err = 0;
    for (std::size_t k = 0; k < s.start.size(); ++k) {
      ref.push_back(s.reference(k, 1e-19L));
      const state6 coarse = s.reference(k, 1e-17L);
      ref_err = std::max(ref_err,
                         floor_setup::distance(ref.back(), {double(coarse[0]), double(coarse[1]), double(coarse[2])}));
    }
    INFO("beta = " << beta << ", reference 1e-17 vs 1e-19: " << ref_err);
    REQUIRE(ref_err < 1e-14);  // the reference is good to far below the floor tested
    std::vector<double> median;
    for (const double eps : {1e-8, 1e-10, 1e-12, 1e-15}) {
      const auto [med, worst] = errors(s, ref, eps);
      INFO("beta = " << beta << ", eps = " << eps << ": median " << med << ", largest " << worst);
      median.push_back(med);
      if (eps == 1e-15) {
        // The floor with the default max_columns = 5, seen 3.9e-14 - 5.4e-14
        // (median) and 1.1e-13 - 1.9e-13 (largest) on AMD Zen 3. With
        // max_columns = 8 (the default before) it was 1.2e-12 - 2.3e-12 and
        // 3.6e-12 - 4.7e-12: the high columns amplify the increments'
        // rounding by their Lebesgue constant (docs/bulirsch_stoer.md); before
        // the increments were carried with compensated sums, 5.8e-12 -
        // 6.9e-12 and 2.2e-11 - 4.1e-11.
        CHECK(med < 2e-13);
        CHECK(worst < 1e-12);
      }
    }
    // Above the floor the error is proportional to the tolerance: the
    // log-log slope from eps = 1e-8 to 1e-12, seen 1.03 - 1.18 (a single
    // number from two medians of eight grains: within 0.3 of 1), with a
    // constant of ~100 (the phase drift of each step's energy error over
    // ten orbits; seen 6.2e-7 - 8.9e-7 at eps = 1e-8).
    const double slope = std::log10(median[0] / median[2]) / 4;
    INFO("slope " << slope);
    CHECK(std::abs(slope - 1) < 0.3);
    CHECK(median[0] < 1e3 * 1e-8);
  }
}
