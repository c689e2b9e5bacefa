#include <keeler/core/kepler_drift.hpp>

#include "support/anchors_system.hpp"
#include "support/kepler_sweep.hpp"
#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cfenv>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

using keeler::cartesian_state;
using keeler::orbital_elements;
using keeler::vec3;
using keeler_test::eps;
using keeler_test::rel_err;

namespace {
constexpr double pi = std::numbers::pi;
constexpr double gm_star = 39.476926421 * 2.3;  // the ANCHORS star, 2.3 Msun

double energy(const cartesian_state<>& s, double gm) { return 0.5 * s.v.squaredNorm() - gm / s.r.norm(); }

// The analytic reference for the exact double start state s0: its elements
// in long double, the mean anomaly advanced by n dt, back to a state. Working
// in long double keeps the reference's own round-off 11 bits below ours.
cartesian_state<> analytic(const cartesian_state<>& s0, double dt, double gm) {
  using L = long double;
  const auto el = keeler::elements_from_state(keeler::vec3<L>(s0.r.cast<L>()), keeler::vec3<L>(s0.v.cast<L>()), L(gm));
  const L n = std::sqrt(L(gm) / std::pow(std::abs(el.a), L(3)));
  auto moved =
      orbital_elements<L>::from_mean_anomaly(el.a, el.e, el.inc, el.Omega, el.omega, el.mean_anomaly() + n * L(dt));
  const auto sl = keeler::state_from_elements(moved, L(gm));
  return {sl.r.cast<double>(), sl.v.cast<double>()};
}
cartesian_state<> analytic(const orbital_elements<>& el, double dt, double gm) {
  return analytic(keeler::state_from_elements(el, gm), dt, gm);
}

// An independent reference for a hyperbola in long double, by the absolute
// hyperbolic anomaly and the perifocal frame (not the f and g functions, and
// not the true anomaly, which far out holds too few digits of H): H0 from
// e sinh H0 = r.v / sqrt(GM |a|), M advanced by n dt, H from Kepler's
// equation, r = |a| ((e - cosh H) P + sqrt(e^2 - 1) sinh H Q).
cartesian_state<> analytic_hyperbolic(const cartesian_state<>& s0, double dt, double gm) {
  using L = long double;
  using std::sqrt, std::asinh, std::sinh, std::cosh;
  const keeler::vec3<L> r = s0.r.cast<L>(), v = s0.v.cast<L>();
  const L GM = gm, r0 = r.norm();
  const L abs_a = GM / (v.squaredNorm() - 2 * GM / r0);
  const keeler::vec3<L> h = r.cross(v);
  const keeler::vec3<L> e_vec = v.cross(h) / GM - r / r0;
  const L e = e_vec.norm();
  const keeler::vec3<L> P = e_vec / e, Q = h.cross(P) / h.norm();
  const L n = sqrt(GM / (abs_a * abs_a * abs_a));
  const L H0 = asinh(r.dot(v) / sqrt(GM * abs_a) / e);
  const L H = keeler::hyperbolic_from_mean(e * sinh(H0) - H0 + n * L(dt), e);
  const L b = abs_a * sqrt(e * e - 1);
  const keeler::vec3<L> rn = abs_a * (e - cosh(H)) * P + b * sinh(H) * Q;
  const L Hdot = n / (e * cosh(H) - 1);
  const keeler::vec3<L> vn = -abs_a * sinh(H) * Hdot * P + b * cosh(H) * Hdot * Q;
  return {rn.cast<double>(), vn.cast<double>()};
}

// The ANCHORS test system's particles (tests/support/anchors_system.hpp).
keeler::particle_batch<> anchors_batch(std::size_t n, unsigned seed) {
  return keeler_test::anchors::particles(n, seed);
}
}  // namespace

TEST_CASE("polynomial sincos against the C library", "[kepler_drift][sincos]") {
  std::mt19937_64 rng(5);
  keeler_test::uniform_real wide(-1e5, 1e5), narrow(-pi / 4, pi / 4);
  double worst_abs = 0, worst_rel = 0;
  int masks_differ = 0;  // the vector form (bit masks) against plain selects, bitwise
  for (int k = 0; k < 200000; ++k) {
    const double x = wide(rng);
    const auto sc = keeler::detail::polynomial_sincos(x);
    const auto sp = keeler::detail::polynomial_sincos<false>(x);
    masks_differ += std::bit_cast<std::uint64_t>(sc.s) != std::bit_cast<std::uint64_t>(sp.s) ||
                    std::bit_cast<std::uint64_t>(sc.c) != std::bit_cast<std::uint64_t>(sp.c);
    const long double xl = x;
    worst_abs = std::max({worst_abs, double(std::abs(sc.s - std::sin(xl))), double(std::abs(sc.c - std::cos(xl)))});
    const double t = narrow(rng);
    const auto st = keeler::detail::polynomial_sincos(t);
    worst_rel = std::max({worst_rel, double(std::abs((st.s - std::sin((long double)t)) / std::sin((long double)t))),
                          double(std::abs((st.c - std::cos((long double)t)) / std::cos((long double)t)))});
  }
  INFO("worst abs error " << worst_abs / eps<double> << " eps, rel " << worst_rel / eps<double> << " eps");
  CHECK(worst_abs < 1.5 * eps<double>);
  CHECK(worst_rel < 2 * eps<double>);
  CHECK(masks_differ == 0);
}

