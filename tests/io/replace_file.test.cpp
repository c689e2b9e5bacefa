#include <keeler/io/replace_file.hpp>

#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace {
namespace fs = std::filesystem;
std::string contents(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

TEST_CASE("replace_file: a failed write leaves the old file and no temporary", "[io]") {
  const fs::path dir = keeler_test::fresh_temp_dir("replace_file");
  fs::create_directories(dir);
  const std::string path = (dir / "table.txt").string();
  keeler::replace_file(path, "table", [](std::ostream& out) { out << "old\n"; });
  CHECK(contents(path) == "old\n");
  keeler::replace_file(path, "table", [](std::ostream& out) { out << "new\n"; });
  CHECK(contents(path) == "new\n");
  // A writer whose stream fails (as on a full disk) half way through.
  CHECK_THROWS_WITH(keeler::replace_file(path, "table",
                                         [](std::ostream& out) {
                                           out << "partial";
                                           out.setstate(std::ios::badbit);
                                         }),
                    Catch::Contains("table '" + path + "': write failed") &&
                        Catch::Contains("the previous file, if any, is unchanged"));
  CHECK(contents(path) == "new\n");
  CHECK_FALSE(fs::exists(path + ".tmp"));
  // A directory that does not exist: the temporary cannot be opened.
  CHECK_THROWS_AS(keeler::replace_file((dir / "no" / "such.txt").string(), "table", [](std::ostream&) {}),
                  keeler::file_error);
}

TEST_CASE("make_writable_directory creates a directory and refuses a path through a file", "[io]") {
  const fs::path dir = keeler_test::fresh_temp_dir("writable_dir");
  keeler::make_writable_directory(dir / "a" / "b", "output");
  CHECK(fs::is_directory(dir / "a" / "b"));
  CHECK(fs::is_empty(dir / "a" / "b"));  // the probe file is removed
  std::ofstream(dir / "file") << "x";
  CHECK_THROWS_WITH(keeler::make_writable_directory(dir / "file" / "sub", "output"),
                    Catch::Contains("output '" + (dir / "file" / "sub").string() + "': cannot create the directory"));
  CHECK_THROWS_WITH(keeler::make_writable_directory(dir / "file", "output"),
                    Catch::Contains("cannot create the directory") || Catch::Contains("is not a directory"));
}
