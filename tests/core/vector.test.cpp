#include <keeler/core/vector.hpp>

#include <catch2/catch.hpp>

#include <cstring>
#include <new>

// Eigen leaves a default-constructed matrix uninitialized; keeler's
// cartesian_state promises a body at rest at the origin. Construct it over
// memory filled with NaN bit patterns so that a missing initializer fails
// here rather than by chance.
TEST_CASE("a default cartesian_state is at rest at the origin even over dirty memory", "[vector]") {
  alignas(keeler::cartesian_state<>) unsigned char buffer[sizeof(keeler::cartesian_state<>)];
  std::memset(buffer, 0xff, sizeof buffer);
  auto* s = ::new (buffer) keeler::cartesian_state<>;
  for (int k = 0; k < 3; ++k) {
    CHECK(s->r(k) == 0.0);
    CHECK(s->v(k) == 0.0);
  }
  s->~cartesian_state();
}