TEST_CASE("polynomial sincos gives 1 - cos x without cancellation", "[kepler_drift][sincos]") {
  // The drift's f and g need 1 - cos x at small x (x: the step's change of
  // eccentric anomaly), where 1 - (cos x) loses ~eps / x^2 of itself. The
  // reference is 2 sin^2(x/2) in long double, free of that cancellation.
  std::mt19937_64 rng(6);
  keeler_test::uniform_real u01(0, 1);
  double worst_rel = 0, worst_abs = 0;
  int masks_differ = 0;
  for (int k = 0; k < 200000; ++k) {
    // |x| log-uniform from 1e-12 to pi (relative error), and uniform to 1e3 (absolute).
    const double x = (k % 2 ? 1 : -1) * std::pow(10.0, -12 + (12 + std::log10(pi)) * u01(rng));
    const auto sc = keeler::detail::polynomial_sincos(x);
    const auto sp = keeler::detail::polynomial_sincos<false>(x);
    masks_differ += std::bit_cast<std::uint64_t>(sc.omc) != std::bit_cast<std::uint64_t>(sp.omc);
    const long double h = std::sin((long double)x / 2), ref = 2 * h * h;
    worst_rel = std::max(worst_rel, double(std::abs((sc.omc - ref) / ref)));
    const double w = 1e3 * (2 * u01(rng) - 1);
    const long double hw = std::sin((long double)w / 2);
    worst_abs = std::max(worst_abs, double(std::abs(keeler::detail::polynomial_sincos(w).omc - 2 * hw * hw)));
  }
  INFO("1 - cos x: worst rel error " << worst_rel / eps<double> << " eps for |x| <= pi, abs "
                                     << worst_abs / eps<double> << " eps for |x| <= 1e3");
  CHECK(worst_rel < 3 * eps<double>);
  CHECK(worst_abs < 2 * eps<double>);
  CHECK(masks_differ == 0);
}

TEST_CASE("drift matches analytic mean-anomaly propagation for ellipses", "[kepler_drift]") {
  std::mt19937_64 rng(21);
  keeler_test::uniform_real u01(0, 1);
  double worst = 0;
  for (int k = 0; k < 20000; ++k) {
    const double e = k % 10 == 0 ? 0.9999 : 0.999 * u01(rng);
    const orbital_elements<> el{std::pow(10.0, -1 + 4 * u01(rng)),
                                e,
                                pi * u01(rng),
                                2 * pi * u01(rng),
                                2 * pi * u01(rng),
                                pi * (2 * u01(rng) - 1)};
    const double period = 2 * pi * std::sqrt(std::pow(el.a, 3) / gm_star);
    const double dt = period * (u01(rng) - 0.5) * (k % 3 == 0 ? 20.0 : 0.1);
    auto s = keeler::state_from_elements(el, gm_star);
    REQUIRE(keeler::kepler_drift(s, dt, gm_star).ok());
    const auto ref = analytic(el, dt, gm_star);
    // Conditioning: a relative error delta in the period (from the state's
    // energy) shifts the phase by 2 pi delta per period, and a phase error
    // moves the position by up to v / (n r) = sqrt(1 + e) / (1 - e)^(3/2) of
    // itself (at periapsis).
    const double cond = (1 + std::abs(dt) / period) * std::sqrt(1 + e) / std::pow(1 - e, 1.5);
    worst = std::max(worst, rel_err(s.r, ref.r) / cond / eps<double>);
  }
  INFO("drift vs analytic, ellipses: worst |dr|/r / cond = " << worst << " eps");
  // cond is a first-order estimate; a few dozen roundings enter the state
  // (seen: up to ~130 eps after scaling).
  CHECK(worst < 256);
}

TEST_CASE("the Wisdom-Holman regime: ANCHORS particles over one 15000 d step", "[kepler_drift]") {
  // 10^4 particles, a = 120-140 au, e ~ 0.11, dt = 15000 d (n dt ~ 0.25):
  // the drift the Wisdom-Holman map calls 2.4e6 times per particle.
  const auto batch = anchors_batch(10000, 34);
  auto drifted = batch;
  const double dt = 15000 / 365.25;
  const auto rep = keeler::kepler_drift(drifted, dt, gm_star);
  REQUIRE(rep.ok());
  CHECK(rep.universal == 0);  // all on the vectorized path
  double worst = 0;
  for (std::size_t i = 0; i < batch.size(); ++i)
    worst = std::max(worst, rel_err(drifted.position(i), analytic(batch.state(i), dt, gm_star).r));
  INFO("ANCHORS regime: worst |dr|/r against the analytic orbit " << worst / eps<double> << " eps");
  CHECK(worst < 8 * eps<double>);
}

TEST_CASE("drift matches analytic propagation for hyperbolas", "[kepler_drift]") {
  std::mt19937_64 rng(22);
  keeler_test::uniform_real u01(0, 1);
  double worst = 0;
  for (int k = 0; k < 5000; ++k) {
    const double e = 1 + std::pow(10.0, -4 + 6 * u01(rng));  // 1.0001 .. 101
    const double f_inf = std::acos(-1 / e);
    const orbital_elements<> el{
        -std::pow(10.0, -1 + 4 * u01(rng)), e, pi * u01(rng), 2 * pi * u01(rng), 2 * pi * u01(rng),
        0.9 * f_inf * (2 * u01(rng) - 1)};
    const double n = std::sqrt(gm_star / std::pow(-el.a, 3));
    const double dt = (u01(rng) - 0.5) * 20 / n;
    auto s = keeler::state_from_elements(el, gm_star);
    const auto ref = analytic(el, dt, gm_star);
    if (1 + e * std::cos(keeler::elements_from_state(ref, gm_star).f) < 1e-3) continue;
    REQUIRE(keeler::kepler_drift(s, dt, gm_star).ok());
    worst = std::max(worst, rel_err(s.r, ref.r) / eps<double>);
  }
  INFO("worst hyperbolic |dr|/r = " << worst << " eps");
  CHECK(worst < 4096);
}

TEST_CASE("the universal-variable lanes' Stumpff series are c2 and c3 to round-off",
          "[kepler_drift][universal_lanes]") {
  // c2 = (1 - cos sqrt z) / z, c3 = (sqrt z - sin sqrt z) / z^1.5 for z > 0,
  // the cosh/sinh forms for z < 0, in long double, over the kernel's range
  // |z| < 4. With X = 1, r0 = eta0 = dt = 0 and zeta0 = 1 the terms give
  // G2 = c2 and F = G3 = c3.
  using L = long double;
  double worst = 0;
  for (int k = -400; k <= 400; ++k) {
    const double zz = 4.0 * k / 401.0;
    if (zz == 0) continue;
    const auto t = keeler::detail::universal_lane_terms(1.0, zz, 0.0, 0.0, 1.0, 0.0);
    const L s = std::sqrt(std::abs(L(zz)));
    const L c2 = zz > 0 ? (1 - std::cos(s)) / L(zz) : (std::cosh(s) - 1) / -L(zz);
    const L c3 = zz > 0 ? (s - std::sin(s)) / (L(zz) * s) : (std::sinh(s) - s) / (-L(zz) * s);
    worst = std::max({worst, double(std::abs(t.g2 - c2) / c2), double(std::abs(t.F - c3) / c3)});
  }
  INFO("worst relative error " << worst / eps<double> << " eps");
  CHECK(worst < 8 * eps<double>);
}

