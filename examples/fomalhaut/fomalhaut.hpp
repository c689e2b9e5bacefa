// examples/fomalhaut/fomalhaut.hpp — the procedure of Chiang et al. (2009),
// "Fomalhaut's debris disk and planet", Section 3.1, Steps 1-4, on keeler.
//
//  Step 1 (sec. 3.1.1): 10^4 test particles with a uniform in 120-140 au
//    (125-140 for 0.1 M_J), e = the Laplace-Lagrange forced value (eq. ll),
//    i uniform in [0, 0.025] rad, varpi = 0, Omega and M uniform, around a
//    2.3 Msun star with one planet on its ellipse (varpi_pl = 0, starting at
//    periastron), integrated for 10^8 yr with the Wisdom-Holman map at
//    dt = 15000 d; removed inside the planet's Hill sphere or beyond 1000 au.
//  Step 2 (sec. 3.1.2): each survivor releases a grain with its position and
//    velocity, for beta = 0, 0.00625, ..., 0.4; grains integrated with
//    radiation pressure and PR drag (Bulirsch-Stoer, eps = 1e-8) for
//    t_col = 10^5 yr; removed inside the Hill sphere or beyond 10^4 au. All
//    eight beta are one batch and one run (each grain carries its beta).
//  Step 3 (sec. 3.1.3): each grain's orbit (elements about G M (1 - beta))
//    as a wire of 1000 segments on the eccentric grid (e = 0.11, a = 100-220
//    au in 0.5 au steps): N_beta(a); tau from eq. linearcombo.
//  Step 4 (sec. 3.1.4): the half-maximum radius of tau against K05's
//    a_inner = 133 au, the edge's sharpness, the chaotic-zone coefficient.
//
// Steps 1 and 2 run in checkpointed chunks (Step 1: 10^6 yr by default;
// Step 2: t_col / 10) through keeler::run_checkpointed: a resumed run is
// bitwise the same as an uninterrupted one and a long run never loses more
// than the chunk in progress.
//
// Built as fomalhaut_mpi (KEELER_FOMALHAUT_MPI), Steps 1 and 2 run over the
// ranks of mpirun (keeler::mpi::run_distributed, results on every rank),
// Steps 3 and 4 on every rank, and rank 0 alone writes the files and
// prints: its outputs are byte for byte those of one process.
#pragma once

#include <keeler/keeler.hpp>

#include <boost/math/tools/roots.hpp>
#ifdef KEELER_FOMALHAUT_MPI
#include <keeler/parallel/mpi.hpp>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

