// One force contract and one shape for every integrator
// (docs/api.md): a force policy written once means the same physics in the
// Wisdom-Holman map and in Bulirsch-Stoer; grains of many beta are one
// batch and one run in both.
#include <keeler/keeler.hpp>

#include "support/anchors_system.hpp"
#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>

using keeler::vec3;
using keeler_test::anchors;
using keeler_test::rel_err;

namespace {
// The worked example of docs/api.md: linear drag toward the local circular
// velocity of a gas disk in the x-y plane around the star,
//   a = -(v - v_gas) / t_stop,  v_gas = sqrt(G M_star / R) phi_hat + v_star,
// R the cylindrical distance from the star. It reads only the star, so it
// is star_only (Bulirsch-Stoer evaluates it for all its lanes at once).
struct gas_drag {
  static constexpr bool velocity_dependent = true;
  static constexpr bool star_only = true;
  double t_stop;  // yr

  void add_acceleration(const keeler::body_field<>& field, const keeler::particle_view<>& p,
                        const keeler::acceleration_view<>& a) const {
    const vec3<> s = field.position[0], sv = field.velocity[0];
    const double gm = field.gm[0], k = 1 / t_stop;
    for (std::size_t i = 0; i < p.n; ++i) {
      const double dx = p.x[i] - s.x(), dy = p.y[i] - s.y();
      const double R = std::sqrt(dx * dx + dy * dy), vk = std::sqrt(gm / R);
      a.ax[i] -= k * (p.vx[i] - (sv.x() - vk * dy / R));
      a.ay[i] -= k * (p.vy[i] - (sv.y() + vk * dx / R));
      a.az[i] -= k * (p.vz[i] - sv.z());
    }
  }
};

double max_rel_diff(const keeler::particle_batch<>& a, const keeler::particle_batch<>& b) {
  double w = 0;
  for (std::size_t i = 0; i < a.size(); ++i) w = std::max(w, rel_err(a.position(i), b.position(i)));
  return w;
}
}  // namespace

TEST_CASE("the integrators share one shape", "[contract]") {
  using wh = keeler::wisdom_holman<keeler::nbody_planets<>, keeler::midpoint_kick<gas_drag>,
                                   keeler::hill_or_distance_removal<>>;
  using bs = keeler::bulirsch_stoer<keeler::fixed_orbit_planets<>, gas_drag>;
  STATIC_REQUIRE(keeler::integrator<wh>);
  STATIC_REQUIRE(keeler::integrator<bs>);
  STATIC_REQUIRE(keeler::integrator<keeler::bulirsch_stoer<keeler::nbody_planets<>>>);
  STATIC_REQUIRE(keeler::force_policy<gas_drag>);
}