TEST_CASE("unbound and eccentric particles drift in the universal-variable lanes, to round-off",
          "[kepler_drift][universal_lanes]") {
  // The particles a Wisdom-Holman run leaves the elliptic kernel: hyperbolas
  // (e 1.0001 to 30), near-parabolas and e >= 0.7 ellipses, periapsis 30 to
  // 3000 au, over one 15000 d step, against the analytic orbit in long
  // double. None may need the scalar solver, and each must be as exact as
  // the scalar solver's (measured below) allows.
  std::mt19937_64 rng(41);
  keeler_test::uniform_real u01(0, 1);
  const double dt = 15000 / 365.25;
  keeler::particle_batch<> batch;
  for (std::uint64_t k = 0; k < 3000; ++k) {
    const double q = std::pow(10.0, 1.5 + 2 * u01(rng));  // periapsis 30 .. 3000 au
    const int kind = int(k % 3);
    const double e = kind == 0   ? 1 + std::pow(10.0, -4 + 5.5 * u01(rng))
                     : kind == 1 ? 1 + 1e-6 * (2 * u01(rng) - 1)
                                 : 0.7 + 0.29 * u01(rng);
    const double f_max = e > 1 ? 0.8 * std::acos(-1 / e) : 2.5;
    const orbital_elements<> el{
        q / (1 - e), e, pi * u01(rng), 2 * pi * u01(rng), 2 * pi * u01(rng), f_max * (2 * u01(rng) - 1)};
    const auto s0 = keeler::state_from_elements(el, gm_star);
    // The regime a Wisdom-Holman step resolves: the step's path is short
    // against the distance (a flyby that crosses periapsis within one step
    // is for the scalar solver).
    if (s0.v.norm() * dt < 0.2 * s0.r.norm()) batch.push_back(k, s0);
  }
  REQUIRE(batch.size() > 1000);
  const auto start = batch;
  const auto rep = keeler::kepler_drift(batch, dt, gm_star);
  REQUIRE(rep.ok());
  CHECK(rep.universal == batch.size());
  CHECK(rep.universal_scalar == 0);
  // Against the analytic orbit where it is well conditioned (|e - 1| >
  // 1e-3: the long-double elements of a near-parabola hold too few digits),
  // and against the scalar solver (Laguerre's method on the closed-form
  // Stumpff functions, another algorithm) everywhere.
  double worst_analytic = 0, worst_solver = 0;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const auto s0 = start.state(i);
    const auto el = keeler::elements_from_state(s0, gm_star);
    auto by_solver = s0;
    REQUIRE(keeler::detail::drift_universal(by_solver.r, by_solver.v, dt, gm_star).ok());
    worst_solver = std::max({worst_solver, rel_err(batch.position(i), by_solver.r) / eps<double>,
                             rel_err(batch.velocity(i), by_solver.v) / eps<double>});
    if (std::abs(el.e - 1) < 1e-3) continue;
    const auto ref = el.e > 1 ? analytic_hyperbolic(s0, dt, gm_star) : analytic(s0, dt, gm_star);
    worst_analytic = std::max(worst_analytic, rel_err(batch.position(i), ref.r) / eps<double>);
  }
  INFO("worst |dr|/r against the analytic orbit " << worst_analytic << " eps, against the scalar solver "
                                                  << worst_solver << " eps");
  CHECK(worst_analytic < 64);
  CHECK(worst_solver < 16);
}

TEST_CASE("unbound lanes give the same bits alone, in place among bound ones and gathered",
          "[kepler_drift][universal_lanes]") {
  // Three paths for the same 256 unbound particles: a block of them alone
  // (no elliptic kernel at all, the universal lanes in place), a third of
  // each block (the elliptic kernel, then the universal lanes in place over
  // the block) and an eighth (gathered into 32-lane blocks). A lane's
  // result must not depend on which.
  const auto bound = anchors_batch(2000, 42);
  keeler::particle_batch<> unbound;
  for (std::size_t i = 0; i < 256; ++i) unbound.push_back(1000 + i, {bound.position(i), 1.6 * bound.velocity(i)});
  auto interleave = [&](std::size_t bound_per_unbound) {
    keeler::particle_batch<> mixed;
    for (std::size_t i = 0; i < 256; ++i) {
      for (std::size_t j = 0; j < bound_per_unbound; ++j) mixed.push_back(bound, bound_per_unbound * i + j);
      mixed.push_back(unbound, i);
    }
    return mixed;
  };
  const double dt = 15000 / 365.25;
  auto alone = unbound;
  const auto rep_alone = keeler::kepler_drift(alone, dt, gm_star);
  REQUIRE(rep_alone.ok());
  CHECK(rep_alone.universal == 256);
  for (const std::size_t per : {2u, 7u}) {
    auto mixed = interleave(per);
    const auto rep = keeler::kepler_drift(mixed, dt, gm_star);
    REQUIRE(rep.ok());
    CHECK(rep.universal == 256);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < 256; ++i) {
      const std::size_t at = (per + 1) * i + per;
      differ += mixed.position(at) != alone.position(i) || mixed.velocity(at) != alone.velocity(i);
    }
    INFO(per << " bound particles per unbound one");
    CHECK(differ == 0);
  }
}