namespace fomalhaut {

namespace fs = std::filesystem;

/// A further planet of a model, beyond the first (whose chaotic zone Step
/// 4 measures the edge against): mass, orbit and where on it at t = 0.
struct planet_spec {
  double m_mj = 0;     ///< M_J
  double a = 0;        ///< au
  double e = 0;
  double inc = 0;      ///< rad, to the reference plane (the first planet's orbit)
  double Omega = 0;    ///< rad
  double varpi = 0;    ///< rad, longitude of periapsis (the first planet's is 0)
  double M = 0;        ///< rad, mean anomaly at t = 0 (0: at periastron, as the first)
};

/// A model: its first planet (on varpi = 0, at periastron at t = 0, in the
/// reference plane) and the belt's inner edge, with the paper's numbers
/// where it is one of Table 1's; any further planets; which of sec. 3.3's
/// experiments it carries.
struct model {
  double m_pl_mj;       ///< planet mass (M_J)
  double a_pl;          ///< planet semimajor axis (au), Table 1
  double e_pl_table;    ///< planet eccentricity, Table 1 (a config's e)
  double a_min;         ///< parents' initial a from a_min to settings::a_max
  int survivors_paper = -1;         ///< N_tp(t = 10^8 yr), Table 1 (-1: not a Table 1 model)
  std::vector<int> grains_paper{};  ///< N_tp after t_col per beta, Table 1
  std::vector<planet_spec> others{};  ///< further planets
  std::string name{};                 ///< output directory (empty: "M<m_pl_mj>")
  /// Sec. 3.3.1 (Fig. 8): the parents with <a> below this (au) as well as
  /// all (NaN: not shown; the paper: 132 au for 0.3 M_J, 136 au for 10 M_J).
  double fig8_cut = std::numeric_limits<double>::quiet_NaN();
  bool tcol = false;      ///< sec. 3.3.2: t_col varied and the gradual release (the paper: 1 M_J)
  bool resonant = false;  ///< sec. 3.3.3: run again with circular parents (the paper: 0.3 M_J)
};

/// The directory of a model's outputs.
inline std::string model_name(const model& m) {
  if (!m.name.empty()) return m.name;
  char b[32];
  std::snprintf(b, sizeof b, "M%g", m.m_pl_mj);
  return b;
}

/// Table 1 of Chiang et al. (2009).
inline const std::array<model, 5>& paper_models() {
  static const std::array<model, 5> m{{
      {0.1, 120.0, 0.115, 125.0, 5798, {5798, 5796, 5798, 5798, 5798, 5798, 5798, 5727}},
      {0.3, 115.5, 0.118, 120.0, 4471, {4471, 4467, 4471, 4471, 4471, 4471, 4470, 4421}},
      {1.0, 109.0, 0.123, 120.0, 4191, {4191, 4191, 4191, 4191, 4191, 4191, 4191, 4187}},
      {3.0, 101.5, 0.130, 120.0, 4466, {4466, 4456, 4454, 4465, 4465, 4466, 4466, 4456}},
      {10.0, 94.0, 0.138, 120.0, 1548, {1548, 1546, 1539, 1433, 1033, 1460, 1528, 1548}},
  }};
  return m;
}

/// The paper's beta values (Step 2).
inline const std::vector<double> paper_betas = {0, 0.00625, 0.0125, 0.025, 0.05, 0.1, 0.2, 0.4};

/// The Table 1 row of a model with one planet of a Table 1 mass at its
/// Table 1 a_pl (the rows the report compares with), or nullptr.
inline const model* table1_row(const model& m) {
  for (const auto& p : paper_models())
    if (m.others.empty() && p.m_pl_mj == m.m_pl_mj && p.a_pl == m.a_pl) return &p;
  return nullptr;
}

/// Everything a run needs besides the model (defaults: the paper's).
struct settings {
  double m_star = 2.3;                ///< Msun
  std::size_t particles = 10000;      ///< N_tp(t = 0)
  double a_max = 140.0;               ///< au
  double i_max = 0.025;               ///< rad
  double dt = 15000.0 * keeler::constants::day;  ///< yr
  double t_age = 1e8;                 ///< yr
  double chunk = 1e6;                 ///< yr per Step 1 chunk (checkpoint)
  double r_max_parents = 1000.0;      ///< au
  double t_col = 1e5;                 ///< yr
  double eps = 1e-8;                  ///< Bulirsch-Stoer accuracy (swift_bs's eps)
  double r_max_grains = 1e4;          ///< au
  std::vector<double> betas = paper_betas;  ///< Step 2's beta (one grain of each per parent)
  double e_grid = 0.11, grid_a0 = 100.0, grid_a1 = 220.0, grid_da = 0.5;
  std::size_t segments = 1000;
  double q = 3.5;                     ///< Dohnanyi size index
  double a_inner_k05 = 133.0;         ///< au: the edge Step 4 compares with (and the calibration's target)
  /// The rule for e_pl (sec. 3.1.1: eq. ll gives e_forced = 0.11 at 140.7
  /// au, K05's belt), used where a planet's e is not given.
  double rule_e_forced = 0.11, rule_a = 140.7;
  unsigned threads = 1;
  std::uint64_t seed = 2009;
  bool use_table_e_pl = true;         ///< false: the first planet's e_pl from the rule (eq. ll)
  /// Step 1's Hill-sphere check: at step ends only (false), or also along
  /// each particle's straight track over the last step (true; see
  /// keeler::hill_sphere_rule's lookback), as swift checks encounters.
  bool hill_within_step = false;
  /// Step 1's time averages (sec. 3.2.2, Figs. 5 and 7): the survivors are
  /// carried on for t_window after t_age (beta = 0) and their semimajor axes
  /// averaged over samples every window_every steps.
  double t_window = 1e5;              ///< yr
  std::size_t window_every = 4;       ///< steps between samples
  /// Sec. 3.3.2 (Fig. 9), for the 1 M_J model: beta = 0.2 and 0.4 grains
  /// taken at t_col x these factors, and the gradual release of beta = 0.2
  /// grains at this many times (0: not run).
  std::vector<double> tcol_factors = {0.3, 1.0, 3.0};
  int releases = 10;
  /// Sec. 3.3's experiments: t_col and the gradual release (1 M_J), and
  /// the resonant parents of sec. 3.3.3 (0.3 M_J with circular parents).
  bool experiments = true;
  /// Sec. 3.3.3: parents started on circular orbits (osculating e = 0: a
  /// free eccentricity equal to the forced one) instead of forced orbits.
  bool circular_parents = false;
  bool progress = true;  ///< a line about every 10% of each long stage, with the time left
};

inline double gm_star(const settings& s) { return keeler::constants::G * s.m_star; }
inline double gm_planet(const model& m) {
  return keeler::constants::G * m.m_pl_mj * keeler::constants::jupiter_mass;
}

/// e_pl for which eq. (ll) gives e_forced = 0.11 at a = 140.7 au (the
/// paper's stated rule; it gives values ~2% above Table 1, docs/secular.md).
inline double e_pl_from_rule(const model& m, const settings& s = {}) {
  return keeler::planet_eccentricity_for_forced(m.a_pl, s.rule_e_forced, s.rule_a);
}
inline double e_pl(const model& m, const settings& s) {
  return s.use_table_e_pl ? m.e_pl_table : e_pl_from_rule(m, s);
}

/// The planet at periastron, varpi_pl = 0, in the x-y plane (sec. 3.1.1).
inline keeler::cartesian_state<> planet_start(const model& m, const settings& s) {
  return keeler::state_from_elements(keeler::orbital_elements<>{m.a_pl, e_pl(m, s), 0, 0, 0, 0},
                                     gm_star(s) + gm_planet(m));
}

/// Every planet of the model at t = 0, heliocentric: the first, then the others.
inline std::vector<keeler::massive_body<>> planets_start(const model& m, const settings& s) {
  std::vector<keeler::massive_body<>> out = {{gm_planet(m), planet_start(m, s)}};
  for (const auto& p : m.others) {
    const double gm = keeler::constants::G * p.m_mj * keeler::constants::jupiter_mass;
    const auto el = keeler::orbital_elements<>::from_mean_anomaly(p.a, p.e, p.inc, p.Omega, p.varpi - p.Omega, p.M);
    out.push_back({gm, keeler::state_from_elements(el, gm_star(s) + gm)});
  }
  return out;
}

/// The forced eccentricity and its longitude at a test particle's a
/// (sec. 3.1.1): for one planet eq. (ll), along the planet's apse (varpi =
/// 0); with more, Laplace-Lagrange theory of all of them at t = 0 (M&D sec.
/// 7.8; keeler::laplace_lagrange), the planets' elements as given.
struct forced_orbit {
  double e = 0, varpi = 0;
};
/// forced_at for one model, its Laplace-Lagrange system (with more than one
/// planet) built once: call it with a.
class forced_field {
 public:
  forced_field(const model& m, const settings& s) : a_pl_(m.a_pl), e_pl_(e_pl(m, s)) {
    if (m.others.empty()) return;
    std::vector<keeler::secular_planet<>> sp = {{m.m_pl_mj * keeler::constants::jupiter_mass, m.a_pl, e_pl_}};
    for (const auto& p : m.others)
      sp.push_back({p.m_mj * keeler::constants::jupiter_mass, p.a, p.e, p.varpi, p.inc, p.Omega});
    ll_.emplace(s.m_star, sp);
  }
  forced_orbit operator()(double a) const {
    if (!ll_) return {keeler::forced_eccentricity(a_pl_, e_pl_, a), 0.0};
    const auto v = ll_->forced(a, 0.0);
    return {std::hypot(v.h, v.k), std::atan2(v.h, v.k)};
  }

