// benchmarks/peers/rebound_side_by_side.cpp — keeler and REBOUND on the same
// work, in one process, alternating run by run, from the same initial
// states (tests/support/anchors_system.hpp). Built only when CMake is given
// a REBOUND source tree (-DKEELER_REBOUND_SOURCE=<dir>); docs/peers.md says
// how, and scripts/peers.sh turns the output into that page's tables.
//
// Sections (each printed as one JSON object per line on stdout):
//  wh_speed  the Wisdom-Holman benchmark's work (BM_wisdom_holman_step):
//            dt = 15000 d, N = 10^4 and 1000, 256-step calls, Hill-sphere
//            and 1000 au removal (or none); ns per particle-step, counting
//            the particles alive at the start of each call. REBOUND: WHFast,
//            Jacobi coordinates, no corrector, safe_mode 0; a heartbeat flags
//            what keeler's rules would remove, removed after each call.
//  wh_error  error against cost with symplectic correctors: 1000 regular
//            particles (a >= 130 au) over 10^4 yr, no removal, a range of
//            steps and the orders 0, 3, 5 and 11 on both codes; the final
//            position errors against Bulirsch-Stoer at eps = 1e-14 on the
//            exact one-planet problem (the planet on its two-body orbit).
//  bs        Bulirsch-Stoer with radiation pressure and Poynting-Robertson
//            drag (beta = 0.1), 10^4 yr, 64 and 1000 grains (the
//            BM_bulirsch_stoer_orbit grains), over a range of eps; keeler
//            with the planet on its fixed orbit and integrated
//            (nbody_planets), the system made inside the timing; REBOUND's
//            BS, whose planet is always integrated. Errors per grain against
//            the same reference.
// Usage: rebound_side_by_side [rounds] [section ...]   (default: 3 rounds, all)
#include <keeler/keeler.hpp>

#include "bench_util.hpp"
#include "support/anchors_system.hpp"