TEST_CASE("drift(dt) then drift(-dt) returns to the start", "[kepler_drift]") {
  std::mt19937_64 rng(23);
  keeler_test::uniform_real u01(0, 1);
  double worst = 0;
  for (int k = 0; k < 20000; ++k) {
    const bool hyp = k % 4 == 0;
    const double e = hyp ? 1 + 10 * u01(rng) : 0.99 * u01(rng);
    const double a = (hyp ? -1 : 1) * std::pow(10.0, 4 * u01(rng));
    const double fmax = hyp ? 0.9 * std::acos(-1 / e) : pi;
    const orbital_elements<> el{a, e, pi * u01(rng), 2 * pi * u01(rng), 2 * pi * u01(rng), fmax * (2 * u01(rng) - 1)};
    const double t_unit = std::sqrt(std::pow(std::abs(a), 3) / gm_star);
    const double dt = t_unit * 3 * (u01(rng) - 0.5);
    const auto s0 = keeler::state_from_elements(el, gm_star);
    auto s = s0;
    REQUIRE(keeler::kepler_drift(s, dt, gm_star).ok());
    const double r_mid = s.r.norm();
    REQUIRE(keeler::kepler_drift(s, -dt, gm_star).ok());
    // Phase errors of each leg are magnified as in the analytic test, and a
    // round-off error made at the far point r_mid comes back scaled by
    // r_mid / r0 (or r0 / r_mid): cond is the product.
    const double ratio = std::max(r_mid / s0.r.norm(), s0.r.norm() / r_mid);
    const double cond = ratio * (hyp ? 1.0 : std::sqrt(1 + e) / std::pow(1 - e, 1.5));
    worst = std::max(worst, rel_err(s.r, s0.r) / cond / eps<double>);
  }
  INFO("drift forward and back: worst |dr|/r / cond = " << worst << " eps");
  // A few dozen roundings enter each leg (seen: up to ~70 eps after scaling).
  CHECK(worst < 256);
}

TEST_CASE("energy and angular momentum are conserved to ~1e-14", "[kepler_drift]") {
  std::mt19937_64 rng(24);
  keeler_test::uniform_real u01(0, 1);
  // Moderate orbits (e <= 0.5, the debris-disk regime): relative changes
  // below 1e-14. All orbits (e to 0.95, hyperbolas to e = 11): the change is
  // bounded by round-off of the largest terms, eps GM / r_min, times the
  // cancellation r_max / r_min in r1 = f r0 + g v0.
  double worst_e = 0, worst_h = 0, worst_scaled = 0;
  for (int k = 0; k < 20000; ++k) {
    const bool hyp = k % 4 == 0;
    const bool moderate = k % 4 == 1 || k % 4 == 2;
    const double e = hyp ? 1 + 10 * u01(rng) : (moderate ? 0.5 : 0.95) * u01(rng);
    const double a = (hyp ? -1 : 1) * 100 * (1 + u01(rng));
    const double fmax = hyp ? 0.9 * std::acos(-1 / e) : pi;
    const orbital_elements<> el{a, e, pi * u01(rng), 2 * pi * u01(rng), 2 * pi * u01(rng), fmax * (2 * u01(rng) - 1)};
    auto s = keeler::state_from_elements(el, gm_star);
    const double e0 = energy(s, gm_star), r0 = s.r.norm();
    const vec3<> h0 = s.r.cross(s.v);
    REQUIRE(keeler::kepler_drift(s, 15000 / 365.25 * (1 + 10 * u01(rng)), gm_star).ok());
    const double r1 = s.r.norm(), rmin = std::min(r0, r1), rmax = std::max(r0, r1);
    const double de = std::abs(energy(s, gm_star) - e0);
    const double dh = rel_err(vec3<>(s.r.cross(s.v)), h0);
    worst_scaled = std::max(worst_scaled, de / (gm_star / rmin) / (rmax / rmin) / eps<double>);
    if (moderate) {
      worst_e = std::max(worst_e, de / std::abs(e0));
      worst_h = std::max(worst_h, dh);
    }
  }
  INFO("drift, e <= 0.5: worst relative energy change "
       << worst_e << ", angular momentum " << worst_h
       << "; all orbits: |dE| / (eps GM/r_min r_max/r_min) = " << worst_scaled);
  CHECK(worst_e < 1e-14);
  CHECK(worst_h < 1e-14);
  // (seen: up to ~110.)
  CHECK(worst_scaled < 256);
}

TEST_CASE("the drift's round-off does not drift the energy", "[kepler_drift][batch]") {
  // Over many steps a Kepler drift's energy error must be a random walk of
  // ~eps per step, with no mean: a bias of b per step becomes b N in the
  // energy and b N^2 in the phase. The mean of N steps has a standard error
  // of rms / sqrt(N) (~1e-18 here), so a mean below 6e-18 is consistent
  // with none. (A product by 1/n assembled from a^2 sqrt(GM/a)/GM in g gave
  // 2.0e-17, 18 standard errors: the rounding of 1/GM is the same every
  // step.) The ANCHORS planet's orbit (dt = 15000 d, dM = 0.34, e = 0.123),
  // scalar and batched, in long double.
  const double gm = keeler_test::anchors::gm_star() + keeler_test::anchors::gm_planet();
  const double dt = keeler_test::anchors::dt();
  auto energy_l = [](double g, double x, double y, double z, double vx, double vy, double vz) {
    using L = long double;
    return L(0.5) * (L(vx) * vx + L(vy) * vy + L(vz) * vz) - L(g) / std::sqrt(L(x) * x + L(y) * y + L(z) * z);
  };
  auto s = keeler_test::anchors::planet();
  long double sum = 0, sum2 = 0;
  const int steps = 20000;
  for (int k = 0; k < steps; ++k) {
    const long double e0 = energy_l(gm, s.r.x(), s.r.y(), s.r.z(), s.v.x(), s.v.y(), s.v.z());
    REQUIRE(keeler::kepler_drift(s, dt, gm).ok());
    const long double de = (energy_l(gm, s.r.x(), s.r.y(), s.r.z(), s.v.x(), s.v.y(), s.v.z()) - e0) / std::abs(e0);
    sum += de, sum2 += de * de;
  }
  const double mean = double(sum / steps), rms = double(std::sqrt(sum2 / steps));
  // The batch: 256 ANCHORS particles, 100 steps each.
  auto b = keeler_test::anchors::particles(256, 7);
  const double gs = keeler_test::anchors::gm_star();
  long double bsum = 0, bsum2 = 0;
  std::size_t samples = 0;
  for (int k = 0; k < 100; ++k) {
    std::vector<long double> e0(b.size());
    for (std::size_t i = 0; i < b.size(); ++i)
      e0[i] = energy_l(gs, b.x()[i], b.y()[i], b.z()[i], b.vx()[i], b.vy()[i], b.vz()[i]);
    REQUIRE(keeler::kepler_drift(b, dt, gs).failed.empty());
    for (std::size_t i = 0; i < b.size(); ++i) {
      const long double de =
          (energy_l(gs, b.x()[i], b.y()[i], b.z()[i], b.vx()[i], b.vy()[i], b.vz()[i]) - e0[i]) / std::abs(e0[i]);
      bsum += de, bsum2 += de * de, ++samples;
    }
  }
  const double bmean = double(bsum / samples), brms = double(std::sqrt(bsum2 / samples));
  INFO("energy change per drift step: scalar mean " << mean << ", rms " << rms << " (" << steps
                                                    << " steps); batch mean " << bmean << ", rms " << brms << " ("
                                                    << samples << " steps)");
  CHECK(std::abs(mean) < 6e-18);
  CHECK(std::abs(bmean) < 6e-18);
  CHECK(rms < 1.5 * eps<double>);
  CHECK(brms < 1.5 * eps<double>);
}