 private:
  double a_pl_, e_pl_;
  std::optional<keeler::laplace_lagrange<>> ll_;
};
inline forced_orbit forced_at(const model& m, const settings& s, double a) { return forced_field(m, s)(a); }

/// Step 1's initial test particles (sec. 3.1.1), ids 0..N-1, heliocentric.
/// Returns also each particle's initial inclination (for the inclination
/// check of sec. 3.3.4).
inline keeler::particle_batch<> parents_start(const model& m, const settings& s,
                                              std::vector<double>* inclinations = nullptr) {
  constexpr double two_pi = 2 * std::numbers::pi;
  std::mt19937_64 rng(s.seed);
  auto u01 = [&rng] { return keeler::uniform(rng, 0.0, 1.0); };  // the same draws for every compiler
  keeler::particle_batch<> b;
  b.reserve(s.particles);
  if (inclinations) inclinations->assign(s.particles, 0.0);
  const forced_field forced_of(m, s);
  for (std::size_t k = 0; k < s.particles; ++k) {
    const double a = m.a_min + (s.a_max - m.a_min) * u01();
    const double inc = s.i_max * u01();
    const double Omega = two_pi * u01();
    const double M = two_pi * u01();
    const auto forced = forced_of(a);
    const double e = s.circular_parents ? 0.0 : forced.e;
    // varpi = Omega + omega = the forced varpi (mod 2 pi; 0 for one planet)
    double omega = Omega > 0 ? two_pi - Omega : 0.0;
    if (forced.varpi != 0) omega = std::remainder(forced.varpi - Omega, two_pi);
    const auto el = keeler::orbital_elements<>::from_mean_anomaly(a, e, inc, Omega, omega, M);
    b.push_back(std::int64_t(k), keeler::state_from_elements(el, gm_star(s)));
    if (inclinations) (*inclinations)[k] = inc;
  }
  return b;
}

// ---- one process or many ----------------------------------------------

/// A chunked, checkpointed run from t0 to t1: in this process, or over the
/// ranks of mpirun (fomalhaut_mpi) with the results on every rank.
/// An observer, if given, sees the whole batch at its times (over MPI: on
/// rank 0 only).
template <class Integrator, class Observer = keeler::no_observer>
keeler::checkpointed_run<> run_chunks(Integrator& integ, const keeler::particle_batch<>& start, double t0, double t1,
                                      const keeler::checkpoint_plan<>& plan, Observer&& obs = Observer{}) {
#ifdef KEELER_FOMALHAUT_MPI
  return keeler::mpi::run_distributed(integ, start, t0, t1, plan, MPI_COMM_WORLD, obs,
                                      keeler::mpi::results::everywhere);
#else
  return keeler::run_checkpointed(integ, start, t0, t1, plan, obs);
#endif
}

/// True on the process that writes the files and prints (rank 0).
inline bool root() {
#ifdef KEELER_FOMALHAUT_MPI
  return keeler::mpi::rank() == 0;
#else
  return true;
#endif
}

/// Runs f (writing a file, removing a directory) on rank 0 only; the other
/// ranks wait for it, and if it throws every rank throws.
template <class F>
void on_root(F&& f) {
#ifdef KEELER_FOMALHAUT_MPI
  keeler::mpi::collectively(MPI_COMM_WORLD, [&] {
    if (root()) f();
  });
#else
  f();
#endif
}

// ---- files -----------------------------------------------------------------

/// Rows (id, x, y, z, vx, vy, vz, beta) in a .npy file (keeler::batch_rows).
inline void write_batch(const fs::path& path, const keeler::particle_batch<>& b) {
  const auto rows = keeler::batch_rows(b);
  on_root([&] { keeler::write_npy(path.string(), rows.data, rows.shape); });  // a failure or a crash leaves the old file
}

inline keeler::particle_batch<> read_batch(const fs::path& path) {
  return keeler::batch_from_rows(keeler::read_npy<double>(path.string()));
}

// ---- Step 1 ----------------------------------------------------------------

struct step1_result {
  keeler::particle_batch<> survivors;       ///< heliocentric at t_age
  keeler::cartesian_state<> planet;         ///< the first planet, heliocentric at t_age
  std::vector<keeler::massive_body<>> planets;  ///< all of them at t_age
  std::vector<keeler::removal_record<>> removals;
  double t = 0;                              ///< time reached (t_age)
  std::size_t chunks_run = 0;                ///< chunks computed by this call (0: all from files)
};

/// The star and the planet at the start (periastron, varpi_pl = 0), to be
/// integrated by the Wisdom-Holman map (for one planet: its Kepler orbit).
inline keeler::nbody_planets<> planet_system(const model& m, const settings& s) {
  return keeler::nbody_planets<>(gm_star(s), planets_start(m, s));
}

/// Step 1's removal: the Hill sphere (at step ends, or along each step's
/// track) and r > 1000 au (sec. 3.1.1).
inline keeler::hill_or_distance_removal<> parents_removal(const settings& s) {
  return keeler::hill_or_distance(s.r_max_parents, s.hill_within_step ? s.dt : 0.0);
}

/// Step 1 with checkpoints in dir (keeler/integrate/ensemble.hpp): a call
/// finds the last checkpoint and goes on from there; max_chunks limits the
/// chunks this call computes (for tests: an interrupted run); progress
/// prints a line about every 10% of the run with an estimate of the time left.
// What identifies Step 1's initial conditions beyond the run's own
// fingerprint: the seed and the planet's orbit, the belt, the Hill check,
// and (only when set, so that earlier checkpoints stay valid) circular parents.
inline std::vector<double> step1_fingerprint(const model& m, const settings& s) {
  std::vector<double> f = {double(s.seed), e_pl(m, s), m.a_pl, s.a_max, m.a_min, s.i_max, double(s.hill_within_step)};
  if (s.circular_parents) f.push_back(1.0);
  for (const auto& p : m.others)  // only when there are (earlier checkpoints stay valid)
    f.insert(f.end(), {p.m_mj, p.a, p.e, p.inc, p.Omega, p.varpi, p.M});
  if (m.others.size() > 0 || s.m_star != 2.3) f.push_back(s.m_star);
  return f;
}

inline step1_result run_step1(const model& m, const settings& s, const fs::path& dir,
                              std::size_t max_chunks = std::size_t(-1), bool progress = false) {
  // A chunk of whole steps (10^6 yr is 24350 steps of 15000 d exactly).
  const double chunk = std::max(1.0, std::round(s.chunk / s.dt)) * s.dt;
  keeler::wisdom_holman wh(planet_system(m, s), {.dt = s.dt, .threads = s.threads}, keeler::no_force{},
                           parents_removal(s));
  // The run's own fingerprint has the integrator, dt, the masses, the span,
  // the chunk and N; the initial conditions' seed and the planet's orbit
  // are added here.
  const auto run = run_chunks(
      wh, parents_start(m, s), 0.0, s.t_age,
      {.dir = dir / "step1",
       .chunk = chunk,
       .fingerprint = step1_fingerprint(m, s),
       .max_chunks = max_chunks,
       .on_chunk = [&](const keeler::chunk_report<>& c) {
         // A line about every 10% of the run (and at its end): time, survivors, ETA.
         const std::uint64_t every = std::max<std::uint64_t>(1, c.chunks_total / 10);
         if (progress && s.progress && (c.chunks_done % every == 0 || c.chunks_done == c.chunks_total))
           std::printf("  Step 1: %.3g of %.3g yr, %zu parents left, %.1f s, about %.1f s to go\n", c.t, s.t_age,
                       c.particles, c.seconds, c.seconds_left);
       }});
  step1_result r;
  r.survivors = run.particles;
  r.planet = wh.system().planet(0).heliocentric;
  for (std::size_t j = 0; j < wh.system().planets(); ++j)
    r.planets.push_back({wh.system().planet(j).gm, wh.system().planet(j).heliocentric});
  r.removals = run.removals;
  r.t = run.t;
  r.chunks_run = run.chunks_run;
  return r;
}

// ---- Step 1's time averages (sec. 3.2.2; Figs. 5 and 7) ----------------------

/// Each Step 1 survivor's semimajor axis (heliocentric, about G M_*)
/// averaged over s.t_window after t_age, the parents carried on with the
/// same map, step and removal from their states at t_age, sampled every
/// s.window_every steps from t_age on; in the survivors' order. A parent
/// removed during the window is averaged over its samples until then. Step 2
/// starts from the states at t_age, as in the paper: the window changes
/// nothing else.
/// A conjunction of a parent with the first planet during the window
/// (sec. 3.3.3: resonant parents meet the planet only at special phases):
/// the moment their longitudes coincide, interpolated between the samples.
struct conjunction {
  std::size_t parent = 0;   ///< index in the survivors
  double t = 0;             ///< yr
  double e = 0;             ///< the parent's osculating e (about G M_*)
  double f = 0;             ///< its true anomaly, rad (0: at periastron, pi: at apoastron)
  double separation = 0;    ///< |r - r_pl|, au
};

/// With conjunctions (one-planet models only: the planet's orbit is then a
/// Kepler ellipse about G (M_* + M_pl)), every conjunction of a survivor
/// with the planet during the window is recorded.
inline std::vector<double> time_averaged_a(const settings& s, const step1_result& s1,
                                           std::vector<conjunction>* conjunctions = nullptr) {
  keeler::wisdom_holman wh(keeler::nbody_planets<>(gm_star(s), s1.planets, s1.t),
                           {.dt = s.dt, .threads = s.threads}, keeler::no_force{}, parents_removal(s));
  const std::size_t n = s1.survivors.size();
  std::unordered_map<std::int64_t, std::size_t> index;
  for (std::size_t i = 0; i < n; ++i) index[s1.survivors.id(i)] = i;
  std::vector<double> sum(n, 0.0), samples(n, 0.0);
  if (conjunctions) {
    conjunctions->clear();
    if (s1.planets.size() != 1) conjunctions = nullptr;
  }
  struct last_sample {
    double t = NAN, dlon = NAN, e = 0, f = 0, sep = 0;
  };
  std::vector<last_sample> last(conjunctions ? n : 0);
  auto sample = keeler::observe_every(double(s.window_every) * s.dt, [&](double t, const keeler::particle_batch<>& p) {
    keeler::cartesian_state<> pl = s1.planet;
    if (conjunctions) (void)keeler::kepler_drift(pl, t - s1.t, gm_star(s) + s1.planets[0].gm);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::size_t k = index.at(p.id(i));
      const auto el = keeler::elements_from_state(p.state(i), gm_star(s));
      sum[k] += el.a;
      samples[k] += 1;
      if (!conjunctions) continue;
      const auto st = p.state(i);
      const double dlon = std::remainder(std::atan2(st.r.y(), st.r.x()) - std::atan2(pl.r.y(), pl.r.x()), 2 * std::numbers::pi);
      const last_sample now{t, dlon, el.e, el.f, (st.r - pl.r).norm()};
      const auto& was = last[k];
      // A sign change of the longitude difference that is not its wrap at +-pi.
      if (!std::isnan(was.dlon) && ((was.dlon < 0) != (dlon < 0)) && std::abs(dlon - was.dlon) < std::numbers::pi) {
        const double w = was.dlon / (was.dlon - dlon);
        const auto& near = w < 0.5 ? was : now;
        conjunctions->push_back({k, was.t + w * (t - was.t), near.e, near.f, was.sep + w * (now.sep - was.sep)});
      }
      last[k] = now;
    }
  });
  auto b = s1.survivors;
  wh.integrate(b, s1.t, s1.t + s.t_window, sample);
  for (std::size_t k = 0; k < n; ++k) sum[k] /= samples[k];  // every survivor is sampled at t_age
  return sum;
}

