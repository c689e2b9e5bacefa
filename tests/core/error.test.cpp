#include <keeler/core/error.hpp>

#include <catch2/catch.hpp>

#include <limits>
#include <string>

TEST_CASE("every keeler exception derives from keeler::error", "[error]") {
  CHECK_THROWS_AS(throw keeler::invalid_input("x"), keeler::error);
  CHECK_THROWS_AS(throw keeler::numerical_failure("x"), keeler::error);
  CHECK_THROWS_AS(throw keeler::file_error("x"), keeler::error);
  CHECK_THROWS_AS(throw keeler::invalid_input("x"), std::runtime_error);
}

TEST_CASE("require names the place, the value and the rule", "[error]") {
  try {
    keeler::detail::require(false, "f", "beta", -0.25, "must be >= 0");
    FAIL("require(false) did not throw");
  } catch (const keeler::invalid_input& e) {
    CHECK(std::string(e.what()) == "f: beta = -0.25 must be >= 0");
  }
  CHECK_NOTHROW(keeler::detail::require(true, "f", "beta", 1.0, "must be >= 0"));
  CHECK_THROWS_WITH(keeler::detail::require_finite("g", "dt", std::numeric_limits<double>::quiet_NaN()),
                    "g: dt = nan must be finite");
}

TEST_CASE("format_value keeps enough digits to reproduce a double", "[error]") {
  const double x = 0.1 + 0.2;  // 0.30000000000000004
  CHECK(std::stod(keeler::detail::format_value(x)) == x);
}
