#include <keeler/io/csv.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <cmath>
#include <fstream>
#include <string>

TEST_CASE("CSV round trip with a header row", "[csv]") {
  const auto path = (std::filesystem::temp_directory_path() / "keeler_test.csv").string();
  keeler::csv_table t{{"a_au", "tau"}, {{100.25, 100.75, 101.25}, {0.1, 1.0 / 3.0, 2e-17}}};
  keeler::write_csv(path, t);
  const auto back = keeler::read_csv(path);
  CHECK(back.names == t.names);
  CHECK(back.column("tau") == t.columns[1]);  // 17 digits: bitwise round trip
  CHECK(back.column("a_au") == t.columns[0]);
  CHECK_THROWS_WITH(back.column("nope"), "csv_table::column: no column named 'nope'");
}

TEST_CASE("malformed CSV raises file_error naming the line", "[csv]") {
  const auto path = (std::filesystem::temp_directory_path() / "keeler_bad.csv").string();
  { std::ofstream(path) << "x,y\n1,2\n3\n"; }
  CHECK_THROWS_WITH(keeler::read_csv(path), Catch::Contains("line 3: has 1 fields, the header has 2"));
  { std::ofstream(path) << "x,y\n1,two\n"; }
  CHECK_THROWS_WITH(keeler::read_csv(path), Catch::Contains("line 2: column 'y': 'two' is not a number"));
  { std::ofstream(path) << ""; }
  CHECK_THROWS_WITH(keeler::read_csv(path), Catch::Contains("no header row"));
}

TEST_CASE("hostile CSV is refused naming the line; a header alone is a table of no rows", "[csv]") {
  int tried = 0;
  auto refused = [&](const std::string& text, const std::string& why) {
    INFO("case: " << why);
    CHECK_THROWS_WITH(keeler::read_csv_text(text, "t.csv"), Catch::Contains(why));
    ++tried;
  };
  refused("", "no header row");
  refused("\n1,2\n", "no header row");
  refused("a,,b\n1,2,3\n", "an empty column name");
  refused("a,b,a\n1,2,3\n", "column name 'a' appears twice");
  refused("a,b\n1,2\n3,4,5\n", "line 3: has 3 fields, the header has 2");
  refused("a,b\n1\n", "line 2: has 1 fields");
  refused("a,b\n1,\n", "line 2: column 'b': '' is not a number");
  refused("a,b\n1,2x\n", "'2x' is not a number");
  refused("a,b\n1,0x10\n", "'0x10' is not a number");
  refused("a,b\n1,1e999\n", "'1e999' is not a number");  // out of range for double
  refused(std::string("a,b\n1,\0\n", 8), "column 'b': '?' is not a number");
  refused("a\n" + std::string(40000, '7') + "x\n", "' is not a number");
  refused("a\n" + std::string((std::size_t(16) << 20) + 1, '1') + "\n", "longer than 16 MiB");
  // Every truncation of a valid table: refused or a valid prefix of it.
  const std::string good = "a_au,tau\n100.25,0.1\n100.75,0.33333333333333331\n";
  int prefixes = 0;
  for (std::size_t n = 0; n <= good.size(); ++n, ++tried) {
    try {
      const auto t = keeler::read_csv_text(good.substr(0, n));
      CHECK(t.rows() <= 2);
      ++prefixes;
    } catch (const keeler::file_error&) {
    }
  }
  // What is accepted: a header alone (no rows), CRLF endings, spaces
  // around numbers, NaN and infinities as write_csv writes them.
  const auto empty = keeler::read_csv_text("x,y\n");
  CHECK(empty.names == std::vector<std::string>{"x", "y"});
  CHECK(empty.rows() == 0);
  const auto crlf = keeler::read_csv_text("x,y\r\n 1 , 2\r\nnan,inf\r\n");
  REQUIRE(crlf.rows() == 2);
  CHECK(crlf.column("y")[0] == 2.0);
  CHECK(std::isnan(crlf.column("x")[1]));
  CHECK(std::isinf(crlf.column("y")[1]));
  INFO("hostile CSV inputs tried: " << tried << " (truncations read as valid prefixes: " << prefixes << ")");
}