/// The semimajor axis of the planet's exterior p:q mean-motion resonance
/// (p > q): the test-particle orbit about G M_* whose period is p/q times
/// the planet's about G (M_* + M_pl) (Kepler's third law).
inline double resonance_a(const model& m, const settings& s, int p, int q) {
  return m.a_pl * std::pow(double(p) / double(q), 2.0 / 3.0) * std::cbrt(gm_star(s) / (gm_star(s) + gm_planet(m)));
}

/// How empty a resonance is in a set of time-averaged semimajor axes.
struct resonance_count {
  int p = 0, q = 0;      ///< the p:q resonance
  double a = 0;          ///< where it lies (au)
  double count = 0;      ///< averaged a within +- half_width of it
  double expected = 0;   ///< the count the band around it (+- band, the window left out) predicts
};

/// For each exterior resonance p:q, order p - q from 1 to max_order, p up to
/// max_p, p and q coprime, lying in [a0, a1]: the averaged semimajor axes
/// within +- half_width of it against the number the neighbouring band
/// predicts. count / expected well below 1 is a gap (Fig. 5's Kirkwood-like
/// gaps); above 1, a resonance the parents occupy (Fig. 10).
inline std::vector<resonance_count> resonance_counts(const model& m, const settings& s, const std::vector<double>& mean_a,
                                                     double a0, double a1, double half_width = 0.15,
                                                     double band = 1.0, int max_order = 4, int max_p = 13) {
  std::vector<resonance_count> out;
  for (int p = 2; p <= max_p; ++p)
    for (int q = std::max(1, p - max_order); q < p; ++q) {
      if (std::gcd(p, q) != 1) continue;
      resonance_count r{p, q, resonance_a(m, s, p, q), 0, 0};
      if (r.a < a0 || r.a > a1) continue;
      double around = 0;
      for (double a : mean_a) {
        const double d = std::abs(a - r.a);
        r.count += d <= half_width;
        around += d > half_width && d <= band;
      }
      r.expected = around * half_width / (band - half_width);
      out.push_back(r);
    }
  std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.a < y.a; });
  return out;
}

