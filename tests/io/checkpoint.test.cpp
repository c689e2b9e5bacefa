#include <keeler/io/checkpoint.hpp>

#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

namespace {
namespace fs = std::filesystem;
fs::path fresh(const std::string& name) { return keeler_test::fresh_temp_dir("checkpoint_" + name); }
keeler::checkpoint sample(double scale) {
  keeler::checkpoint c;
  c.arrays["state"] = {{2, 3}, {scale * 0.1, -1e-300, 3.0, std::nextafter(1.0, 2.0), 1e300, -0.0}};
  c.arrays["steps"] = {{1}, {scale}};
  return c;
}
}  // namespace

TEST_CASE("checkpoints round-trip bit for bit, the newest generation wins", "[checkpoint]") {
  const auto dir = fresh("roundtrip");
  CHECK_FALSE(keeler::read_checkpoint(dir).has_value());
  keeler::write_checkpoint(dir, sample(1));
  keeler::write_checkpoint(dir, sample(2));
  const auto c = keeler::read_checkpoint(dir);
  REQUIRE(c.has_value());
  const auto want = sample(2);
  for (const auto& [name, a] : want.arrays) {
    CHECK(c->at(name).shape == a.shape);
    REQUIRE(c->at(name).data.size() == a.data.size());
    for (std::size_t i = 0; i < a.data.size(); ++i)
      CHECK(std::signbit(c->at(name).data[i]) == std::signbit(a.data[i]));
    CHECK(c->at(name).data == a.data);
  }
  // The older generation is gone; only gen2 and `current` remain.
  CHECK(fs::is_directory(dir / "gen2"));
  CHECK_FALSE(fs::exists(dir / "gen1"));
  CHECK_THROWS_AS(c->at("nothing"), keeler::file_error);
}

TEST_CASE("a checkpoint interrupted while writing leaves the previous one readable", "[checkpoint]") {
  const auto dir = fresh("crash");
  keeler::write_checkpoint(dir, sample(1));
  // A crash in the middle of writing generation 2: its directory exists,
  // half full, and `current` still names generation 1.
  fs::create_directories(dir / "gen2");
  std::ofstream(dir / "gen2" / "state.npy") << "garbage";
  const auto c = keeler::read_checkpoint(dir);
  REQUIRE(c.has_value());
  CHECK(c->at("steps").data.at(0) == 1.0);
  // The next write replaces the half-written generation.
  keeler::write_checkpoint(dir, sample(3));
  CHECK(keeler::read_checkpoint(dir)->at("steps").data.at(0) == 3.0);
  // Bad names are refused, naming the rule.
  keeler::checkpoint bad;
  bad.arrays["../x"] = {{1}, {1.0}};
  CHECK_THROWS_WITH(keeler::write_checkpoint(dir, bad),
                    "write_checkpoint: array name = ../x must be letters, digits, '_' or '-'");
}