TEST_CASE("dt of many periods", "[kepler_drift]") {
  const orbital_elements<> el{130.0, 0.11, 0.01, 0.4, 5.0, 1.0};
  const double period = 2 * pi * std::sqrt(std::pow(el.a, 3) / gm_star);
  for (double periods : {1.0, 10.25, 1000.7, 1e5 + 0.3}) {
    auto s = keeler::state_from_elements(el, gm_star);
    REQUIRE(keeler::kepler_drift(s, periods * period, gm_star).ok());
    const auto ref = analytic(el, periods * period, gm_star);
    INFO(periods << " periods");
    // Reducing n dt modulo 2 pi carries eps n dt of phase error in both.
    CHECK(rel_err(s.r, ref.r) < 16 * eps<double> * (1 + 2 * pi * periods));
  }
}

TEST_CASE("near-parabolic and exactly parabolic orbits", "[kepler_drift]") {
  const double gm = 1.0, q = 1.0;
  // Exact parabola: periapsis at (q, 0, 0), speed sqrt(2 GM / q) along +y.
  // Barker: t = sqrt(2 q^3 / GM) (D + D^3/3), D = tan(f/2), r = 2q/(1 + cos f).
  for (double f : {0.3, 1.5, 2.5, 3.0}) {
    const double D = std::tan(f / 2);
    const double t = std::sqrt(2 * q * q * q / gm) * (D + D * D * D / 3);
    cartesian_state<> s{{q, 0, 0}, {0, std::sqrt(2 * gm / q), 0}};
    const auto res = keeler::kepler_drift(s, t, gm);
    REQUIRE(res.ok());
    CHECK(res.used_universal);
    const double r = 2 * q / (1 + std::cos(f));
    const vec3<> ref(r * std::cos(f), r * std::sin(f), 0);
    INFO("f = " << f);
    CHECK(rel_err(s.r, ref) < 1e-13);
  }
  // e = 1 -+ 1e-10 through periapsis: against the analytic propagation.
  for (double e : {1 - 1e-10, 1 + 1e-10, 1 - 1e-6, 1 + 1e-6}) {
    const double a = q / (1 - e);
    const orbital_elements<> el{a, e, 0.2, 0.1, 0.3, -1.0};
    auto s = keeler::state_from_elements(el, gm);
    REQUIRE(keeler::kepler_drift(s, 2.0, gm).ok());
    const auto ref = analytic(el, 2.0, gm);
    INFO("e = " << e);
    // The analytic side goes through a = q/(1-e) and M, each conditioned by 1/|1-e|.
    CHECK(rel_err(s.r, ref.r) < 1e-15 / std::abs(1 - e) + 1e-13);
    CHECK(std::abs(energy(s, gm) - energy(keeler::state_from_elements(el, gm), gm)) < 1e-14);
  }
}

TEST_CASE("very hyperbolic orbits, tiny and huge radii", "[kepler_drift]") {
  // e = 1e4 (a grain flung out at high speed): nearly a straight line.
  {
    const orbital_elements<> el{-1e-3, 1e4, 0.1, 0.2, 0.3, 0.0};
    auto s = keeler::state_from_elements(el, gm_star);
    const double dt = 1e3;
    const auto ref = analytic(el, dt, gm_star);
    REQUIRE(keeler::kepler_drift(s, dt, gm_star).ok());
    CHECK(rel_err(s.r, ref.r) < 1e-12);
  }
  // Circular orbits at r = 1e-8 au and 1e8 au: a quarter period turns the
  // position by 90 degrees exactly.
  for (double r : {1e-8, 1e8}) {
    const double v = std::sqrt(gm_star / r);
    const double period = 2 * pi * r / v;
    cartesian_state<> s{{r, 0, 0}, {0, v, 0}};
    REQUIRE(keeler::kepler_drift(s, period / 4, gm_star).ok());
    INFO("r = " << r);
    CHECK(rel_err(s.r, vec3<>(0, r, 0)) < 16 * eps<double>);
    CHECK(rel_err(s.v, vec3<>(-v, 0, 0)) < 16 * eps<double>);
  }
}