// ---- Step 2 ----------------------------------------------------------------

/// The grain of parent i for beta index k: id = parent id * 100 + k.
inline std::int64_t grain_id(std::int64_t parent, std::size_t k) { return parent * 100 + std::int64_t(k); }
inline std::size_t beta_index(std::int64_t grain) { return std::size_t(grain % 100); }

/// What Step 2 records of one beta's grains for Fig. 6 (sec. 3.2.2): all of
/// them t_snapshot after release, and one grain — the first parent's — every
/// `every` years from its release on (rows t, id, x, y, z, vx, vy, vz, beta).
struct grain_record {
  std::size_t beta_index = 5;  ///< beta = 0.1
  double t_snapshot = 1e4;     ///< yr after release
  double every = 1e3;          ///< yr between the trajectory's samples
  keeler::particle_batch<> snapshot;
  std::vector<double> trajectory;
};

/// Step 2's integrator: Bulirsch-Stoer with radiation pressure and PR drag,
/// the planets on their fixed Kepler orbits from their states at t_age (t =
/// 0 here; with more than one planet their mutual pull over t_col is left
/// out, as the paper leaves out the grains' pull on the planet).
inline auto grain_integrator(const settings& s, const std::vector<keeler::massive_body<>>& planets) {
  return keeler::bulirsch_stoer(keeler::fixed_orbit_planets<>(gm_star(s), planets),
                                {.eps_rel = s.eps, .threads = s.threads}, keeler::radiation_force<>{},
                                keeler::hill_or_distance(s.r_max_grains));
}

/// Grains released from the parents with their positions and velocities, one
/// per parent and beta (each grain carries its beta), integrated together
/// for t_col with radiation pressure and PR drag and the planet on its fixed
/// orbit from its state at release; checkpointed in dir / "step2". With a
/// record, its snapshot and trajectory are taken during the run (an
/// observer: the run's results are the same bits); only a run that computes
/// all of Step 2 fills them (the chunks read from a checkpoint are not
/// observed again).
inline keeler::particle_batch<> run_step2(const settings& s, const keeler::particle_batch<>& parents,
                                          const std::vector<keeler::massive_body<>>& planets, const std::vector<double>& beta_list,
                                          const fs::path& dir, std::vector<keeler::removal_record<>>* removed = nullptr,
                                          grain_record* record = nullptr) {
  keeler::particle_batch<> grains;
  grains.reserve(parents.size() * beta_list.size());
  for (std::size_t k = 0; k < beta_list.size(); ++k)
    for (std::size_t i = 0; i < parents.size(); ++i)
      grains.push_back(grain_id(parents.id(i), k), parents.state(i), beta_list[k]);
  auto bs = grain_integrator(s, planets);
  std::vector<double> fp = {double(s.seed), double(parents.size()), s.eps};
  fp.insert(fp.end(), beta_list.begin(), beta_list.end());
  const keeler::checkpoint_plan<> plan{
      .dir = dir / "step2",
      .chunk = s.t_col / 10,
      .fingerprint = fp,
      .on_chunk = [&](const keeler::chunk_report<>& c) {  // every chunk (10% of t_col): time, grains, ETA
        if (s.progress)
          std::printf("  Step 2: %.3g of %.3g yr, %zu grains left, %.1f s, about %.1f s to go\n", c.t, s.t_col,
                      c.particles, c.seconds, c.seconds_left);
      }};
  keeler::checkpointed_run<> run;
  if (record && !parents.empty()) {
    std::vector<double> times;
    for (double t = 0; t <= s.t_col * (1 + 1e-12); t += record->every) times.push_back(std::min(t, s.t_col));
    if (record->t_snapshot <= s.t_col) times.push_back(record->t_snapshot);
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    const std::int64_t traced = grain_id(parents.id(0), record->beta_index);
    record->snapshot = {};
    record->trajectory.clear();
    run = run_chunks(bs, grains, 0.0, s.t_col, plan, keeler::observe_at(times, [&](double t, const keeler::particle_batch<>& p) {
                       for (std::size_t i = 0; i < p.size(); ++i) {
                         if (beta_index(p.id(i)) != record->beta_index) continue;
                         if (t == record->t_snapshot) record->snapshot.push_back(p, i);
                         if (p.id(i) == traced) {
                           const auto st = p.state(i);
                           for (double v : {t, double(p.id(i)), st.r.x(), st.r.y(), st.r.z(), st.v.x(), st.v.y(),
                                            st.v.z(), p.beta()[i]})
                             record->trajectory.push_back(v);
                         }
                       }
                     }));
  } else {
    run = run_chunks(bs, grains, 0.0, s.t_col, plan);
  }
  if (removed) *removed = run.removals;
  return run.particles;
}