// REBOUND's headers are C99: `restrict` is theirs, and the version strings
// are declared in its internal header only.
#define restrict __restrict
extern "C" {
#include "rebound.h"
extern const char* reb_version_str;
extern const char* reb_githash_str;
}
#undef restrict

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace {
using keeler_test::anchors;
using clock_type = std::chrono::steady_clock;
constexpr double beta = 0.1, span = 1e4, r_max = 1000;

double seconds(const std::function<void()>& f) {
  const auto t0 = clock_type::now();
  f();
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

// ---------------------------------------------------------------- REBOUND

// Star, planet and the batch's particles (heliocentric), massless test
// particles, in the centre-of-mass frame as REBOUND integrates them.
reb_simulation* rebound_system(const keeler::particle_batch<>& p) {
  reb_simulation* r = reb_simulation_create();
  r->G = keeler::constants::G;
  reb_particle star{};
  star.m = anchors::star_mass;
  reb_simulation_add(r, star);
  const auto pl = anchors::planet();
  reb_particle planet{};
  planet.m = keeler::constants::jupiter_mass;
  planet.x = pl.r.x(), planet.y = pl.r.y(), planet.z = pl.r.z();
  planet.vx = pl.v.x(), planet.vy = pl.v.y(), planet.vz = pl.v.z();
  reb_simulation_add(r, planet);
  for (std::size_t i = 0; i < p.size(); ++i) {
    reb_particle q{};
    q.x = p.x()[i], q.y = p.y()[i], q.z = p.z()[i], q.vx = p.vx()[i], q.vy = p.vy()[i], q.vz = p.vz()[i];
    reb_simulation_add(r, q);
  }
  r->N_active = 2;
  r->testparticle_type = 0;
  reb_simulation_move_to_com(r);
  return r;
}

// The test particles' heliocentric positions.
std::vector<keeler::vec3<>> rebound_positions(const reb_simulation* r) {
  std::vector<keeler::vec3<>> out;
  const reb_particle s = r->particles[0];
  for (std::size_t i = 2; i < r->N; ++i)
    out.emplace_back(r->particles[i].x - s.x, r->particles[i].y - s.y, r->particles[i].z - s.z);
  return out;
}

reb_integrator_whfast_state* use_whfast(reb_simulation* r, double dt, unsigned corrector) {
  auto* w = static_cast<reb_integrator_whfast_state*>(reb_simulation_set_integrator(r, "whfast"));
  w->coordinates = reb_integrator_whfast_state::REB_INTEGRATOR_WHFAST_COORDINATES_JACOBI;
  w->corrector = corrector;
  w->safe_mode = 0;
  r->dt = dt;
  return w;
}

// keeler's removal rules as a REBOUND heartbeat: inside the planet's Hill
// sphere (its osculating heliocentric a) or beyond r_max of the star.
std::vector<unsigned char> rebound_flags;
void flag_like_keeler(reb_simulation* r) {
  const reb_particle* ps = r->particles;
  const reb_particle s = ps[0], p = ps[1];
  const double gms = r->G * s.m, gmp = r->G * p.m;
  const double dx = p.x - s.x, dy = p.y - s.y, dz = p.z - s.z, ux = p.vx - s.vx, uy = p.vy - s.vy, uz = p.vz - s.vz;
  const double inv_a = 2 / std::sqrt(dx * dx + dy * dy + dz * dz) - (ux * ux + uy * uy + uz * uz) / (gms + gmp);
  const double rh = inv_a > 0 ? std::cbrt(gmp / (3 * gms)) / inv_a : 0;
  for (std::size_t i = 2; i < r->N; ++i) {
    const double ex = ps[i].x - p.x, ey = ps[i].y - p.y, ez = ps[i].z - p.z;
    const double fx = ps[i].x - s.x, fy = ps[i].y - s.y, fz = ps[i].z - s.z;
    if (ex * ex + ey * ey + ez * ez < rh * rh || !(fx * fx + fy * fy + fz * fz <= r_max * r_max)) rebound_flags[i] = 1;
  }
}
void remove_flagged(reb_simulation* r) {
  std::size_t k = 2;
  for (std::size_t i = 2; i < r->N; ++i) {
    if (rebound_flags[i]) continue;
    r->particles[k] = r->particles[i], rebound_flags[k] = 0, ++k;
  }
  if (k != r->N) r->N = k, r->did_modify_particles = 1;
  std::fill(rebound_flags.begin(), rebound_flags.end(), 0);
}

// ----------------------------------------------------------------- output

void emit(const std::string& fields) { std::printf("{%s}\n", fields.c_str()), std::fflush(stdout); }
std::string kv(const char* k, double v) {
  char b[96];
  std::snprintf(b, sizeof b, "\"%s\": %.6g", k, v);
  return b;
}
std::string kv(const char* k, const std::string& v) { return "\"" + std::string(k) + "\": \"" + v + "\""; }

// Worst and median relative position errors against a reference.
std::pair<double, double> errors(const std::vector<keeler::vec3<>>& r, const std::vector<keeler::vec3<>>& ref) {
  std::vector<double> e(r.size());
  for (std::size_t i = 0; i < r.size(); ++i) e[i] = (r[i] - ref[i]).norm() / ref[i].norm();
  std::sort(e.begin(), e.end());
  return {e.back(), e[e.size() / 2]};
}
std::vector<keeler::vec3<>> positions(const keeler::particle_batch<>& b) {
  std::vector<keeler::vec3<>> out;
  for (std::size_t i = 0; i < b.size(); ++i) out.push_back(b.position(i));
  return out;
}

// ------------------------------------------------------ Wisdom-Holman speed

keeler::nbody_planets<> anchors_planets() {
  return keeler::nbody_planets<>(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}});
}

// ns per particle-step over `calls` calls of 256 steps after one to warm up.
double keeler_wh_speed(std::size_t n, int calls, bool removal) {
  auto p = anchors::particles(n, 2026);
  const double dt = anchors::dt();
  auto run = [&](auto rule) {
    keeler::wisdom_holman wh(anchors_planets(), {.dt = dt, .segment_steps = 256}, keeler::no_force{}, rule);
    double t = 0, elapsed = 0, particle_steps = 0;
    for (int c = 0; c <= calls; ++c) {
      const double live = double(p.size());
      const double s = seconds([&] { wh.integrate(p, t, t + 256 * dt); });
      t += 256 * dt;
      if (c > 0) elapsed += s, particle_steps += live * 256;
    }
    return elapsed / particle_steps * 1e9;
  };
  return removal ? run(keeler::hill_or_distance(r_max)) : run(keeler::no_removal{});
}

