#include <keeler/forces/radiation.hpp>

#include <keeler/integrate/bulirsch_stoer.hpp>
#include <keeler/systems/fixed_orbits.hpp>

#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using keeler::cartesian_state;
using keeler::vec3;
constexpr double pi = std::numbers::pi;

namespace {
using bs_rad = keeler::bulirsch_stoer<keeler::fixed_orbit_planets<>, keeler::radiation_force<>>;
const double gm = keeler::constants::G * 2.3;
const double c_au = keeler::constants::c;

bs_rad make(bool drag, double eps) {
  return bs_rad(keeler::fixed_orbit_planets<>(gm, {}), {.eps_rel = eps}, keeler::radiation_force<>{.pr_drag = drag});
}
}  // namespace

TEST_CASE("the Burns-Lamy-Soter acceleration at a point", "[radiation]") {
  // r = (3, 4, 0), v = (1, 2, 3) relative to the star: by hand.
  const double beta = 0.2;
  auto bs = make(true, 1e-8);
  const cartesian_state<> s{{3, 4, 0}, {1, 2, 3}};
  const vec3<> r_hat(0.6, 0.8, 0);
  const double vr = 0.6 * 1 + 0.8 * 2;
  const vec3<> rad = gm * beta / 25 * (r_hat - (vr * r_hat + s.v) / c_au);
  const vec3<> grav = -gm / 25 * r_hat;
  CHECK(keeler_test::rel_err(bs.acceleration(0, s, beta), vec3<>(grav + rad)) < 1e-15);
  // Only the radial pressure without PR drag; nothing at beta = 0.
  CHECK(keeler_test::rel_err(make(false, 1e-8).acceleration(0, s, beta), vec3<>(grav + gm * beta / 25 * r_hat)) <
        1e-15);
  CHECK(keeler_test::rel_err(bs.acceleration(0, s, 0.0), grav) < 1e-15);
}

TEST_CASE("radiation pressure alone: the orbit about G M (1 - beta)", "[radiation]") {
  // A grain released at rest relative to a circular parent at R = 130 au:
  // e = beta / (1 - beta), a = R / (1 - e) (paper, eqs. e and a), kept for
  // three orbits of the integration; beta >= 1/2 escapes.
  const double R = 130;
  const cartesian_state<> parent{{R, 0, 0}, {0, std::sqrt(gm / R), 0}};
  for (double beta : {0.05, 0.2, 0.4}) {
    auto bs = make(false, 1e-12);
    keeler::particle_batch<> b;
    b.push_back(0, parent, beta);
    const double e = beta / (1 - beta), a = R / (1 - e);
    const double period = 2 * pi * std::sqrt(a * a * a / (gm * (1 - beta)));
    bs.integrate(b, 0, 3.3 * period);
    const auto el = keeler::elements_from_state(b.state(0), gm * (1 - beta));
    INFO("beta = " << beta);
    CHECK(el.e == Approx(e).epsilon(1e-9));
    CHECK(el.a == Approx(a).epsilon(1e-9));
  }
  for (double beta : {0.5, 0.7}) {
    auto bs = make(false, 1e-10);
    keeler::particle_batch<> b;
    b.push_back(0, parent, beta);
    bs.integrate(b, 0, 5000);
    INFO("beta = " << beta);
    CHECK(b.position(0).norm() > 5 * R);  // on its way out
    CHECK(0.5 * b.velocity(0).squaredNorm() - gm * (1 - beta) / b.position(0).norm() >= -1e-12);
  }
}