/// The grains of one beta (index k) of a Step 2 batch.
inline keeler::particle_batch<> grains_of(const keeler::particle_batch<>& all, std::size_t k) {
  keeler::particle_batch<> out;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (beta_index(all.id(i)) == k) out.push_back(all, i);
  return out;
}

// ---- Steps 3 and 4 ---------------------------------------------------------

inline keeler::eccentric_grid<> grid(const settings& s) {
  return keeler::eccentric_grid<>(s.e_grid, 0.0, s.grid_a0, s.grid_a1, s.grid_da);
}

/// N_beta(a): the grains' wires (elements about G M (1 - beta), each grain's
/// own beta) binned on the eccentric grid, per unit area (sec. 3.1.3).
inline std::vector<double> surface_density(const settings& s, const keeler::particle_batch<>& grains) {
  keeler::wire_binner<> wb(grid(s), s.segments);
  wb.add(grains, gm_star(s));
  return wb.surface_density();
}

// ---- Sec. 3.3.2: t_col and the gradual release (Fig. 9) --------------------

/// Grains of one beta, one per body of `from` (ids grain_id(parent, k)).
inline keeler::particle_batch<> release(const keeler::particle_batch<>& from, double beta, std::size_t k) {
  keeler::particle_batch<> g;
  g.reserve(from.size());
  for (std::size_t i = 0; i < from.size(); ++i) g.push_back(grain_id(from.id(i), k), from.state(i), beta);
  return g;
}

/// One leg of Step 2's integration from t0 to t1 (years after t_age) in
/// Step 2's chunks of t_col / 10, checkpointed in dir: legs that meet at
/// chunk boundaries give, chunk for chunk, the bits of one run over their
/// whole span (each chunk starts from the checkpointed states), so the
/// state at t_col of a leg to 3 t_col is Step 2's.
inline keeler::particle_batch<> grain_leg(const settings& s, const std::vector<keeler::massive_body<>>& planets,
                                          const keeler::particle_batch<>& start, double t0, double t1,
                                          const fs::path& dir) {
  auto bs = grain_integrator(s, planets);
  const keeler::checkpoint_plan<> plan{
      .dir = dir, .chunk = s.t_col / 10, .fingerprint = {double(s.seed), double(start.size()), s.eps, t0}};
  return run_chunks(bs, start, t0, t1, plan).particles;
}

/// The surface densities of the t_col experiment: grains of each beta
/// (the paper: 0.2 and 0.4) released at t_age and taken at each of t_cols (ascending; chained legs,
/// so the one at Step 2's t_col is Step 2's).
struct tcol_result {
  std::vector<double> betas, t_cols;
  std::vector<std::vector<std::vector<double>>> density;  ///< [beta][t_col][bin]
  std::vector<std::vector<double>> mean_a;   ///< the grains' mean osculating a (about G M (1 - beta))
  /// Per beta: the mean a at the last t_col that the orbit-averaged PR drag
  /// predicts from the grains at Step 2's t_col (NaN if that is the last).
  std::vector<double> pr_predicted_mean_a;
};

inline tcol_result tcol_experiment(const settings& s, const keeler::particle_batch<>& parents,
                                   const std::vector<keeler::massive_body<>>& planets, const std::vector<double>& beta_list,
                                   const std::vector<double>& t_cols, const fs::path& dir) {
  tcol_result r{beta_list, t_cols, {}, {}, {}};
  for (std::size_t b = 0; b < beta_list.size(); ++b) {
    auto grains = release(parents, beta_list[b], b);
    double t = 0;
    r.density.emplace_back();
    r.mean_a.emplace_back();
    for (std::size_t k = 0; k < t_cols.size(); ++k) {
      grains = grain_leg(s, planets, grains, t, t_cols[k], dir / ("beta" + std::to_string(b)) / ("leg" + std::to_string(k)));
      t = t_cols[k];
      r.density.back().push_back(surface_density(s, grains));
      double sum = 0, rate = 0;  // of a, and of the orbit-averaged PR da/dt
      for (std::size_t i = 0; i < grains.size(); ++i) {
        const auto el = keeler::elements_from_state(grains.state(i), gm_star(s) * (1 - beta_list[b]));
        sum += el.a;
        rate += keeler::pr_drag_da_dt(gm_star(s), beta_list[b], el.a, el.e);
      }
      r.mean_a.back().push_back(grains.empty() ? NAN : sum / double(grains.size()));
      if (t == s.t_col) {
        r.pr_predicted_mean_a.push_back(grains.empty() ? NAN
                                                       : r.mean_a.back().back() + rate / double(grains.size()) *
                                                                                      (t_cols.back() - s.t_col));
      }
    }
  }
  return r;
}