double rebound_wh_speed(std::size_t n, int calls, bool removal) {
  reb_simulation* r = rebound_system(anchors::particles(n, 2026));
  use_whfast(r, anchors::dt(), 0);
  rebound_flags.assign(r->N, 0);
  if (removal) r->heartbeat = flag_like_keeler;
  double elapsed = 0, particle_steps = 0;
  for (int c = 0; c <= calls; ++c) {
    const double live = double(r->N - 2);
    const double s = seconds([&] {
      reb_simulation_steps(r, 256);  // ends synchronized
      if (removal) remove_flagged(r);
    });
    if (c > 0) elapsed += s, particle_steps += live * 256;
  }
  reb_simulation_free(r);
  return elapsed / particle_steps * 1e9;
}

void wh_speed(int round) {
  for (const bool removal : {true, false})
    for (const std::size_t n : {std::size_t(10000), std::size_t(1000)}) {
      const int calls = n == 10000 ? 10 : 50;
      const double rb = rebound_wh_speed(n, calls, removal), k = keeler_wh_speed(n, calls, removal);
      emit(kv("section", std::string("wh_speed")) + ", " + kv("round", round) + ", " + kv("n", double(n)) + ", " +
           kv("removal", removal ? 1.0 : 0.0) + ", " + kv("rebound_ns", rb) + ", " + kv("keeler_ns", k));
    }
}

// ------------------------------------------------ Wisdom-Holman error/cost

// Particles of the benchmark system on regular orbits (a >= 130 au: > 3 Hill
// radii from the planet over 10^4 yr), so that errors are the methods'.
keeler::particle_batch<> regular_particles(std::size_t n) {
  const auto all = anchors::particles(4 * n, 7);
  keeler::particle_batch<> out;
  for (std::size_t i = 0; i < all.size() && out.size() < n; ++i)
    if (keeler::elements_from_state(all.state(i), anchors::gm_star()).a >= 130) out.push_back(all.id(i), all.state(i));
  return out;
}

keeler::fixed_orbit_planets<> fixed_planet() {
  return keeler::fixed_orbit_planets<>(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}});
}

template <class Force = keeler::no_force>
std::vector<keeler::vec3<>> reference(keeler::particle_batch<> p, Force force = Force{}) {
  keeler::bulirsch_stoer bs(fixed_planet(), {.eps_rel = 1e-14, .threads = 2}, force);
  bs.integrate(p, 0, span);
  return positions(p);
}

void wh_error(int round) {
  static const auto start = regular_particles(1000);
  static const auto ref = reference(start);
  for (const int steps : {60, 120, 240, 480, 960, 1920})
    for (const unsigned order : {0u, 3u, 5u, 11u}) {
      const double dt = span / steps;
      reb_simulation* r = rebound_system(start);
      use_whfast(r, dt, order);
      const double t_rb = seconds([&] { reb_simulation_steps(r, steps); });
      const auto e_rb = errors(rebound_positions(r), ref);
      reb_simulation_free(r);
      auto p = start;
      const double t_k = seconds([&] {
        keeler::wisdom_holman wh(anchors_planets(), {.dt = dt, .corrector = order});
        wh.integrate(p, 0, span);
      });
      const auto e_k = errors(positions(p), ref);
      const double n = double(start.size());
      emit(kv("section", std::string("wh_error")) + ", " + kv("round", round) + ", " + kv("steps", steps) + ", " +
           kv("corrector", order) + ", " + kv("rebound_us", t_rb / n * 1e6) + ", " + kv("rebound_worst", e_rb.first) +
           ", " + kv("rebound_median", e_rb.second) + ", " + kv("keeler_us", t_k / n * 1e6) + ", " +
           kv("keeler_worst", e_k.first) + ", " + kv("keeler_median", e_k.second));
    }
}

// ---------------------------------------------------------- Bulirsch-Stoer

keeler::particle_batch<> grains(std::size_t n) {
  const auto p = anchors::particles(n, 11);
  keeler::particle_batch<> b;
  for (std::size_t i = 0; i < p.size(); ++i) b.push_back(p.id(i), p.state(i), beta);
  return b;
}

