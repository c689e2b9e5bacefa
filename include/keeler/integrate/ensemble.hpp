// keeler/integrate/ensemble.hpp — long Wisdom-Holman runs in checkpointed
// chunks: a run of 10^8 yr that stops (killed, out of time, a power cut)
// loses at most the chunk in progress and goes on from its last checkpoint.
//
// The run is cut into chunks of chunk_steps steps. Every chunk starts a
// fresh wisdom_holman from the heliocentric states written at the end of the
// previous chunk (io/checkpoint.hpp) — also when nothing was interrupted —
// so a resumed run is bitwise the same as an uninterrupted one. (The
// restart synchronizes the velocities at each chunk boundary, exactly for
// gravity; for velocity-dependent kicks see wisdom_holman's
// particles_heliocentric.) A checkpoint records the particles, the planets,
// the removals so far (times from the run's start), the steps done, and a
// fingerprint of the run (dt, chunk_steps, the starting particle count, the
// planets' GMs, and whatever the caller adds); continuing a checkpoint with
// another fingerprint is refused.
//
//   auto r = keeler::run_wisdom_holman_checkpointed(gm_star, planets, start, dt,
//                                                   total_steps, chunk_steps, "run1/step1");
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/particle_batch.hpp>
#include <keeler/forces/point_mass_gravity.hpp>
#include <keeler/integrate/removal.hpp>
#include <keeler/integrate/wisdom_holman.hpp>
#include <keeler/io/checkpoint.hpp>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// Where a checkpointed run stands.
template <class T = double>
struct checkpointed_run {
  particle_batch<T> particles;            ///< heliocentric, synchronized
  std::vector<massive_body<T>> planets;   ///< heliocentric
  std::vector<removal_record<T>> removals;
  std::uint64_t steps = 0;                ///< steps done since the start
  std::size_t chunks_run = 0;             ///< chunks computed by this call (0: all read)
  T time(T dt) const { return T(steps) * dt; }
};

/// Runs the Wisdom-Holman map for total_steps steps of dt in chunks of
/// chunk_steps, checkpointing into dir after each chunk and resuming from
/// dir's checkpoint if there is one (see the header). At most max_chunks
/// chunks are computed by this call. extra_fingerprint joins the run's own.
template <class T = double, class Force = point_mass_gravity,
          class Removal = removal_rules<hill_sphere_rule<T>, beyond_distance_rule<T>>>
checkpointed_run<T> run_wisdom_holman_checkpointed(
    T gm_star, const std::vector<massive_body<T>>& planets, const particle_batch<T>& start, T dt,
    std::uint64_t total_steps, std::uint64_t chunk_steps, const std::filesystem::path& dir,
    Removal removal = Removal{}, Force force = Force{}, wisdom_holman_options options = {},
    const std::vector<double>& extra_fingerprint = {},
    std::size_t max_chunks = std::numeric_limits<std::size_t>::max()) {
  constexpr const char* where = "run_wisdom_holman_checkpointed";
  detail::require(chunk_steps >= 1, where, "chunk_steps", chunk_steps, "must be >= 1");
  std::vector<double> fp = {double(dt), double(chunk_steps), double(start.size()), double(gm_star)};
  for (const auto& p : planets) fp.push_back(double(p.gm));
  fp.insert(fp.end(), extra_fingerprint.begin(), extra_fingerprint.end());

  checkpointed_run<T> run;
  if (const auto c = read_checkpoint(dir)) {
    const auto& f = c->at("fingerprint");
    if (f.data != fp)
      throw invalid_input(std::string(where) + ": the checkpoint in '" + dir.string() +
                          "' belongs to a run with other settings (dt, chunk_steps, particles, masses or "
                          "the caller's fingerprint): remove it or use another directory");
    run.steps = std::uint64_t(c->at("steps").data.at(0));
    run.particles = batch_from_rows<T>(c->at("particles"));
    const auto& b = c->at("planets");
    for (std::size_t i = 0; i < b.shape.at(0); ++i) {
      const double* r = &b.data[i * 7];
      run.planets.push_back({T(r[0]), {{T(r[1]), T(r[2]), T(r[3])}, {T(r[4]), T(r[5]), T(r[6])}}});
    }
    const auto& rm = c->at("removals");
    for (std::size_t i = 0; i < rm.shape.at(0); ++i) {
      const double* r = &rm.data[i * 10];
      removal_record<T> rec;
      rec.id = std::int64_t(r[0]), rec.t = T(r[1]), rec.cause = removal_cause(int(r[2]));
      rec.body = std::int32_t(r[3]);
      rec.heliocentric = {{T(r[4]), T(r[5]), T(r[6])}, {T(r[7]), T(r[8]), T(r[9])}};
      run.removals.push_back(rec);
    }
  } else {
    run.particles = start;
    run.planets = planets;
  }
  while (run.steps < total_steps && run.chunks_run < max_chunks) {
    const std::uint64_t n = std::min(chunk_steps, total_steps - run.steps);
    wisdom_holman<T, Force, Removal> wh(gm_star, run.planets, run.particles, dt, removal, force, options);
    wh.step(n);
    const T t0 = T(run.steps) * dt;
    for (auto rec : wh.removals()) {
      rec.t += t0;
      run.removals.push_back(rec);
    }
    run.particles = wh.particles_heliocentric();
    const auto pl = wh.planets_heliocentric();
    for (std::size_t j = 0; j < pl.size(); ++j) run.planets[j].heliocentric = pl[j];
    run.steps += n;
    ++run.chunks_run;

    checkpoint c;
    c.arrays["fingerprint"] = {{fp.size()}, fp};
    c.arrays["steps"] = {{1}, {double(run.steps)}};
    c.arrays["particles"] = batch_rows(run.particles);
    auto& b = c.arrays["planets"];
    b.shape = {run.planets.size(), 7};
    for (const auto& q : run.planets)
      for (double v : {double(q.gm), double(q.heliocentric.r.x()), double(q.heliocentric.r.y()),
                       double(q.heliocentric.r.z()), double(q.heliocentric.v.x()), double(q.heliocentric.v.y()),
                       double(q.heliocentric.v.z())})
        b.data.push_back(v);
    auto& rm = c.arrays["removals"];
    rm.shape = {run.removals.size(), 10};
    for (const auto& r : run.removals)
      for (double v : {double(r.id), double(r.t), double(int(r.cause)), double(r.body),
                       double(r.heliocentric.r.x()), double(r.heliocentric.r.y()), double(r.heliocentric.r.z()),
                       double(r.heliocentric.v.x()), double(r.heliocentric.v.y()), double(r.heliocentric.v.z())})
        rm.data.push_back(v);
    write_checkpoint(dir, c);
  }
  return run;
}

KEELER_NAMESPACE_END
