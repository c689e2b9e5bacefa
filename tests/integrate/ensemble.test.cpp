#include <keeler/integrate/ensemble.hpp>

#include <keeler/forces/radiation.hpp>
#include <keeler/integrate/bulirsch_stoer.hpp>
#include <keeler/integrate/wisdom_holman.hpp>
#include <keeler/systems/fixed_orbits.hpp>

#include "support/anchors_system.hpp"
#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <filesystem>

namespace {
namespace fs = std::filesystem;
using keeler_test::anchors;
fs::path fresh(const std::string& name) { return keeler_test::fresh_temp_dir("ensemble_" + name); }

void check_same(const keeler::checkpointed_run<>& a, const keeler::checkpointed_run<>& b) {
  REQUIRE(a.particles.size() == b.particles.size());
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    CHECK(a.particles.id(i) == b.particles.id(i));
    CHECK(a.particles.position(i) == b.particles.position(i));
    CHECK(a.particles.velocity(i) == b.particles.velocity(i));
    CHECK(a.particles.beta()[i] == b.particles.beta()[i]);
  }
  REQUIRE(a.removals.size() == b.removals.size());
  for (std::size_t i = 0; i < a.removals.size(); ++i) {
    CHECK(a.removals[i].id == b.removals[i].id);
    CHECK(a.removals[i].t == b.removals[i].t);
    CHECK(a.removals[i].cause == b.removals[i].cause);
    CHECK(a.removals[i].heliocentric.r == b.removals[i].heliocentric.r);
  }
}
}  // namespace

TEST_CASE("a checkpointed Wisdom-Holman run resumed after interruptions is bitwise the same", "[ensemble]") {
  // ANCHORS system, a 10 M_J planet so that particles are removed early;
  // 5 chunks of 100 steps (the last one short: 460 steps in all). The map
  // carries the planet, so the checkpoint must carry it too.
  const auto start = anchors::particles(200, 4);
  const keeler::nbody_planets<> planet(anchors::gm_star(), {{10 * anchors::gm_planet(), anchors::planet()}});
  const double dt = 15000 * keeler::constants::day;
  auto make = [&] {
    return keeler::wisdom_holman(planet, {.dt = dt, .threads = 2}, keeler::no_force{},
                                 keeler::hill_or_distance(1000.0));
  };
  auto run = [&](const fs::path& dir, std::size_t max_chunks, double tag = 42.0) {
    auto wh = make();  // a fresh integrator per call, as after a restart
    return keeler::run_checkpointed(wh, start, 0.0, 460 * dt,
                                    {.dir = dir, .chunk = 100 * dt, .fingerprint = {tag}, .max_chunks = max_chunks});
  };
  const auto whole = run(fresh("whole"), std::size_t(-1));
  CHECK(whole.chunks_run == 5);
  CHECK(whole.finished);
  CHECK(whole.t == 460 * dt);
  REQUIRE(!whole.removals.empty());
  const auto dir = fresh("parts");
  CHECK(run(dir, 2).chunks_run == 2);
  CHECK(run(dir, 1).t == Approx(300 * dt).epsilon(1e-15));
  const auto rest = run(dir, std::size_t(-1));
  CHECK(rest.chunks_run == 2);
  check_same(rest, whole);
  // Removal times are absolute: some fall in later chunks.
  CHECK(whole.removals.back().t > 100 * dt);
  // Finished: nothing more is computed.
  const auto again = run(dir, std::size_t(-1));
  CHECK(again.chunks_run == 0);
  CHECK(again.particles.size() == whole.particles.size());
  // The checkpoint records the instruction set the run used.
  auto c = *keeler::read_checkpoint(dir);
  const double level = double(int(keeler::effective_instruction_set()));
  CHECK(c.at("instruction_set").data == std::vector<double>{level});
  // Another fingerprint (here the caller's part) is refused, as is a chunk <= 0.
  CHECK_THROWS_AS(run(dir, std::size_t(-1), 43.0), keeler::invalid_input);
  auto wh = make();
  CHECK_THROWS_WITH(keeler::run_checkpointed(wh, start, 0.0, 460 * dt, {.dir = dir, .chunk = 0.0}),
                    "run_checkpointed: plan.chunk = 0 must be > 0 (yr)");
}