// Radiation pressure and PR drag on REBOUND's test particles (Burns, Lamy &
// Soter 1979, eq. 5, as keeler::radiation_force), relative to the star.
void rebound_radiation(reb_simulation* r) {
  reb_particle* ps = r->particles;
  const reb_particle s = ps[0];
  const double gmb = r->G * s.m * beta, inv_c = 1 / keeler::constants::c;
  for (std::size_t i = 2; i < r->N; ++i) {
    const double dx = ps[i].x - s.x, dy = ps[i].y - s.y, dz = ps[i].z - s.z;
    const double ux = ps[i].vx - s.vx, uy = ps[i].vy - s.vy, uz = ps[i].vz - s.vz;
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double hx = dx / d, hy = dy / d, hz = dz / d, vr = ux * hx + uy * hy + uz * hz, f = gmb / (d * d);
    ps[i].ax += f * (hx - (vr * hx + ux) * inv_c);
    ps[i].ay += f * (hy - (vr * hy + uy) * inv_c);
    ps[i].az += f * (hz - (vr * hz + uz) * inv_c);
  }
}

// The planetary system is made inside the timing (fixed orbits: their
// table; nbody_planets: the integrator's table of them), as REBOUND
// integrates its planet inside its own.
template <class MakeSystem>
std::pair<double, std::vector<keeler::vec3<>>> keeler_bs(MakeSystem make, const keeler::particle_batch<>& start,
                                                         double eps) {
  keeler::particle_batch<> b;
  const double t = seconds([&] {
    keeler::bulirsch_stoer bs(make(), {.eps_rel = eps}, keeler::radiation_force<>{});
    b = start;
    bs.integrate(b, 0, span);
  });
  return {t, positions(b)};
}

std::pair<double, std::vector<keeler::vec3<>>> rebound_bs(const keeler::particle_batch<>& start, double eps) {
  reb_simulation* r = rebound_system(start);
  auto* bs = static_cast<reb_integrator_bs_state*>(reb_simulation_set_integrator(r, "bs"));
  bs->eps_rel = eps, bs->eps_abs = eps;
  r->dt = 1.0;  // the first step's guess; adaptive
  r->additional_forces = rebound_radiation;
  r->force_is_velocity_dependent = 1;
  const double t = seconds([&] { reb_simulation_integrate(r, span); });
  auto pos = rebound_positions(r);
  reb_simulation_free(r);
  return {t, pos};
}

void bs(int round) {
  for (const std::size_t n : {std::size_t(64), std::size_t(1000)}) {
    const auto start = grains(n);
    static std::vector<std::vector<keeler::vec3<>>> refs(2);
    auto& ref = refs[n == 64 ? 0 : 1];
    if (ref.empty()) ref = reference(start, keeler::radiation_force<>{});
    auto line = [&](const char* code, double eps, const std::pair<double, std::vector<keeler::vec3<>>>& run) {
      const auto e = errors(run.second, ref);
      emit(kv("section", std::string("bs")) + ", " + kv("round", round) + ", " + kv("n", double(n)) + ", " +
           kv("code", std::string(code)) + ", " + kv("eps", eps) + ", " + kv("us_per_grain", run.first / n * 1e6) +
           ", " + kv("worst", e.first) + ", " + kv("median", e.second));
    };
    for (int k = 6; k <= 12; ++k) {
      const double eps = std::pow(10.0, -k);
      line("rebound", eps, rebound_bs(start, eps));
    }
    for (int k = 8; k <= 13; ++k) {
      const double eps = std::pow(10.0, -k);
      line("keeler_fixed", eps, keeler_bs(fixed_planet, start, eps));
      line("keeler_nbody", eps, keeler_bs(anchors_planets, start, eps));
    }
  }
}
}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 3;
  std::vector<std::string> sections;
  for (int i = 2; i < argc; ++i) sections.emplace_back(argv[i]);
  if (sections.empty()) sections = {"wh_speed", "wh_error", "bs"};
  emit(kv("section", std::string("context")) + ", " + kv("cpu", keeler_bench::cpu_model()) + ", " +
       kv("cores", double(std::thread::hardware_concurrency())) + ", " +
       kv("rebound_version", std::string(reb_version_str)) + ", " +
       kv("rebound_githash", std::string(reb_githash_str)) + ", " +
       kv("keeler_kernels", std::string(keeler::name(keeler::effective_instruction_set()))));
  for (int round = 1; round <= rounds; ++round)
    for (const auto& s : sections) {
      if (s == "wh_speed") wh_speed(round);
      if (s == "wh_error") wh_error(round);
      if (s == "bs") bs(round);
    }
}
