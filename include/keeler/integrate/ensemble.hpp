// keeler/integrate/ensemble.hpp — long runs in checkpointed chunks, for any
// integrator of the common shape: a run of 10^8 yr that stops (killed, out
// of time, a power cut) loses at most the chunk in progress and goes on from
// its last checkpoint.
//
// The span [t0, t1] is cut into chunks of `chunk` years (the last one
// shorter). After each chunk the particles, the removals so far, the time
// reached and, for planets the integrator carries (I::carries_planets:
// nbody_planets in the Wisdom-Holman map), the planets are written as one checkpoint
// (io/checkpoint.hpp); every chunk starts from the checkpointed states —
// also when nothing was interrupted — so a resumed run is bitwise the same
// as an uninterrupted one. A checkpoint carries a fingerprint of the run
// (the integrator's own: its kind, options, masses and, for the
// Wisdom-Holman map, the revisions of the drift's and the map's arithmetic; the span, the chunk
// and the starting particle count; and whatever the caller adds, e.g. the
// seed of its initial conditions); continuing a checkpoint with another
// fingerprint is refused, and so is one written on another instruction set
// (core/instruction_set.hpp: the level is recorded beside the fingerprint,
// and the refusal names both). For the Wisdom-Holman map choose a chunk that is
// a whole number of steps, or each chunk ends with a shorter step.
//
//   keeler::wisdom_holman wh(keeler::nbody_planets<>(gm_star, planets), {.dt = dt, .threads = 2},
//                            keeler::no_force{}, keeler::hill_or_distance(1000.0));
//   auto r = keeler::run_checkpointed(wh, parents, 0.0, 1e8, {.dir = "run1/step1", .chunk = 1e6});
//
// An observer sees the requested times of the chunks this call computes
// (t0 in the first chunk, then (t_k, t_k+1] in each): observations of
// chunks read back from a checkpoint are not repeated.
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/instruction_set.hpp>
#include <keeler/core/particle_batch.hpp>
#include <keeler/integrate/integrator.hpp>
#include <keeler/integrate/observer.hpp>
#include <keeler/integrate/removal.hpp>
#include <keeler/io/checkpoint.hpp>
#include <keeler/systems/planetary_system.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// What a checkpointed run reports after each committed chunk.
template <class T = double>
struct chunk_report {
  std::uint64_t chunks_done = 0;  ///< of the whole run, including chunks read from the checkpoint
  std::uint64_t chunks_total = 0;
  T t = T(0);                 ///< the time reached
  std::size_t particles = 0;  ///< left at t
  double seconds = 0;         ///< wall time of this call so far
  double seconds_left = 0;    ///< estimate: this call's mean time per chunk times the chunks left
};

/// Where and how a checkpointed run keeps its work.
template <class T = double>
struct checkpoint_plan {
  std::filesystem::path dir{};                                       ///< the checkpoint directory (created)
  T chunk = T(0);                                                    ///< years per chunk, > 0
  std::vector<double> fingerprint{};                                 ///< the caller's part of the run's fingerprint
  std::size_t max_chunks = std::numeric_limits<std::size_t>::max();  ///< chunks this call may compute
  /// Called after each chunk is committed to the disk (progress, an ETA);
  /// empty: nothing is called.
  std::function<void(const chunk_report<T>&)> on_chunk{};
};

/// Where a checkpointed run stands.
template <class T = double>
struct checkpointed_run {
  particle_batch<T> particles;              ///< heliocentric, at t
  std::vector<removal_record<T>> removals;  ///< all so far, times absolute
  T t = T(0);                               ///< the time reached
  std::size_t chunks_run = 0;               ///< chunks computed by this call (0: all read)
  bool finished = false;                    ///< t = t1
};

namespace detail {

inline npy_array<double> removal_rows(const std::vector<removal_record<double>>& rs) {
  npy_array<double> a;
  a.shape = {rs.size(), 11};
  for (const auto& r : rs)
    for (double v :
         {double(r.id), r.t, double(int(r.cause)), double(r.body), r.heliocentric.r.x(), r.heliocentric.r.y(),
          r.heliocentric.r.z(), r.heliocentric.v.x(), r.heliocentric.v.y(), r.heliocentric.v.z(), r.beta})
      a.data.push_back(v);
  return a;
}

inline std::vector<removal_record<double>> removals_from_rows(const npy_array<double>& a) {
  if (a.shape.size() != 2 || a.shape[1] != 11) throw file_error("checkpoint: removals must have shape (n, 11)");
  std::vector<removal_record<double>> out;
  for (std::size_t i = 0; i < a.shape[0]; ++i) {
    const double* r = &a.data[i * 11];
    removal_record<double> rec;
    rec.id = std::int64_t(r[0]), rec.t = r[1], rec.cause = removal_cause(int(r[2])), rec.body = std::int32_t(r[3]);
    rec.heliocentric = {{r[4], r[5], r[6]}, {r[7], r[8], r[9]}};
    rec.beta = r[10];
    out.push_back(rec);
  }
  return out;
}

}  // namespace detail

