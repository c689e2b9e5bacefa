// The run-time choice of instruction set (keeler/core/instruction_set.hpp):
// names, the rules for a level the CPU lacks, and what every level the CPU
// has must give: the same orbits to round-off, and bitwise the same states
// whatever the thread count.
#include <keeler/keeler.hpp>

#include "support/anchors_system.hpp"
#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>
#include <vector>

using keeler::instruction_set;
using keeler_test::anchors;

namespace {

constexpr instruction_set all_levels[] = {instruction_set::baseline, instruction_set::x86_64_v3,
                                          instruction_set::x86_64_v4};

// Restores the level a test found when it ends.
struct level_guard {
  instruction_set before = keeler::active_instruction_set();
  ~level_guard() { keeler::use_instruction_set(before); }
};

// 200 steps of the benchmark system's map, with removal, on `threads` threads.
keeler::particle_batch<> map_run(unsigned threads) {
  auto p = anchors::particles(300, 11);
  keeler::wisdom_holman wh(keeler::nbody_planets<>(anchors::gm_star(), {{anchors::gm_planet(), anchors::planet()}}),
                           {.dt = anchors::dt(), .threads = threads, .chunk_particles = 64}, keeler::no_force{},
                           keeler::hill_or_distance(1000.0));
  wh.integrate(p, 0.0, 200 * anchors::dt());
  return p;
}

}  // namespace

TEST_CASE("instruction-set names round-trip and an unknown one is refused, named", "[instruction_set]") {
  for (auto level : all_levels) CHECK(keeler::instruction_set_from_name(keeler::name(level)) == level);
  CHECK_THROWS_WITH(keeler::instruction_set_from_name("avx512"),
                    "instruction set \"avx512\" is not one of baseline, x86-64-v3, x86-64-v4");
}

TEST_CASE("the CPU has at least the level the build was compiled for", "[instruction_set]") {
  // A binary built for a level runs only where that level exists, so a CPU
  // reported below it would be a wrong detection.
  CHECK(int(keeler::supported_instruction_set()) >= int(keeler::compiled_instruction_set()));
  CHECK(int(keeler::effective_instruction_set()) >= int(keeler::compiled_instruction_set()));
}

TEST_CASE("a level the CPU lacks is refused, naming it and the CPU's widest", "[instruction_set]") {
  const level_guard guard;
  const auto cpu = keeler::supported_instruction_set();
  for (auto level : all_levels) {
    if (int(level) <= int(cpu)) {
      keeler::use_instruction_set(level);
      CHECK(keeler::active_instruction_set() == level);
    } else {
      CHECK_THROWS_WITH(keeler::use_instruction_set(level),
                        "use_instruction_set: instruction set " + std::string(keeler::name(level)) +
                            " is wider than this CPU's widest, " + std::string(keeler::name(cpu)));
    }
  }
}

TEST_CASE("KEELER_INSTRUCTION_SET chooses the level; a wrong value is refused", "[instruction_set]") {
  // detail::initial_instruction_set reads the variable on each call; the
  // library reads it once, at the first dispatch.
  ::setenv("KEELER_INSTRUCTION_SET", "baseline", 1);
  CHECK(keeler::detail::initial_instruction_set() == instruction_set::baseline);
  ::setenv("KEELER_INSTRUCTION_SET", "x86-64-v5", 1);
  CHECK_THROWS_WITH(keeler::detail::initial_instruction_set(),
                    "instruction set \"x86-64-v5\" is not one of baseline, x86-64-v3, x86-64-v4");
  ::setenv("KEELER_INSTRUCTION_SET", "", 1);
  CHECK(keeler::detail::initial_instruction_set() == keeler::supported_instruction_set());
  ::unsetenv("KEELER_INSTRUCTION_SET");
  CHECK(keeler::detail::initial_instruction_set() == keeler::supported_instruction_set());
}

TEST_CASE("every level the CPU has gives the same orbits to round-off, bitwise the same on any thread count",
          "[instruction_set]") {
  const level_guard guard;
  keeler::use_instruction_set(instruction_set::baseline);
  const auto reference = map_run(1);
  for (auto level : all_levels) {
    if (int(level) > int(keeler::supported_instruction_set())) continue;
    INFO("level " << keeler::name(level));
    keeler::use_instruction_set(level);
    const auto one = map_run(1), two = map_run(2), three = map_run(3);
    REQUIRE(one.size() == reference.size());  // the same particles removed
    REQUIRE(two.size() == one.size());
    REQUIRE(three.size() == one.size());
    double worst = 0;
    for (std::size_t i = 0; i < one.size(); ++i) {
      CHECK(one.id(i) == reference.id(i));
      CHECK(two.position(i) == one.position(i));  // bitwise
      CHECK(three.velocity(i) == one.velocity(i));
      worst = std::max(worst, keeler_test::rel_err(one.position(i), reference.position(i)));
    }
    // Fused and separate multiply-adds differ by an ulp a step; 200 steps of
    // a phase error growing as N^(3/2) (docs/wisdom_holman.md) stay far
    // below 1e-11.
    CHECK(worst < 1e-11);
  }
}