TEST_CASE("Poynting-Robertson drag: orbit-averaged da/dt and de/dt", "[radiation]") {
  // Wyatt & Whipple (1950), Burns et al. (1979): eta = G M beta / c,
  //   da/dt = -(eta/a)(2 + 3e^2)/(1 - e^2)^(3/2), de/dt = -(5 eta/(2 a^2)) e/(1 - e^2)^(1/2).
  // A grain with a = 100 au, e = 0.3 (about G M (1 - beta)), beta = 0.1,
  // from periapsis for 10 orbits (to the same phase, so the short-period
  // terms cancel): the changes match the averaged rates within 1%.
  const double beta = 0.1, a0 = 100, e0 = 0.3, eta = gm * beta / c_au;
  const double gmr = gm * (1 - beta);
  auto bs = make(true, 1e-13);
  keeler::particle_batch<> b;
  b.push_back(0, keeler::state_from_elements(keeler::orbital_elements<>{a0, e0, 0.0, 0.0, 0.0, 0.0}, gmr), beta);
  const double period = 2 * pi * std::sqrt(a0 * a0 * a0 / gmr);
  const double T = 10 * period;
  bs.integrate(b, 0, T);
  const auto el = keeler::elements_from_state(b.state(0), gmr);
  const double dadt = (el.a - a0) / T, dedt = (el.e - e0) / T;
  const double dadt_th = keeler::pr_drag_da_dt(gm, beta, a0, e0);  // the same formula, from radiation.hpp
  const double dedt_th = -(5 * eta / (2 * a0 * a0)) * e0 / std::sqrt(1 - e0 * e0);
  INFO("PR drag over 10 orbits: da/dt " << dadt << " (theory " << dadt_th << "), de/dt " << dedt << " (theory "
                                        << dedt_th << ")");
  CHECK(dadt == Approx(dadt_th).epsilon(0.01));
  CHECK(dedt == Approx(dedt_th).epsilon(0.01));
}

TEST_CASE("Poynting-Robertson drag: a circular orbit decays as a^2 = a0^2 - 4 eta t", "[radiation]") {
  // Decay time c a^2 / (4 G M beta): with beta = 0.3 at 10 au, 3.0e4 yr; run
  // 6000 yr (a^2 falls by 20%).
  const double beta = 0.3, a0 = 10, eta = gm * beta / c_au;
  const double gmr = gm * (1 - beta);
  auto bs = make(true, 1e-11);
  keeler::particle_batch<> b;
  b.push_back(0, cartesian_state<>{{a0, 0, 0}, {0, std::sqrt(gmr / a0), 0}}, beta);
  const double t = 6000;
  bs.integrate(b, 0, t);
  const auto el = keeler::elements_from_state(b.state(0), gmr);
  const double a2 = a0 * a0 - 4 * eta * t;
  INFO("PR decay: a = " << el.a << ", theory " << std::sqrt(a2) << "; decay time " << c_au * a0 * a0 / (4 * gm * beta)
                        << " yr");
  CHECK(el.a * el.a == Approx(a2).epsilon(0.01 * (a0 * a0 - a2) / a2));
  CHECK(el.e < 0.01);
}

TEST_CASE("radiation reads each grain's beta, and declares it as its central fraction", "[radiation]") {
  // Three grains at one place with beta 0, 0.1, 0.4: each gets its own
  // pressure; the declared central fraction is beta itself, the share of the
  // star's pull that the radial pressure cancels.
  std::vector<keeler::vec3<>> pos{{0, 0, 0}}, vel{{0, 0, 0}};
  std::vector<double> gms{gm}, hill{0};
  keeler::body_field<> f;
  f.position = pos, f.velocity = vel, f.gm = gms, f.hill_radius = hill;
  double x[3] = {50, 50, 50}, y[3] = {}, z[3] = {}, v[3] = {}, beta[3] = {0, 0.1, 0.4};
  double ax[3] = {}, ay[3] = {}, az[3] = {}, phi[3] = {};
  const keeler::particle_view<> p{x, y, z, v, v, v, beta, 3};
  keeler::radiation_force<>{}.add_acceleration(f, p, keeler::acceleration_view<>{ax, ay, az, 3});
  keeler::radiation_force<>{}.add_central_fraction(p, phi);
  for (int i = 0; i < 3; ++i) {
    CHECK(ax[i] == Approx(gm * beta[i] / 2500).epsilon(1e-15));
    CHECK(phi[i] == beta[i]);
  }
}