/// The gradual release (sec. 3.3.2): release i of n at i t_col / n: the
/// parents carried on with beta = 0 (Step 2's integrator: the same planet)
/// to i t_col / n, the grains of beta released from them there and
/// integrated to t_col. Returns each release's surface density at t_col
/// (release 0 is the single release of Step 2).
inline std::vector<std::vector<double>> gradual_release(const settings& s,
                                                        const keeler::particle_batch<>& parents,
                                                        const std::vector<keeler::massive_body<>>& planets, double beta, int n,
                                                        const fs::path& dir) {
  std::vector<std::vector<double>> out;
  keeler::particle_batch<> carried = parents;
  const double dt = s.t_col / n;
  for (int i = 0; i < n; ++i) {
    const double t_release = i * dt;
    if (i > 0)
      carried = grain_leg(s, planets, carried, (i - 1) * dt, t_release, dir / ("parents" + std::to_string(i)));
    const auto grains = grain_leg(s, planets, release(carried, beta, 0), t_release, s.t_col,
                                  dir / ("release" + std::to_string(i)));
    out.push_back(surface_density(s, grains));
  }
  return out;
}

/// The width of a profile's inner edge: from the first bin centre at which
/// it reaches 10% of its peak to the first at which it reaches 90%
/// (interpolated), in au; a sharper edge has a smaller width. Less sensitive
/// to the noise of the peak bin than delta (sec. 3.3.1 compares edges by eye).
inline double rise_width(const keeler::eccentric_grid<>& g, const std::vector<double>& f) {
  const double peak = *std::max_element(f.begin(), f.end());
  auto crossing = [&](double level) {
    for (std::size_t i = 1; i < f.size(); ++i)
      if (f[i] >= level * peak) return g.centre(i - 1) + (level * peak - f[i - 1]) / (f[i] - f[i - 1]) * g.da();
    return g.centre(0);
  };
  return crossing(0.9) - crossing(0.1);
}

/// What Step 4 compares, per model.
struct edge_measures {
  keeler::profile_measures<> tau;  ///< peak, a_half, delta
  double coefficient = 0;           ///< (a_half - a_pl) / (mu^(2/7) a_pl), eq. (mine)
  double hill_separation = 0;       ///< (a_half - a_pl) / R_H, R_H = (mu/3)^(1/3) a_pl
  double apocentre = 0;             ///< a_pl (1 + e_pl)
};

inline edge_measures measure_edge(const model& m, const settings& s, const std::vector<double>& tau) {
  edge_measures e;
  e.tau = keeler::measure_profile(grid(s), tau);
  const double mu = m.m_pl_mj * keeler::constants::jupiter_mass / s.m_star;
  e.coefficient = (e.tau.a_half - m.a_pl) / (std::pow(mu, 2.0 / 7.0) * m.a_pl);
  e.hill_separation = (e.tau.a_half - m.a_pl) / (std::cbrt(mu / 3) * m.a_pl);
  e.apocentre = m.a_pl * (1 + e_pl(m, s));
  return e;
}


// ---- Calibration: a_pl tuned until the edge is at 133 au (sec. 3.2.2) -------

/// Steps 1-4 reduced to what the calibration needs: the number of stable
/// parents and the half-maximum radius of tau (Step 2 for every beta of the
/// paper, eq. linearcombo). Checkpointed in dir like run_model's steps.
struct edge_run {
  std::size_t survivors = 0;
  double a_half = 0;
  /// The standard deviation of a_half over bootstrap resamples of the
  /// parents (each parent's grains, all beta, drawn together; NaN without).
  double a_half_sd = NAN;
};

/// Steps 1-4 of model m; with bootstrap > 0, also the spread that the finite
/// number of parents gives a_half: the survivors drawn with replacement
/// (keeler::uniform, the same draws everywhere) `bootstrap` times, each
/// draw's tau measured (Efron & Tibshirani 1993, ch. 6).
inline edge_run edge_of(const model& m, const settings& s, const fs::path& dir, int bootstrap = 0) {
  const auto s1 = run_step1(m, s, dir, std::size_t(-1), /*progress=*/true);  // lines if s.progress
  const std::vector<double>& beta_list = s.betas;
  const auto all = run_step2(s, s1.survivors, s1.planets, beta_list, dir);
  std::vector<keeler::beta_profile<double>> profiles;
  for (std::size_t k = 0; k < beta_list.size(); ++k) profiles.push_back({beta_list[k], surface_density(s, grains_of(all, k))});
  edge_run r{s1.survivors.size(), keeler::measure_profile(grid(s), keeler::optical_depth(profiles, s.q)).a_half, NAN};
  const std::size_t n = s1.survivors.size();
  if (bootstrap <= 0 || n < 2) return r;
  std::unordered_map<std::int64_t, std::size_t> parent;
  for (std::size_t i = 0; i < n; ++i) parent[s1.survivors.id(i)] = i;
  std::vector<std::size_t> owner(all.size());
  std::vector<keeler::orbital_elements<>> wires(all.size());
  std::vector<std::vector<std::size_t>> of_beta(beta_list.size());  // each beta's grains, in order
  for (std::size_t i = 0; i < all.size(); ++i) {
    owner[i] = parent.at(all.id(i) / 100);  // grain_id: parent id * 100 + beta index
    wires[i] = keeler::grain_elements(all, i, gm_star(s));
    of_beta.at(beta_index(all.id(i))).push_back(i);
  }
  const auto g = grid(s);
  std::mt19937_64 rng(s.seed ^ 0xb0075ull);
  double sum = 0, sum2 = 0;
  for (int b = 0; b < bootstrap; ++b) {
    std::vector<double> count(n, 0.0);
    for (std::size_t j = 0; j < n; ++j) count[std::min(n - 1, std::size_t(keeler::uniform(rng, 0.0, double(n))))] += 1;
    std::vector<keeler::beta_profile<double>> drawn;
    for (std::size_t k = 0; k < beta_list.size(); ++k) {
      keeler::wire_binner<> wb(g, s.segments);
      for (const std::size_t i : of_beta[k])
        if (count[owner[i]] > 0) wb.add(wires[i], count[owner[i]]);
      drawn.push_back({beta_list[k], wb.surface_density()});
    }
    const double a = keeler::measure_profile(g, keeler::optical_depth(drawn, s.q)).a_half;
    sum += a, sum2 += a * a;
  }
  const double mean = sum / bootstrap;
  r.a_half_sd = std::sqrt(std::max(0.0, (sum2 - bootstrap * mean * mean) / (bootstrap - 1)));
  return r;
}