TEST_CASE("batched drift equals the scalar drift bitwise", "[kepler_drift][batch]") {
  auto batch = anchors_batch(10000, 31);
  // Add orbits the elliptic kernel hands over: high e, hyperbolic, parabolic.
  batch.push_back(10000, keeler::state_from_elements(orbital_elements<>{130, 0.97, 0.1, 0, 0, 0.01}, gm_star));
  batch.push_back(10001, keeler::state_from_elements(orbital_elements<>{-50, 3.0, 0.1, 0, 0, 0.5}, gm_star));
  batch.push_back(10002, cartesian_state<>{{100, 0, 0}, {0, std::sqrt(2 * gm_star / 100), 0}});
  const double dt = 15000 / 365.25;
  auto scalar = batch;
  std::size_t universal = 0;
  for (std::size_t i = 0; i < scalar.size(); ++i) {
    auto s = scalar.state(i);
    const auto res = keeler::kepler_drift(s, dt, gm_star);
    REQUIRE(res.ok());
    universal += res.used_universal;
    scalar.assign(i, s);
  }
  const auto report = keeler::kepler_drift(batch, dt, gm_star);
  CHECK(report.ok());
  CHECK(report.universal == universal);
  CHECK(report.universal >= 3);  // the three hand-over orbits above
  // Same code for both, but the compiler may fuse multiply-adds differently
  // in the vector loop and in scalar code, so agreement is to round-off: each
  // coordinate within a few eps of |r| (or |v|), and most bitwise.
  double worst = 0;
  std::size_t bitwise = 0;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const double dr = (batch.position(i) - scalar.position(i)).norm() / scalar.position(i).norm();
    const double dv = (batch.velocity(i) - scalar.velocity(i)).norm() / scalar.velocity(i).norm();
    worst = std::max({worst, dr / eps<double>, dv / eps<double>});
    bitwise += dr == 0 && dv == 0;
  }
  INFO("batch vs scalar: worst difference " << worst << " eps of |r|, |v|; bitwise equal " << bitwise << " of "
                                            << batch.size() << "; universal " << universal);
  CHECK(worst <= 4);
}

TEST_CASE("batched drift with one GM per particle, and in any order", "[kepler_drift][batch]") {
  auto batch = anchors_batch(1000, 32);
  std::vector<double> gm(batch.size());
  for (std::size_t i = 0; i < gm.size(); ++i) gm[i] = gm_star * (1 - 0.3 * double(i % 7) / 7);
  // Reverse the batch and its GMs: each particle must end in the same state.
  keeler::particle_batch<> reversed;
  std::vector<double> gm_rev;
  for (std::size_t i = batch.size(); i-- > 0;) {
    reversed.push_back(batch.id(i), batch.state(i));
    gm_rev.push_back(gm[i]);
  }
  auto ref = batch;
  const double dt = 41.07;
  REQUIRE(keeler::kepler_drift(batch, dt, std::span<const double>(gm)).ok());
  REQUIRE(keeler::kepler_drift(reversed, dt, std::span<const double>(gm_rev)).ok());
  for (std::size_t i = 0; i < batch.size(); ++i) {
    auto s = ref.state(i);
    REQUIRE(keeler::kepler_drift(s, dt, gm[i]).ok());
    const std::size_t j = batch.size() - 1 - i;
    CHECK(reversed.id(j) == batch.id(i));
    CHECK(reversed.position(j) == batch.position(i));
    CHECK(rel_err(batch.position(i), s.r) <= 4 * eps<double>);
  }
}

TEST_CASE("splitting a batch anywhere changes no bit", "[kepler_drift][batch]") {
  // Threads will drift sub-ranges of one batch; each particle's result must
  // not depend on the range it was drifted in (vector lane, alignment, a
  // 256-lane block or a 32-lane tail block, or the padded last one).
  auto start = anchors_batch(1000, 33);
  // Lanes that need the rescue pass (moderate e, long step) and the
  // universal solver (e = 0.8), spread through the batch.
  for (std::size_t i = 5; i < start.size(); i += 37) {
    const double e = i % 2 ? 0.5 : 0.8;
    start.assign(i, keeler::state_from_elements(orbital_elements<>{130, e, 0.1, 0.2, 0.3, double(i) * 0.01}, gm_star));
  }
  auto whole = start;
  const auto rep = keeler::kepler_drift(whole, 41.07 * 8, gm_star);
  REQUIRE(rep.ok());
  CHECK(rep.universal > 0);
  for (std::size_t cut : {1u, 3u, 8u, 31u, 32u, 33u, 255u, 256u, 257u, 288u, 613u, 999u}) {
    auto split = start;
    REQUIRE(keeler::kepler_drift(split, 0, cut, 41.07 * 8, gm_star).ok());
    REQUIRE(keeler::kepler_drift(split, cut, split.size(), 41.07 * 8, gm_star).ok());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < split.size(); ++i)
      differ += split.position(i) != whole.position(i) || split.velocity(i) != whole.velocity(i);
    INFO("cut at " << cut);
    CHECK(differ == 0);
  }
}

TEST_CASE("the drift's 1/r^3 is that of the position it ends at on every path", "[kepler_drift][batch]") {
  // The Wisdom-Holman kick takes its Kepler term's 1/r^3 from the drift:
  // from the elliptic kernel's 1/r = (1/a)(a/r) where it finished a lane,
  // from the end position for the rescue's and universal solver's lanes and
  // for a failed solve. Each must equal 1/|r|^3 of the state the batch holds
  // afterwards, and the states must be those of the drift without it.
  auto start = anchors_batch(1000, 34);
  for (std::size_t i = 5; i < start.size(); i += 37) {  // the rescue pass (e = 0.5) and the universal solver (0.8)
    const double e = i % 2 ? 0.5 : 0.8;
    start.assign(i, keeler::state_from_elements(orbital_elements<>{130, e, 0.1, 0.2, 0.3, double(i) * 0.01}, gm_star));
  }
  start.push_back(5000, keeler::state_from_elements(orbital_elements<>{-50, 3.0, 0.1, 0, 0, 0.5}, gm_star));
  start.push_back(5001, cartesian_state<>{{1, 0, 0}, {0, 1e200, 0}});  // fails: left where it is
  for (const double dt : {41.07, 41.07 * 8}) {
    auto with = start, without = start;
    std::vector<double> q(with.size(), std::numeric_limits<double>::quiet_NaN());
    const auto rep = keeler::detail::kepler_drift_range(
        with, 0, with.size(), dt, [](std::size_t) { return gm_star; }, q.data());
    const auto rep0 = keeler::kepler_drift(without, dt, gm_star);
    REQUIRE(rep.failed == rep0.failed);
    REQUIRE(rep.failed.size() == 1);
    CHECK(rep.universal == rep0.universal);
    CHECK(rep.universal > 1);
    double worst = 0;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < with.size(); ++i) {
      differ += with.position(i) != without.position(i) || with.velocity(i) != without.velocity(i);
      const long double r = with.position(i).cast<long double>().norm();
      worst = std::max(worst, double(std::abs(q[i] * r * r * r - 1)) / eps<double>);
    }
    INFO("dt = " << dt << ": worst |q r^3 - 1| = " << worst << " eps");
    CHECK(differ == 0);
    // 1/r from the kernel carries the roundings of 1/a and a/r and the end
    // position its own (up to ~2.5 eps of 1/r between the two), cubed: over
    // 10^5 ANCHORS lanes the median was 1.4 eps, the largest 8.4 eps (mean
    // +0.035 eps: the kick's Kepler term as a GM larger by ~1e-17, which
    // is conservative). The kick's own 1/(r^2 sqrt(r^2)) is ~1.5 eps.
    CHECK(worst <= 10);
  }
}