TEST_CASE("a user's gas drag: the same physics in both integrators", "[contract]") {
  // 1. Physics: without planets, drag toward the circular flow damps a
  // particle's epicycle at the rate 1/t_stop and its vertical oscillation
  // at 1/(2 t_stop): from Hill's equations with drag, the eigenvalues are
  // -1/t_s +- i Omega in the plane and -1/(2 t_s) +- i Omega out of it. So
  // after t: e = e0 exp(-t/t_s), i = i0 exp(-t/(2 t_s)), to O(e) and O(i).
  const double gm = anchors::gm_star(), t_s = 3000, t = 6000;
  keeler::particle_batch<> one;
  one.push_back(0, keeler::state_from_elements(keeler::orbital_elements<>{130, 0.02, 0.01, 0.4, 1.0, 0.3}, gm));
  auto check_damping = [&](const keeler::particle_batch<>& b, const char* who) {
    const auto el = keeler::elements_from_state(b.state(0), gm);
    INFO(who << ": e/e0 = " << el.e / 0.02 << ", i/i0 = " << el.inc / 0.01 << " (theory " << std::exp(-t / t_s) << ", "
             << std::exp(-t / (2 * t_s)) << ")");
    CHECK(el.e / 0.02 == Approx(std::exp(-t / t_s)).epsilon(0.03));
    CHECK(el.inc / 0.01 == Approx(std::exp(-t / (2 * t_s))).epsilon(0.03));
  };
  keeler::bulirsch_stoer bs0(keeler::fixed_orbit_planets<>(gm, {}), {.eps_rel = 1e-12}, gas_drag{t_s});
  auto b0 = one;
  bs0.integrate(b0, 0, t);
  check_damping(b0, "BS");
  keeler::wisdom_holman wh0(keeler::nbody_planets<>(gm, {}), {.dt = 10.0}, keeler::midpoint_kick<gas_drag>{{t_s}});
  auto w0 = one;
  wh0.integrate(w0, 0, t);
  check_damping(w0, "WH");
  // 2. With the planet, on ANCHORS parents: the map with the drag in its
  // midpoint kick converges at second order to Bulirsch-Stoer's orbits.
  const auto all = anchors::particles(40, 17);
  keeler::particle_batch<> start;
  for (std::size_t i = 0; i < all.size() && start.size() < 6; ++i)
    if (keeler::elements_from_state(all.state(i), gm).a >= 132) start.push_back(all, i);
  keeler::bulirsch_stoer bs(keeler::fixed_orbit_planets<>(gm, {{anchors::gm_planet(), anchors::planet()}}),
                            {.eps_rel = 1e-12}, gas_drag{t_s});
  auto ref = start;
  bs.integrate(ref, 0, 1e4);
  auto wh_diff = [&](double dt) {
    keeler::wisdom_holman wh(keeler::nbody_planets<>(gm, {{anchors::gm_planet(), anchors::planet()}}), {.dt = dt},
                             keeler::midpoint_kick<gas_drag>{{t_s}});
    auto w = start;
    wh.integrate(w, 0, 1e4);
    return max_rel_diff(w, ref);
  };
  const double d1 = wh_diff(1e4 / 240), d2 = wh_diff(1e4 / 480), d3 = wh_diff(1e4 / 960);
  INFO("gas drag (t_stop = 3000 yr) with the planet, WH vs BS over 1e4 yr: "
       << d1 << ", " << d2 << ", " << d3 << " at dt = 41.7, 20.8, 10.4 yr; ratios " << d1 / d2 << ", " << d2 / d3);
  CHECK(d1 / d2 == Approx(4).epsilon(0.15));
  CHECK(d2 / d3 == Approx(4).epsilon(0.15));
}

TEST_CASE("grains of many beta in one Wisdom-Holman run, each as alone; their wires bin as the sum", "[contract]") {
  // The map folds each grain's beta into its own drift, so a mixed batch
  // gives per grain bitwise the one-beta runs.
  const auto parents = anchors::particles(40, 23);
  keeler::particle_batch<> mixed;
  const double betas[] = {0.0, 0.01, 0.05, 0.2};
  for (std::size_t i = 0; i < parents.size(); ++i) mixed.push_back(parents.id(i), parents.state(i), betas[i % 4]);
  const keeler::nbody_planets<> sys(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}});
  auto run = [&](keeler::particle_batch<> b) {
    keeler::wisdom_holman wh(sys, {.dt = anchors::dt(), .threads = 2},
                             keeler::midpoint_kick<keeler::radiation_force<>>{}, keeler::hill_or_distance(1e4));
    wh.integrate(b, 0, 300 * anchors::dt());
    return b;
  };
  const auto m = run(mixed);
  std::map<std::int64_t, std::size_t> where;
  for (std::size_t i = 0; i < m.size(); ++i) where[m.id(i)] = i;
  keeler::wire_binner<> sum_of_parts(keeler::eccentric_grid<>(0.11, 0.0, 100, 220, 0.5), 200);
  for (std::size_t k = 0; k < 4; ++k) {
    keeler::particle_batch<> one;
    for (std::size_t i = k; i < mixed.size(); i += 4) one.push_back(mixed, i);
    const auto o = run(one);
    for (std::size_t i = 0; i < o.size(); ++i) {
      REQUIRE(where.count(o.id(i)) == 1);
      CHECK(o.position(i) == m.position(where.at(o.id(i))));
      CHECK(o.velocity(i) == m.velocity(where.at(o.id(i))));
    }
    sum_of_parts.add(o, anchors::gm_star());
  }
  // The binning reads each grain's beta: the mixed batch's profile is the
  // sum of the one-beta profiles (the same terms in another order).
  keeler::wire_binner<> together(keeler::eccentric_grid<>(0.11, 0.0, 100, 220, 0.5), 200);
  together.add(m, anchors::gm_star());
  const auto a = together.surface_density(), b = sum_of_parts.surface_density();
  double worst = 0, peak = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(a[i] - b[i])), peak = std::max(peak, b[i]);
  CHECK(worst <= 1e-13 * peak);
  CHECK(together.bound_orbits() == sum_of_parts.bound_orbits());
}