/// One evaluation of the calibration: a trial a_pl, the e_pl used there,
/// and the edge it gave.
struct calibration_trial {
  double a_pl = 0, e_pl = 0, a_half = 0;
  double a_half_sd = NAN;  ///< bootstrap spread of a_half (edge_run)
  std::size_t survivors = 0;
};

struct calibration_result {
  double a_pl = NAN;        ///< the root: the middle of the last bracket
  double lo = NAN, hi = NAN;  ///< the last bracket (a_half - target changes sign in it)
  /// The spread of the root that the parents' finite number gives: the
  /// bootstrap spread of a_half at the trial nearest the root over the slope
  /// a_half / a_pl (the chaotic zone, and with it the edge, scales with a_pl).
  double a_pl_sd = NAN;
  std::vector<calibration_trial> trials;  ///< in the order evaluated
};

/// The root of a_half(a_pl) = target by Boost.Math's toms748_solve (Alefeld,
/// Potra & Shi 1995: bracketing, so a noisy a_half cannot send it off).
/// The bracket is found first: from guess and guess + step (toward the
/// target, on the assumption that a_half grows with a_pl: the chaotic zone
/// scales with a_pl), moving by step until the sign changes; then toms748
/// narrows it to `tolerance` au. evaluate(a_pl) returns a calibration_trial;
/// at most max_evaluations calls. A bracket not found throws, naming the
/// range tried.
template <class Evaluate>
calibration_result calibrate_a_pl(Evaluate&& evaluate, double target, double guess, double step, double tolerance,
                                  int max_evaluations = 12) {
  keeler::detail::require(step > 0, "calibrate_a_pl", "step", step, "must be > 0 (au)");
  keeler::detail::require(tolerance > 0, "calibrate_a_pl", "tolerance", tolerance, "must be > 0 (au)");
  calibration_result r;
  auto f = [&](double a) {
    if (int(r.trials.size()) >= max_evaluations)
      throw keeler::numerical_failure("calibrate_a_pl: no root to " + std::to_string(tolerance) + " au within " +
                                      std::to_string(max_evaluations) + " evaluations");
    r.trials.push_back(evaluate(a));
    return r.trials.back().a_half - target;
  };
  double a0 = guess, f0 = f(a0);
  if (f0 == 0) {
    r.a_pl = r.lo = r.hi = a0;
    return r;
  }
  const double dir = f0 < 0 ? 1.0 : -1.0;  // a_half below the target: move the planet out
  double a1 = a0 + dir * step, f1 = f(a1);
  while (f1 * f0 > 0) {
    a0 = a1, f0 = f1;
    a1 = a0 + dir * step;
    f1 = f(a1);
  }
  double lo = std::min(a0, a1), hi = std::max(a0, a1);
  double flo = lo == a0 ? f0 : f1, fhi = lo == a0 ? f1 : f0;
  if (flo == 0 || fhi == 0) {
    r.a_pl = r.lo = r.hi = flo == 0 ? lo : hi;
    return r;
  }
  std::uintmax_t iterations = std::uintmax_t(std::max(1, max_evaluations - int(r.trials.size())));
  const auto [l, h] = boost::math::tools::toms748_solve(
      f, lo, hi, flo, fhi, [tolerance](double x, double y) { return std::abs(y - x) <= tolerance; }, iterations);
  r.lo = l, r.hi = h, r.a_pl = (l + h) / 2;
  const calibration_trial* near = &r.trials.front();
  for (const auto& x : r.trials)
    if (std::abs(x.a_pl - r.a_pl) < std::abs(near->a_pl - r.a_pl)) near = &x;
  r.a_pl_sd = near->a_half_sd * near->a_pl / near->a_half;
  return r;
}

/// e_pl at a trial a_pl: eq. (ll)'s rule (e_forced = 0.11 at 140.7 au),
/// scaled by Table 1's e_pl over the rule's at Table 1's a_pl, so that the
/// trial at Table 1's a_pl has Table 1's e_pl (the table's values lie ~2%
/// below the rule's, docs/secular.md); `rule_only`: the rule itself.
inline double calibration_e_pl(const model& m, const settings& s, double a_pl, bool rule_only) {
  model trial = m;
  trial.a_pl = a_pl;
  const double rule = e_pl_from_rule(trial, s);
  return rule_only ? rule : rule * m.e_pl_table / e_pl_from_rule(m, s);
}

/// How the calibration searches (a config's [calibration] table).
struct calibration_options {
  int seeds = 2;            ///< seeds from settings::seed on, one calibration each
  double step = 1.0;        ///< au: the first trial's distance from the model's a_pl
  double tolerance = 0.25;  ///< au: the final bracket's width
  int bootstrap = 40;       ///< resamples of the parents for a_half's spread
  bool rule_only = false;   ///< e_pl from eq. (ll)'s rule itself (not scaled to Table 1's)
  double guess = NAN;       ///< au: the first trial (NaN: the model's a_pl)
};

/// The paper's procedure for one model and seed: a_pl found so that tau's
/// half-maximum radius is s.a_inner_k05, each evaluation Steps 1-4 at the
/// trial a_pl (checkpointed under dir / "a<a_pl>", so a rerun reads them).
inline calibration_result calibrate_model(const model& m, const settings& s, const fs::path& dir,
                                          const calibration_options& c = {}) {
  return calibrate_a_pl(
      [&](double a_pl) {
        model trial = m;
        trial.a_pl = a_pl;
        trial.e_pl_table = calibration_e_pl(m, s, a_pl, c.rule_only);
        settings st = s;
        st.use_table_e_pl = true;  // the trial's e_pl
        char name[32];
        std::snprintf(name, sizeof name, "a%.4f", a_pl);
        const auto e = edge_of(trial, st, dir / name, c.bootstrap);
        return calibration_trial{a_pl, trial.e_pl_table, e.a_half, e.a_half_sd, e.survivors};
      },
      s.a_inner_k05, std::isnan(c.guess) ? m.a_pl : c.guess, c.step, c.tolerance);
}

}  // namespace fomalhaut