TEST_CASE("a failed solve is reported and leaves the state unchanged", "[kepler_drift]") {
  // |v| = 1e200 au/yr: v^2 overflows, no finite orbit can be computed.
  cartesian_state<> s{{1, 0, 0}, {0, 1e200, 0}};
  const auto s0 = s;
  const auto res = keeler::kepler_drift(s, 1.0, gm_star);
  CHECK(res.status == keeler::drift_status::not_converged);
  CHECK(s.r == s0.r);
  CHECK(s.v == s0.v);
  keeler::particle_batch<> b;
  b.push_back(77, s0);
  b.push_back(78, {{130, 0, 0}, {0, 0.8, 0}});
  const auto rep = keeler::kepler_drift(b, 1.0, gm_star);
  REQUIRE(rep.failed.size() == 1);
  CHECK(rep.failed[0] == 0);
  CHECK(b.position(0) == s0.r);
  CHECK(b.position(1) != vec3<>(130, 0, 0));
}

TEST_CASE("invalid drift input throws naming the value", "[kepler_drift]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  cartesian_state<> s{{1, 0, 0}, {0, 1, 0}};
  CHECK_THROWS_WITH(keeler::kepler_drift(s, 1.0, 0.0), "kepler_drift: GM = 0 must be > 0");
  CHECK_THROWS_WITH(keeler::kepler_drift(s, 1.0, -2.0), "kepler_drift: GM = -2 must be > 0");
  CHECK_THROWS_WITH(keeler::kepler_drift(s, nan, 1.0), "kepler_drift: dt = nan must be finite");
  cartesian_state<> bad{{1, 0, 0}, {0, nan, 0}};
  CHECK_THROWS_WITH(keeler::kepler_drift(bad, 1.0, 1.0), "kepler_drift: v.y = nan must be finite");
  cartesian_state<> zero{{0, 0, 0}, {0, 1, 0}};
  CHECK_THROWS_WITH(keeler::kepler_drift(zero, 1.0, 1.0), "kepler_drift: |r| = 0 must be > 0");
  keeler::particle_batch<> b;
  b.push_back(5, {{1, 0, 0}, {0, 1, 0}});
  b.push_back(6, {{1, 0, 0}, {0, 1, 0}});
  b.x()[1] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(keeler::kepler_drift(b, 1.0, 1.0),
                    "kepler_drift (batch): r.x = inf must be finite (particle index 1, id 6)");
  CHECK_THROWS_AS(keeler::kepler_drift(b, 1.0, -1.0), keeler::invalid_input);
}

