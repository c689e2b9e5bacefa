// Bulirsch-Stoer benchmarks on the ANCHORS test system with radiation:
// star 2.3 Msun, 1 M_J planet on its fixed orbit (a = 109 au, e = 0.123),
// grains with beta = 0.1 (radiation pressure and PR drag) started on the
// ANCHORS parent orbits, 10^4 yr, eps = 1e-8.
//
// BM_bulirsch_stoer_orbit/k:      keeler's integrator at eps = 10^-k (k = 8 is
//   the setting; 10 and 12 for comparisons at equal final error).
// BM_bulirsch_stoer_orbit_1000/k: the same with 1000 grains.
// BM_bulirsch_stoer_threads/n:    eps = 1e-12 on n threads.
// BM_bulirsch_stoer_orbit_two_planets/k: the same grains with a second
//   planet (0.5 M_J at 70 au, e = 0.05) and both planets moving under their
//   mutual gravity, from a planet_ephemeris built once (outside the timing);
// BM_bulirsch_stoer_orbit_two_fixed_planets/k: the same two planets on fixed
//   Kepler orbits;
// BM_planet_ephemeris_build: building that table for the 10^4 yr (counter
//   build_ms; what bulirsch_stoer<nbody_planets> adds to a run).
// BM_odeint_bulirsch_stoer_orbit: Boost.Odeint's bulirsch_stoer (controlled,
//   integrate_adaptive) on the identical right-hand side (the same field and
//   force code), its tolerance chosen so that its final error is no better
//   than keeler's.
// Counters: lanes_busy (keeler only: the share of the vector lanes' right-hand
// sides that a particle's step needed; the rest are lanes waiting for the
// other lanes of their group to decide their step, or idle at the end),
// us_per_particle_orbit (wall time per particle per orbit of a
// 140 au particle, 1092 yr... here the orbit of each
// particle about G M (1 - beta)), rhs_per_orbit, final_rel_error (the
// largest position error at 10^4 yr against a keeler run at eps = 1e-14,
// relative to r), median_rel_error (keeler: the median particle's; among
// 1000 grains a few pass close to the planet, and their chaos sets the
// largest error).
#include <keeler/keeler.hpp>

#include "bench_util.hpp"
#include "support/anchors_system.hpp"

#include <benchmark/benchmark.h>
#include <boost/numeric/odeint.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>
#include <numbers>

namespace {
using keeler_test::anchors;
constexpr double beta = 0.1, t_end = 1e4;
constexpr std::size_t n_particles = 64, n_many = 1000;

keeler::fixed_orbit_planets<> system_() {
  return keeler::fixed_orbit_planets<>(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}});
}
keeler::nbody_planets<> two_planets() {
  const double gm2 = 0.5 * anchors::gm_planet();
  const auto second = keeler::state_from_elements(keeler::orbital_elements<>{70.0, 0.05, 0.01, 1.0, 2.0, 0.5},
                                                  anchors::gm_star() + gm2);
  return keeler::nbody_planets<>(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}, {gm2, second}});
}
template <class System>
using bs_of = keeler::bulirsch_stoer<System, keeler::radiation_force<>>;
using bs_t = bs_of<keeler::fixed_orbit_planets<>>;

keeler::particle_batch<> start(std::size_t n = n_particles) {
  const auto p = anchors::particles(n, 11);
  keeler::particle_batch<> b;
  for (std::size_t i = 0; i < p.size(); ++i) b.push_back(p.id(i), p.state(i), beta);
  return b;
}

double orbits_per_particle(const keeler::particle_batch<>& b) {
  double orbits = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const auto el = keeler::elements_from_state(b.state(i), anchors::gm_star() * (1 - beta));
    orbits += t_end / (2 * std::numbers::pi * std::sqrt(el.a * el.a * el.a / (anchors::gm_star() * (1 - beta))));
  }
  return orbits / double(b.size());
}

// The reference run at eps = 1e-14, one per planetary system (by its masses)
// and number of grains.
template <class System>
const keeler::particle_batch<>& reference(const System& sys, std::size_t n) {
  static std::map<std::vector<double>, keeler::particle_batch<>> refs;
  auto key = keeler::detail::system_masses(sys);
  key.push_back(double(n));
  if (!refs.count(key)) {
    bs_of<System> bs(sys, {.eps_rel = 1e-14});
    auto b = start(n);
    bs.integrate(b, 0, t_end);
    refs[key] = b;
  }
  return refs.at(key);
}

// The particles' relative position errors against the reference, sorted.
template <class System>
std::vector<double> final_errors(const System& sys, const keeler::particle_batch<>& b) {
  const auto& ref = reference(sys, b.size());
  std::vector<double> e(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) e[i] = (b.position(i) - ref.position(i)).norm() / ref.position(i).norm();
  std::sort(e.begin(), e.end());
  return e;
}
template <class System>
double final_error(const System& sys, const keeler::particle_batch<>& b) {
  return final_errors(sys, b).back();
}

template <class System>
void run_keeler(benchmark::State& st, const System& sys, double eps, unsigned threads, std::size_t n = n_particles) {
  const auto b0 = start(n);
  keeler::particle_batch<> b;
  keeler::bulirsch_stoer_stats stats;
  const double ns = keeler_bench::timed_loop(st, [&] {
    bs_of<System> bs(sys, {.eps_rel = eps, .threads = threads});  // nbody_planets: the table is built here
    b = b0;
    stats = bs.integrate(b, 0, t_end);
  });
  const double orbits = orbits_per_particle(b0) * double(n);
  st.counters["us_per_particle_orbit"] = ns * 1e-3 / double(st.iterations()) / orbits;
  st.counters["rhs_per_orbit"] = double(stats.rhs) / orbits;
  const auto errors = final_errors(sys, b);
  st.counters["final_rel_error"] = errors.back();  // the worst particle's
  st.counters["median_rel_error"] = errors[errors.size() / 2];
  st.counters["lanes_busy"] = double(stats.rhs) / double(stats.lane_evaluations);
}

