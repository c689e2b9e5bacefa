#include <keeler/io/checkpoint.hpp>

#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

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
    for (std::size_t i = 0; i < a.data.size(); ++i) CHECK(std::signbit(c->at(name).data[i]) == std::signbit(a.data[i]));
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
                    "write_checkpoint: array name = ../x must be 1-128 letters, digits, '_' or '-'");
}

TEST_CASE("CRC-32 of the check string", "[checkpoint]") {
  // The standard check value of CRC-32/IEEE (e.g. the catalogue of
  // parametrised CRC algorithms, "CRC-32/ISO-HDLC"): 0xCBF43926.
  CHECK(keeler::detail::crc32("123456789", 9) == 0xCBF43926u);
  CHECK(keeler::detail::crc32("", 0) == 0u);
  CHECK(keeler::detail::crc32("56789", 5, keeler::detail::crc32("1234", 4)) == 0xCBF43926u);  // continued
}

TEST_CASE("a damaged checkpoint is refused: every byte flipped, truncations, another version", "[checkpoint]") {
  // A small checkpoint: two arrays. Every byte of every file (the .npy
  // files, the manifest, `current`) flipped in turn must make the read fail
  // with a file_error: the CRC-32 of each array file catches a flipped data
  // byte, the strict parsers the rest.
  const auto dir = fresh("flip");
  keeler::write_checkpoint(dir, sample(1));
  const auto gen = dir / "gen1";
  std::vector<fs::path> files{dir / "current", gen / "manifest", gen / "state.npy", gen / "steps.npy"};
  int tried = 0;
  for (const auto& f : files) {
    std::string bytes;
    {
      std::ifstream in(f, std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    REQUIRE(!bytes.empty());
    for (std::size_t k = 0; k < bytes.size(); ++k) {
      std::string b = bytes;
      b[k] = char(b[k] ^ 0x5a);
      { std::ofstream(f, std::ios::binary | std::ios::trunc) << b; }
      INFO(f.filename().string() << " byte " << k);
      CHECK_THROWS_AS(keeler::read_checkpoint(dir), keeler::file_error);
      ++tried;
    }
    // Every truncation of the file too.
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      {
        std::ofstream(f, std::ios::binary | std::ios::trunc) << bytes.substr(0, n);
      }
      INFO(f.filename().string() << " truncated to " << n);
      CHECK_THROWS_AS(keeler::read_checkpoint(dir), keeler::file_error);
      ++tried;
    }
    { std::ofstream(f, std::ios::binary | std::ios::trunc) << bytes; }
  }
  REQUIRE(keeler::read_checkpoint(dir)->at("steps").data.at(0) == 1.0);  // restored intact
  INFO("damaged checkpoints tried: " << tried);
  // Another format version, a generation without its manifest, a manifest
  // naming a missing file: each refused with what is wrong.
  std::string manifest;
  {
    std::ifstream in(gen / "manifest", std::ios::binary);
    manifest.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto with_manifest = [&](const std::string& m) {
    std::ofstream(gen / "manifest", std::ios::binary | std::ios::trunc) << m;
  };
  with_manifest("keeler checkpoint 2" + manifest.substr(manifest.find('\n')));
  CHECK_THROWS_WITH(keeler::read_checkpoint(dir), Catch::Contains("format version '2', this keeler reads 1"));
  with_manifest(manifest.substr(0, manifest.rfind("end ")) + "ghost 10 0000abcd\nend 3\n");
  CHECK_THROWS_WITH(keeler::read_checkpoint(dir), Catch::Contains("'ghost.npy' listed in the manifest is missing"));
  with_manifest(manifest + "extra 1 00000000\n");
  CHECK_THROWS_WITH(keeler::read_checkpoint(dir), Catch::Contains("lines after its end line"));
  fs::remove(gen / "manifest");
  CHECK_THROWS_WITH(keeler::read_checkpoint(dir), Catch::Contains("has no manifest"));
  with_manifest(manifest);
  { std::ofstream(dir / "current") << "7\n"; }
  CHECK_THROWS_WITH(keeler::read_checkpoint(dir), Catch::Contains("names generation 7, which is missing"));
  { std::ofstream(dir / "current") << "1\n"; }
  CHECK(keeler::read_checkpoint(dir).has_value());
}