TEST_CASE("the hardest conics of the sweep: hyperbolas entering from far out", "[kepler_drift][sweep]") {
  // Conics from tests/tools/kepler_sweep (seed 1; the index in each comment).
  // The first six failed before the inbound hyperbolic form (e ~ 115-4400,
  // entering from 10^4-10^13 au); the rest gave the worst energy, angular
  // momentum, round trip and batch-scalar difference of the 10^8 sweep.
  namespace sw = keeler_test::sweep;
  struct hard {
    const char* what;
    vec3<> r, v;
    double gm, dt;
  };
  const hard cases[] = {
      {"804",
       {0x1.573a1ce415bbdp+12, 0x1.68d28c7eb9ba1p+8, -0x1.11e7d4871e7e6p+14},
       {0x1.026cd24739812p-5, 0x1.85d95fb2c6bafp-7, -0x1.c6e718bc0f09dp-5},
       0x1.77fc5f49bbb3fp-6,
       -0x1.00ae72f75c338p+46},
      {"1803",
       {-0x1.a529d51ed45cep+10, -0x1.b81c36cfb7952p+11, -0x1.59048af7f6606p+11},
       {-0x1.70e8ef314878ep-7, 0x1.4250ffb65c569p-6, 0x1.1885bded3e80cp-4},
       0x1.55394c4976f37p-9,
       0x1.575bc7eff1e5p+43},
      {"2447",
       {0x1.92a1eade4e6c9p+3, -0x1.471c28ccbcc51p+3, -0x1.1cca6c72bcd3bp+3},
       {0x1.4871970b73c86p+1, -0x1.951f0fbe6cacap+1, -0x1.fa350f094664cp+1},
       0x1.991bc5cb5c6e2p+0,
       0x1.113f127c56d7bp+27},
      {"2846",
       {0x1.5488061eb1cc3p+14, 0x1.1c469c5b80067p+16, 0x1.ba327db302a32p+14},
       {0x1.7a3a0f6e65fcbp-9, 0x1.99ae36d12866p-9, -0x1.dd08304795bdbp-10},
       0x1.829432edf5843p-13,
       0x1.071515ffe0196p+52},
      {"3148",
       {-0x1.d066bd561e2a3p-8, 0x1.08d89390735ebp-9, 0x1.9eb6b6e9908d7p-8},
       {0x1.05199f336db63p+8, -0x1.dcc1b8cca535ap+6, -0x1.f9932a0beeb34p+7},
       0x1.2e47a7542cf5cp-5,
       0x1.9262627a031fdp+10},
      {"18215",
       {0x1.111c3cc34a3e3p+1, -0x1.b99a6ca23c358p-1, 0x1.13bcd51de04f8p+1},
       {-0x1.eb01bf953e95fp+6, 0x1.21281e75034cap+7, -0x1.6d9fc3b19779bp+7},
       0x1.69b6983757614p+5,
       0x1.5e03218f4a891p+20},
      {"10507564 (energy)",
       {0x1.99ca2216a5288p+0, -0x1.3db36a9633f9ap-2, 0x1.418e424939b69p+1},
       {0x1.9a63a908566a6p-3, 0x1.55850bce90abep-3, 0x1.71993a4aadeccp-2},
       0x1.c7a521bc9a98dp-3,
       -0x1.cdc6d11e01ea7p+2},
      {"49305882 (angular momentum)",
       {0x1.025f4274a8b54p-6, -0x1.c9442ea886448p-6, 0x1.07c78a3b6eca8p-6},
       {-0x1.49dbd1c0090fdp+1, 0x1.287affea8fa86p+0, -0x1.240de3c12a964p-1},
       0x1.8415d8e7606b9p-4,
       0x1.4edd0a8c58d13p-6},
      {"44884987 (round trip, flyby of q = 0.017 au from 299 au)",
       {-0x1.0742fcfb331bap+4, 0x1.f63da7ddd1efcp+7, -0x1.42a051fbbc91ap+7},
       {-0x1.442e4d8a347c8p-6, 0x1.34a70fbb8a833p-2, -0x1.8c8fd40737ea8p-3},
       0x1.4e3644d307f73p-9,
       -0x1.9112b40199f38p+10},
      {"62545838 (round trip, 10^8 sweep after the flyby factor)",
       {-0x1.699a53dc3dfccp-8, -0x1.39f31c64ed9eap-7, 0x1.e617d0e10240cp-6},
       {-0x1.04dcb35deaf08p+2, -0x1.26289cb9bf24ep+1, 0x1.bd32e4961db8ap+0},
       0x1.00e453752c00bp+7,
       0x1.2f4ee68680f21p-11},
      {"63261806 (batch)",
       {0x1.dd250c3c83cfap-11, 0x1.5727ac7915cb6p-11, 0x1.00e168c97cc53p-7},
       {-0x1.59b614ffbe86dp+4, 0x1.38696e7827b65p+5, -0x1.a50230a9a5e2dp-1},
       0x1.f8e4ee420bfbbp+3,
       -0x1.b7808cf4e3537p-27},
  };
  double worst_ref = 0;
  for (const auto& h : cases) {
    INFO("conic " << h.what);
    const sw::conic c{h.r, h.v, h.gm, h.dt, 0, 0};
    const auto m = sw::measure(c);
    REQUIRE(m.ok);
    CHECK(m.energy <= sw::bound);
    CHECK(m.angular <= sw::bound);
    CHECK(m.back <= sw::bound);
    // The return leg from the far point against an independent reference:
    // the elements in long double, M advanced by n dt (the hyperbolic
    // Kepler equation solved there), back to a state.
    const cartesian_state<> far{m.r1, m.v1};
    const bool hyperbola = 2 * h.gm / far.r.norm() < far.v.squaredNorm();
    const auto ref = hyperbola ? analytic_hyperbolic(far, -h.dt, h.gm) : analytic(far, -h.dt, h.gm);
    auto s = far;
    REQUIRE(keeler::kepler_drift(s, -h.dt, h.gm).ok());
    const sw::conic back{far.r, far.v, h.gm, -h.dt, 0, 0};
    const double k = sw::kappa(back, sw::arc_of(back, s.r, s.v));
    // kappa is relative to the leg's start, |far.r|.
    const double err = (s.r - ref.r).norm() / far.r.norm() / (eps<double> * k);
    worst_ref = std::max(worst_ref, err);
    CHECK(err <= sw::bound);
  }
  INFO("hardest conics, return leg against the long-double reference: worst " << worst_ref
                                                                              << " eps times its conditioning");
}

TEST_CASE("lane_floor is std::floor, bitwise, in every rounding mode", "[kepler_drift][lane_floor]") {
  // The vector loops that find a table's piece (fixed orbits, ephemerides)
  // take floor as nearbyint minus one where it rounded up: it must be
  // std::floor exactly, for negative numbers, halves, near-integers, the
  // range where doubles are all integers (>= 2^52), signed zeros and
  // non-finite values.
  std::mt19937_64 rng(23);
  std::vector<double> x = {0.0,
                           -0.0,
                           0.5,
                           -0.5,
                           1.5,
                           -1.5,
                           2.5,
                           -2.5,
                           0x1p52,
                           -0x1p52,
                           0x1p52 + 1,
                           -(0x1p52 + 1),
                           0x1p51 + 0.5,
                           -(0x1p51 + 0.5),
                           0x1p53,
                           -0x1p53,
                           1e300,
                           -1e300,
                           5e-324,
                           -5e-324,
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()};
  for (int k = 0; k < 100000; ++k) {
    const double m = std::ldexp(double(rng() >> 11), int(rng() % 120) - 110);  // magnitudes 2^-110 .. 2^62
    x.push_back((k & 1) ? -m : m);
    x.push_back(std::nextafter(std::round(x.back()), (k & 2) ? 1e300 : -1e300));  // next to an integer
  }
  const int modes[] = {FE_TONEAREST, FE_UPWARD, FE_DOWNWARD, FE_TOWARDZERO};
  for (int mode : modes) {
    std::fesetround(mode);
    std::vector<double> got(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) got[i] = keeler::detail::lane_floor(x[i]);  // a loop that may vectorize
    std::fesetround(FE_TONEAREST);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
      differ += std::bit_cast<std::uint64_t>(got[i]) != std::bit_cast<std::uint64_t>(std::floor(x[i]));
    INFO("rounding mode " << mode << ": " << differ << " of " << x.size() << " differ");
    CHECK(differ == 0);
  }
  CHECK(std::isnan(keeler::detail::lane_floor(std::numeric_limits<double>::quiet_NaN())));
}