void BM_bulirsch_stoer_orbit(benchmark::State& st) {
  run_keeler(st, system_(), std::pow(10.0, -double(st.range(0))), 1);  // Arg 8: the eps = 1e-8
}
BENCHMARK(BM_bulirsch_stoer_orbit)->Arg(8)->Arg(10)->Arg(12)->Unit(benchmark::kMillisecond);

void BM_bulirsch_stoer_orbit_1000(benchmark::State& st) {
  run_keeler(st, system_(), std::pow(10.0, -double(st.range(0))), 1, n_many);
}
BENCHMARK(BM_bulirsch_stoer_orbit_1000)->Arg(8)->Arg(10)->Arg(12)->Unit(benchmark::kMillisecond);

const keeler::planet_ephemeris<>& two_planet_table() {
  static const keeler::planet_ephemeris<> table(two_planets(), 0.0, t_end);
  return table;
}
void BM_bulirsch_stoer_orbit_two_planets(benchmark::State& st) {
  run_keeler(st, two_planet_table(), std::pow(10.0, -double(st.range(0))), 1);
}
BENCHMARK(BM_bulirsch_stoer_orbit_two_planets)->Arg(8)->Arg(10)->Arg(12)->Unit(benchmark::kMillisecond);

// The same two planets on fixed Kepler ellipses (no interaction): what a
// second planet costs by itself, apart from the ephemeris's larger table.
void BM_bulirsch_stoer_orbit_two_fixed_planets(benchmark::State& st) {
  const auto two = two_planets();
  run_keeler(st, keeler::fixed_orbit_planets<>(two.gm_star(), two.bodies()), std::pow(10.0, -double(st.range(0))), 1);
}
BENCHMARK(BM_bulirsch_stoer_orbit_two_fixed_planets)->Arg(8)->Arg(12)->Unit(benchmark::kMillisecond);

void BM_planet_ephemeris_build(benchmark::State& st) {
  std::size_t pieces = 0;
  const double ns = keeler_bench::timed_loop(st, [&] {
    const keeler::planet_ephemeris<> table(two_planets(), 0.0, t_end);
    pieces = table.pieces();
  });
  st.counters["build_ms"] = ns * 1e-6 / double(st.iterations());
  st.counters["pieces"] = double(pieces);
}
BENCHMARK(BM_planet_ephemeris_build)->Unit(benchmark::kMillisecond);

// The same at eps = 1e-12 on 1 and 2 threads (32 grains per thread; the
// ratio of the two us_per_particle_orbit is the speed-up).
void BM_bulirsch_stoer_threads(benchmark::State& st) { run_keeler(st, system_(), 1e-12, unsigned(st.range(0))); }
BENCHMARK(BM_bulirsch_stoer_threads)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Odeint on the same right-hand side: state (r, v), field from the same
// fixed_orbit_planets, forces from the same policies.
struct odeint_rhs {
  const keeler::fixed_orbit_planets<>* sys;
  keeler::radiation_force<> rad{};
  keeler::point_mass_gravity grav;
  std::uint64_t* count;
  mutable keeler::body_field_storage<> field;
  void operator()(const std::array<double, 6>& y, std::array<double, 6>& dy, double t) const {
    ++*count;
    sys->field_at(t, field);
    const auto f = field.view(t);
    double a[3] = {0, 0, 0};
    const keeler::particle_view<> p{&y[0], &y[1], &y[2], &y[3], &y[4], &y[5], &beta, 1};
    const keeler::acceleration_view<> av{&a[0], &a[1], &a[2], 1};
    grav.add_acceleration(f, p, av);
    rad.add_acceleration(f, p, av);
    dy = {y[3], y[4], y[5], a[0], a[1], a[2]};
  }
};

void BM_odeint_bulirsch_stoer_orbit(benchmark::State& st) {
  namespace odeint = boost::numeric::odeint;
  // Tolerance (relative and absolute) = Arg * 1e-12, from 1e-8 to 1e-12:
  // compare each keeler row with the odeint row whose final error is no
  // better than keeler's (odeint's control is looser at equal eps).
  const double tol = double(st.range(0)) * 1e-12;
  const auto sys = system_();
  const auto b0 = start();
  keeler::particle_batch<> b;
  std::uint64_t rhs = 0;
  const double ns = keeler_bench::timed_loop(st, [&] {
    b = b0;
    rhs = 0;
    for (std::size_t i = 0; i < b.size(); ++i) {
      std::array<double, 6> y{b.x()[i], b.y()[i], b.z()[i], b.vx()[i], b.vy()[i], b.vz()[i]};
      odeint::bulirsch_stoer<std::array<double, 6>> stepper(tol, tol);
      odeint::integrate_adaptive(stepper, odeint_rhs{&sys, keeler::radiation_force<>{}, {}, &rhs, {}}, y, 0.0, t_end,
                                 1.0);
      b.assign(i, {{y[0], y[1], y[2]}, {y[3], y[4], y[5]}});
    }
  });
  const double orbits = orbits_per_particle(b0) * double(n_particles);
  st.counters["us_per_particle_orbit"] = ns * 1e-3 / double(st.iterations()) / orbits;
  st.counters["rhs_per_orbit"] = double(rhs) / orbits;
  st.counters["final_rel_error"] = final_error(sys, b);
}
BENCHMARK(BM_odeint_bulirsch_stoer_orbit)
    ->Arg(10000)
    ->Arg(1000)
    ->Arg(100)
    ->Arg(10)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
