#include <keeler/integrate/ensemble.hpp>

#include "support/anchors_system.hpp"
#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <filesystem>

namespace {
namespace fs = std::filesystem;
using keeler_test::anchors;
fs::path fresh(const std::string& name) { return keeler_test::fresh_temp_dir("ensemble_" + name); }
}  // namespace

TEST_CASE("a checkpointed Wisdom-Holman run resumed after interruptions is bitwise the same", "[ensemble]") {
  // ANCHORS system, a 10 M_J planet so that particles are removed early;
  // 5 chunks of 100 steps (the last one short: 460 steps in all).
  const auto start = anchors::particles(200, 4);
  const std::vector<keeler::massive_body<>> planet = {{10 * anchors::gm_planet(), anchors::planet()}};
  const double dt = 15000 * keeler::constants::day;
  keeler::wisdom_holman_options o;
  o.threads = 2;
  auto run = [&](const fs::path& dir, std::size_t max_chunks) {
    return keeler::run_wisdom_holman_checkpointed(anchors::gm_star(), planet, start, dt, 460, 100, dir,
                                                  keeler::wh_default_removal(1000.0), keeler::point_mass_gravity{},
                                                  o, {42.0}, max_chunks);
  };
  const auto whole = run(fresh("whole"), std::size_t(-1));
  CHECK(whole.chunks_run == 5);
  CHECK(whole.steps == 460);
  REQUIRE(!whole.removals.empty());
  const auto dir = fresh("parts");
  CHECK(run(dir, 2).chunks_run == 2);
  CHECK(run(dir, 1).steps == 300);
  const auto rest = run(dir, std::size_t(-1));
  CHECK(rest.chunks_run == 2);
  REQUIRE(rest.particles.size() == whole.particles.size());
  for (std::size_t i = 0; i < whole.particles.size(); ++i) {
    CHECK(rest.particles.id(i) == whole.particles.id(i));
    CHECK(rest.particles.position(i) == whole.particles.position(i));
    CHECK(rest.particles.velocity(i) == whole.particles.velocity(i));
  }
  CHECK(rest.planets.at(0).heliocentric.r == whole.planets.at(0).heliocentric.r);
  REQUIRE(rest.removals.size() == whole.removals.size());
  for (std::size_t i = 0; i < whole.removals.size(); ++i) {
    CHECK(rest.removals[i].id == whole.removals[i].id);
    CHECK(rest.removals[i].t == whole.removals[i].t);
    CHECK(rest.removals[i].cause == whole.removals[i].cause);
    CHECK(rest.removals[i].heliocentric.r == whole.removals[i].heliocentric.r);
  }
  // Removal times count from the run's start: some fall in later chunks.
  CHECK(whole.removals.back().t > 100 * dt);
  // Finished: nothing more is computed.
  const auto again = run(dir, std::size_t(-1));
  CHECK(again.chunks_run == 0);
  CHECK(again.particles.size() == whole.particles.size());
  // Another fingerprint (here the caller's part) is refused.
  CHECK_THROWS_AS(keeler::run_wisdom_holman_checkpointed(anchors::gm_star(), planet, start, dt, 460, 100, dir,
                                                         keeler::wh_default_removal(1000.0),
                                                         keeler::point_mass_gravity{}, o, {43.0}),
                  keeler::invalid_input);
  CHECK_THROWS_AS(keeler::run_wisdom_holman_checkpointed(anchors::gm_star(), planet, start, dt, 460, 0, dir,
                                                         keeler::wh_default_removal(1000.0)),
                  keeler::invalid_input);
}