TEST_CASE("progress is reported after each committed chunk, counting chunks read back", "[ensemble]") {
  const auto start = anchors::particles(100, 5);
  const keeler::nbody_planets<> planet(anchors::gm_star(), {{10 * anchors::gm_planet(), anchors::planet()}});
  const double dt = 15000 * keeler::constants::day;
  std::vector<keeler::chunk_report<>> seen;
  const auto dir = fresh("progress");
  auto run = [&](std::size_t max_chunks) {
    keeler::wisdom_holman wh(planet, {.dt = dt}, keeler::no_force{}, keeler::hill_or_distance(1000.0));
    return keeler::run_checkpointed(
        wh, start, 0.0, 460 * dt,
        {.dir = dir, .chunk = 100 * dt, .max_chunks = max_chunks, .on_chunk = [&](const keeler::chunk_report<>& r) {
           // Called once the chunk is on the disk: a reader finds it.
           CHECK(keeler::read_checkpoint(dir)->at("chunks").data.at(0) == double(r.chunks_done));
           seen.push_back(r);
         }});
  };
  run(2);
  const auto rest = run(std::size_t(-1));  // resumed: chunks 3 to 5
  REQUIRE(seen.size() == 5);
  for (std::size_t k = 0; k < 5; ++k) {
    CHECK(seen[k].chunks_done == k + 1);
    CHECK(seen[k].chunks_total == 5);
    CHECK(seen[k].t == Approx(std::min(460.0, 100.0 * double(k + 1)) * dt).epsilon(1e-15));
    // Wall time grows within a call (chunks 1-2, then 3-5 of the resumed call).
    if (k != 0 && k != 2) CHECK(seen[k].seconds >= seen[k - 1].seconds);
    if (k > 0) CHECK(seen[k].particles <= seen[k - 1].particles);
  }
  CHECK(seen.back().particles == rest.particles.size());
  // The estimate: this call's mean time per chunk times the chunks left.
  CHECK(seen[1].seconds_left == Approx(seen[1].seconds / 2 * 3));
  CHECK(seen.back().seconds_left == 0);
}

TEST_CASE("the same driver runs Bulirsch-Stoer, and an observer sees each chunk's times once", "[ensemble]") {
  // Grains of two beta over 3000 yr in chunks of 1000 yr, interrupted after
  // the first chunk: bitwise the uninterrupted run. The observer, every 500
  // yr, sees 0, 500, ..., 3000 once each (the chunk ends are not repeated).
  keeler::particle_batch<> start;
  const auto p = anchors::particles(20, 6);
  for (std::size_t i = 0; i < p.size(); ++i) start.push_back(p.id(i), p.state(i), i % 2 ? 0.1 : 0.3);
  const keeler::fixed_orbit_planets<> sys(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}});
  auto make = [&] {
    return keeler::bulirsch_stoer(sys, {.eps_rel = 1e-10}, keeler::radiation_force<>{}, keeler::hill_or_distance(1e4));
  };
  std::vector<double> seen;
  auto obs = keeler::observe_every(500.0, [&](double t, const keeler::particle_batch<>&) { seen.push_back(t); });
  auto bs1 = make();
  const auto whole =
      keeler::run_checkpointed(bs1, start, 0.0, 3000.0, {.dir = fresh("bs_whole"), .chunk = 1000.0}, obs);
  CHECK(seen == std::vector<double>{0, 500, 1000, 1500, 2000, 2500, 3000});
  const auto dir = fresh("bs_parts");
  auto bs2 = make();
  keeler::run_checkpointed(bs2, start, 0.0, 3000.0, {.dir = dir, .chunk = 1000.0, .max_chunks = 1});
  auto bs3 = make();
  const auto rest = keeler::run_checkpointed(bs3, start, 0.0, 3000.0, {.dir = dir, .chunk = 1000.0});
  CHECK(rest.chunks_run == 2);
  check_same(rest, whole);
}