namespace detail {

/// A run's fingerprint: the integrator's own, the span, the chunk, the
/// starting particle count and the caller's part.
template <class I>
std::vector<double> run_fingerprint(I& integ, std::size_t particles, double t0, double t1,
                                    const checkpoint_plan<double>& plan) {
  std::vector<double> fp = integ.fingerprint();
  for (double v : {t0, t1, plan.chunk, double(particles)}) fp.push_back(v);
  fp.insert(fp.end(), plan.fingerprint.begin(), plan.fingerprint.end());
  return fp;
}

/// [t0, t1] cut into chunks of plan.chunk years, the last one shorter.
struct chunk_schedule {
  double t0 = 0, t1 = 0, chunk = 0, dir = 1;
  std::uint64_t chunks = 0;

  chunk_schedule(const char* where, double t0_, double t1_, double chunk_) : t0(t0_), t1(t1_), chunk(chunk_) {
    require_finite(where, "t0", t0);
    require_finite(where, "t1", t1);
    require_finite(where, "plan.chunk", chunk);
    require(chunk > 0.0, where, "plan.chunk", chunk, "must be > 0 (yr)");
    dir = t1 >= t0 ? 1.0 : -1.0;
    chunks = std::uint64_t(std::max(0.0, std::ceil(std::abs(t1 - t0) / chunk - 1e-9)));
  }
  /// The time at the end of chunk k (t0 for k = 0).
  double end(std::uint64_t k) const { return k >= chunks ? t1 : t0 + dir * double(k) * chunk; }
};

/// The planets an integrator carries (nbody_planets), as rows (gm, x, y, z, vx, vy, vz).
template <class S>
npy_array<double> planet_rows(const S& sys) {
  npy_array<double> p;
  p.shape = {sys.planets(), 7};
  for (std::size_t j = 0; j < sys.planets(); ++j) {
    const auto& q = sys.planet(j);
    for (double v : {q.gm, q.heliocentric.r.x(), q.heliocentric.r.y(), q.heliocentric.r.z(), q.heliocentric.v.x(),
                     q.heliocentric.v.y(), q.heliocentric.v.z()})
      p.data.push_back(v);
  }
  return p;
}

/// Puts the planets of planet_rows back into integ's system at time t.
template <class I>
  requires(I::carries_planets)
void restore_planets(I& integ, const npy_array<double>& b, double t) {
  using S = typename I::system_type;
  std::vector<massive_body<double>> p;
  for (std::size_t i = 0; i < b.shape.at(0); ++i) {
    const double* r = &b.data[i * 7];
    p.push_back({r[0], {{r[1], r[2], r[3]}, {r[4], r[5], r[6]}}});
  }
  integ.reset_system(S(integ.system().gm_star(), std::move(p), t));
}

inline void require_same_run(const std::vector<double>& stored, const std::vector<double>& fp,
                             const std::filesystem::path& dir, const char* where) {
  if (stored != fp)
    throw invalid_input(std::string(where) + ": the checkpoint in '" + dir.string() +
                        "' belongs to a run with other settings (integrator, options, masses, the revision of its "
                        "kernels' arithmetic, span, chunk, particles or the caller's fingerprint): remove it or use "
                        "another directory");
}

/// A run goes on at the instruction set it started with (core/instruction_set.hpp):
/// another fuses multiply-adds differently, and the run would not be bitwise
/// the one it continues. A checkpoint written before levels were recorded
/// has none and is taken as it is.
inline void require_same_instruction_set(const checkpoint& c, const std::filesystem::path& dir, const char* where) {
  const auto it = c.arrays.find("instruction_set");
  if (it == c.arrays.end()) return;
  const double stored = it->second.data.at(0), now = double(int(effective_instruction_set()));
  if (stored == now) return;
  const bool known = stored == 0 || stored == 1 || stored == 2;
  throw invalid_input(
      std::string(where) + ": the checkpoint in '" + dir.string() + "' was written by a run on " +
      (known ? std::string(name(instruction_set(int(stored)))) : "instruction set " + format_value(stored)) +
      ", this one runs on " + std::string(name(instruction_set(int(now)))) +
      ": resume it where it ran, or set KEELER_INSTRUCTION_SET to its level");
}

/// The observer's times in chunk (a, b] (and a itself in the first chunk),
/// as an observer handing each snapshot to f.
template <class Observer, class F>
auto chunk_share(Observer& obs, double a, double b, bool first, F f) {
  auto share = observe_at(std::vector<double>{}, std::move(f));
  for (const double t : obs.times(a, b))
    if (first || t != a) share.at.push_back(t);
  return share;
}

/// What on_chunk is told after chunk `done` of s, this call having run `ran`
/// of them since wall0.
inline chunk_report<double> make_report(const chunk_schedule& s, std::uint64_t done, std::size_t ran,
                                        std::size_t particles, std::chrono::steady_clock::time_point wall0) {
  chunk_report<double> report;
  report.chunks_done = done, report.chunks_total = s.chunks, report.t = s.end(done), report.particles = particles;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  report.seconds_left = report.seconds / double(ran) * double(s.chunks - done);
  return report;
}

}  // namespace detail

