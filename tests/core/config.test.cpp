#include <keeler/core/config.hpp>

#include <catch2/catch.hpp>

#include <string>
#include <type_traits>

namespace probe {
KEELER_NAMESPACE_BEGIN
struct marker {};
KEELER_NAMESPACE_END
}  // namespace probe

TEST_CASE("header version matches the CMake project version", "[config]") {
  // The header is hand-written; CMake passes project(VERSION) to this test.
  CHECK(keeler::version.major == KEELER_PROJECT_VERSION_MAJOR);
  CHECK(keeler::version.minor == KEELER_PROJECT_VERSION_MINOR);
  CHECK(keeler::version.patch == KEELER_PROJECT_VERSION_PATCH);
}

TEST_CASE("declarations live in the versioned inline namespace", "[config]") {
  // keeler::marker and keeler::v0_1::marker name the same type.
  STATIC_REQUIRE(std::is_same_v<probe::keeler::marker, probe::keeler::v0_1::marker>);
  STATIC_REQUIRE(std::is_same_v<keeler::version_info, keeler::v0_1::version_info>);
}

TEST_CASE("the inline namespace is named after the version", "[config]") {
  // 0.x: v<major>_<minor> (each minor release may change the interface); from 1.0 on: v<major>.
#define KEELER_STR2(x) #x
#define KEELER_STR(x) KEELER_STR2(x)
  const std::string name = KEELER_STR(KEELER_ABI_NAMESPACE);
  const std::string expected = KEELER_PROJECT_VERSION_MAJOR == 0 ? "v0_" + std::to_string(KEELER_PROJECT_VERSION_MINOR)
                                                                 : "v" + std::to_string(KEELER_PROJECT_VERSION_MAJOR);
  CHECK(name == expected);
#undef KEELER_STR
#undef KEELER_STR2
}