TEST_CASE("Bulirsch-Stoer on integrated planets runs checkpointed and resumes bitwise", "[ensemble]") {
  // nbody_planets under Bulirsch-Stoer: the integrator tabulates the planets
  // from their initial state and does not carry them (carries_planets is
  // false), so a resumed run rebuilds its table from the same system. Two
  // planets that perturb each other, grains of two beta, 3 chunks of 400 yr;
  // killed after the first chunk and resumed by a fresh integrator.
  using bs_nbody =
      keeler::bulirsch_stoer<keeler::nbody_planets<>, keeler::radiation_force<>, keeler::hill_or_distance_removal<>>;
  using wh_nbody = keeler::wisdom_holman<keeler::nbody_planets<>>;
  STATIC_REQUIRE(keeler::integrator<bs_nbody>);
  STATIC_REQUIRE(keeler::integrator<wh_nbody>);
  STATIC_REQUIRE(!bs_nbody::carries_planets);
  STATIC_REQUIRE(wh_nbody::carries_planets);
  STATIC_REQUIRE(!keeler::wisdom_holman<keeler::fixed_orbit_planets<>>::carries_planets);

  keeler::particle_batch<> start;
  const auto p = anchors::particles(24, 7);
  for (std::size_t i = 0; i < p.size(); ++i) start.push_back(p.id(i), p.state(i), i % 2 ? 0.05 : 0.2);
  const auto outer = keeler::state_from_elements(keeler::orbital_elements<>{170.0, 0.05, 0.01, 0.3, 1.0, 2.0},
                                                 anchors::gm_star() + anchors::gm_planet());
  const keeler::nbody_planets<> planets(anchors::gm_star(),
                                        {{3 * anchors::gm_planet(), anchors::planet()}, {anchors::gm_planet(), outer}});
  auto make = [&] {
    return bs_nbody(planets, {.eps_rel = 1e-10, .threads = 2}, keeler::radiation_force<>{},
                    keeler::hill_or_distance(1e4));
  };
  auto bs1 = make();
  const auto whole = keeler::run_checkpointed(bs1, start, 0.0, 1200.0, {.dir = fresh("bsn_whole"), .chunk = 400.0});
  CHECK(whole.chunks_run == 3);
  const auto dir = fresh("bsn_parts");
  auto bs2 = make();
  CHECK(keeler::run_checkpointed(bs2, start, 0.0, 1200.0, {.dir = dir, .chunk = 400.0, .max_chunks = 1}).chunks_run ==
        1);
  auto bs3 = make();
  const auto rest = keeler::run_checkpointed(bs3, start, 0.0, 1200.0, {.dir = dir, .chunk = 400.0});
  CHECK(rest.chunks_run == 2);
  CHECK(rest.finished);
  check_same(rest, whole);
  // The grains moved (the run did something to compare).
  CHECK(whole.particles.position(0) != start.position(0));
  // The integrators' kinds differ in the fingerprint: a Wisdom-Holman run
  // cannot continue this checkpoint.
  wh_nbody wh(planets, {.dt = 1.0});
  keeler::particle_batch<> bound;
  for (std::size_t i = 0; i < p.size(); ++i) bound.push_back(p.id(i), p.state(i));
  CHECK_THROWS_AS(keeler::run_checkpointed(wh, bound, 0.0, 1200.0, {.dir = dir, .chunk = 400.0}),
                  keeler::invalid_input);
}

TEST_CASE("a checkpoint written on another instruction set is refused, naming both", "[ensemble]") {
  // Another level fuses multiply-adds differently: the resumed run would not
  // be bitwise the one it continues. The stored level is edited here, as if
  // another machine (or KEELER_INSTRUCTION_SET) had written it.
  const auto start = anchors::particles(50, 6);
  const keeler::nbody_planets<> planet(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}});
  const double dt = 15000 * keeler::constants::day;
  const auto dir = fresh("instruction_set");
  auto run = [&] {
    keeler::wisdom_holman wh(planet, {.dt = dt});
    return keeler::run_checkpointed(wh, start, 0.0, 40 * dt, {.dir = dir, .chunk = 10 * dt, .max_chunks = 1});
  };
  run();
  auto c = *keeler::read_checkpoint(dir);
  const int now = int(keeler::effective_instruction_set());
  const auto other = keeler::instruction_set((now + 1) % 3);
  c.arrays["instruction_set"].data = {double(int(other))};
  keeler::write_checkpoint(dir, c);
  const std::string other_name(keeler::name(other)), now_name(keeler::name(keeler::instruction_set(now)));
  CHECK_THROWS_WITH(run(), Catch::Contains("written by a run on " + other_name) &&
                               Catch::Contains("this one runs on " + now_name) &&
                               Catch::Contains("KEELER_INSTRUCTION_SET"));
  // A checkpoint from before levels were recorded is taken as it is.
  c.arrays.erase("instruction_set");
  keeler::write_checkpoint(dir, c);
  CHECK(run().chunks_run == 1);
}