/// Runs integ from t0 to t1 in checkpointed chunks (see the header),
/// resuming from plan.dir's checkpoint if there is one.
template <integrator I, class Observer = no_observer>
  requires(std::is_same_v<typename I::scalar_type, double>)
checkpointed_run<double> run_checkpointed(I& integ, const particle_batch<double>& start, double t0, double t1,
                                          const checkpoint_plan<double>& plan, Observer&& obs = Observer{}) {
  using T = double;
  constexpr bool carries_planets = I::carries_planets;
  constexpr const char* where = "run_checkpointed";
  const detail::chunk_schedule sched(where, t0, t1, plan.chunk);
  const std::vector<double> fp = detail::run_fingerprint(integ, start.size(), t0, t1, plan);

  checkpointed_run<T> run;
  std::uint64_t done = 0;
  if (const auto c = read_checkpoint(plan.dir)) {
    detail::require_same_run(c->at("fingerprint").data, fp, plan.dir, where);
    detail::require_same_instruction_set(*c, plan.dir, where);
    done = std::uint64_t(c->at("chunks").data.at(0));
    run.particles = batch_from_rows<T>(c->at("particles"));
    run.removals = detail::removals_from_rows(c->at("removals"));
    if constexpr (carries_planets) detail::restore_planets(integ, c->at("planets"), sched.end(done));
  } else {
    run.particles = start;
  }
  run.t = sched.end(done);
  const auto wall0 = std::chrono::steady_clock::now();
  while (done < sched.chunks && run.chunks_run < plan.max_chunks) {
    const T a = sched.end(done), b = sched.end(done + 1);
    const std::size_t before = integ.removals().size();
    if constexpr (std::is_same_v<std::remove_cvref_t<Observer>, no_observer>) {
      integ.integrate(run.particles, a, b);
    } else {
      integ.integrate(run.particles, a, b,
                      detail::chunk_share(obs, a, b, done == 0, [&](T t, const particle_batch<T>& p) { obs(t, p); }));
    }
    run.removals.insert(run.removals.end(), integ.removals().begin() + std::ptrdiff_t(before), integ.removals().end());
    ++done, ++run.chunks_run;
    run.t = b;

    checkpoint c;
    c.arrays["fingerprint"] = {{fp.size()}, fp};
    c.arrays["chunks"] = {{1}, {double(done)}};
    c.arrays["instruction_set"] = {{1}, {double(int(effective_instruction_set()))}};
    c.arrays["particles"] = batch_rows(run.particles);
    c.arrays["removals"] = detail::removal_rows(run.removals);
    if constexpr (carries_planets) c.arrays["planets"] = detail::planet_rows(integ.system());
    write_checkpoint(plan.dir, c);
    if (plan.on_chunk) plan.on_chunk(detail::make_report(sched, done, run.chunks_run, run.particles.size(), wall0));
  }
  run.finished = done >= sched.chunks;
  return run;
}

KEELER_NAMESPACE_END
