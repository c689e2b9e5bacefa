#include <keeler/core/particle_batch.hpp>

#include <catch2/catch.hpp>

#include <cstdint>
#include <limits>
#include <vector>

TEST_CASE("particle_batch stores states by index and keeps ids", "[particle_batch]") {
  keeler::particle_batch<> b;
  for (int i = 0; i < 100; ++i) b.push_back(1000 + i, {1.0 * i, 2.0, 3.0}, {0.0, 0.5 * i, 0.0});
  REQUIRE(b.size() == 100);
  CHECK(b.id(42) == 1042);
  CHECK(b.position(42) == keeler::vec3<>(42.0, 2.0, 3.0));
  CHECK(b.velocity(42) == keeler::vec3<>(0.0, 21.0, 0.0));
  // SoA: each coordinate contiguous and 64-byte aligned for SIMD loads.
  CHECK(reinterpret_cast<std::uintptr_t>(b.x()) % 64 == 0);
  CHECK(reinterpret_cast<std::uintptr_t>(b.vz()) % 64 == 0);
  CHECK(b.x()[7] == 7.0);
  keeler::cartesian_state<> s{{9, 9, 9}, {8, 8, 8}};
  b.assign(3, s);
  CHECK(b.state(3).r == s.r);
  CHECK(b.state(3).v == s.v);
}

TEST_CASE("remove_if drops particles and keeps the order of the rest", "[particle_batch]") {
  keeler::particle_batch<> b;
  for (int i = 0; i < 10; ++i) b.push_back(i, {1.0 * i, 0, 0}, {0, 0, 0});
  const auto removed = b.remove_if([&](std::size_t i) { return b.id(i) % 3 == 0; });
  CHECK(removed == 4);
  REQUIRE(b.size() == 6);
  const std::int64_t expect[] = {1, 2, 4, 5, 7, 8};
  for (std::size_t i = 0; i < 6; ++i) {
    CHECK(b.id(i) == expect[i]);
    CHECK(b.x()[i] == double(expect[i]));
  }
}

TEST_CASE("remove_if agrees with one-by-one erasure for every pattern of removals", "[particle_batch]") {
  // Every removal pattern of 10 particles (all 1024: leading, trailing and
  // adjacent runs, none and all removed) against erasing the flagged
  // particles one at a time from plain vectors: every array moves with its
  // particle, and pred is asked about each index once, in order.
  constexpr int n = 10;
  for (unsigned mask = 0; mask < (1u << n); ++mask) {
    keeler::particle_batch<> b;
    for (int i = 0; i < n; ++i)
      b.push_back(100 + i, {1.0 * i, 2.0 * i, 3.0 * i}, {4.0 * i, 5.0 * i, 6.0 * i}, 0.01 * i);
    std::vector<int> kept;
    for (int i = 0; i < n; ++i)
      if (!(mask >> i & 1u)) kept.push_back(i);
    std::vector<std::size_t> asked;
    const auto removed = b.remove_if([&](std::size_t i) {
      asked.push_back(i);
      return (mask >> i & 1u) != 0;
    });
    REQUIRE(removed == std::size_t(n) - kept.size());
    REQUIRE(b.size() == kept.size());
    for (std::size_t k = 0; k < asked.size(); ++k) REQUIRE(asked[k] == k);
    REQUIRE(asked.size() == std::size_t(n));
    for (std::size_t k = 0; k < kept.size(); ++k) {
      const double i = kept[k];
      REQUIRE(b.id(k) == 100 + kept[k]);
      REQUIRE(b.position(k) == keeler::vec3<>(i, 2 * i, 3 * i));
      REQUIRE(b.velocity(k) == keeler::vec3<>(4 * i, 5 * i, 6 * i));
      REQUIRE(b.beta()[k] == 0.01 * i);
    }
  }
}

TEST_CASE("push_back rejects a non-finite state, naming the component", "[particle_batch]") {
  keeler::particle_batch<> b;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(b.push_back(1, {1, nan, 0}, {0, 0, 0}), "particle_batch::push_back: r.y = nan must be finite");
  CHECK(b.empty());
}

TEST_CASE("each particle's beta travels with it", "[particle_batch]") {
  keeler::particle_batch<> b;
  for (int i = 0; i < 10; ++i) b.push_back(i, {1.0 * i, 0, 0}, {0, 1, 0}, 0.05 * i);
  CHECK(b.beta()[3] == 0.15000000000000002);
  CHECK(b.any_beta());
  b.assign(3, keeler::cartesian_state<>{{7, 7, 7}, {1, 1, 1}});
  CHECK(b.beta()[3] == 0.05 * 3);  // a new state keeps the particle's beta
  b.remove_if([&](std::size_t i) { return b.id(i) % 2 == 0; });
  REQUIRE(b.size() == 5);
  for (std::size_t i = 0; i < b.size(); ++i) CHECK(b.beta()[i] == 0.05 * double(b.id(i)));
  keeler::particle_batch<> c;
  c.push_back(b, 2);
  CHECK(c.id(0) == b.id(2));
  CHECK(c.beta()[0] == b.beta()[2]);
  CHECK(c.position(0) == b.position(2));
  CHECK(reinterpret_cast<std::uintptr_t>(b.beta()) % 64 == 0);
  keeler::particle_batch<> d;
  d.push_back(1, {1, 0, 0}, {0, 1, 0});
  CHECK_FALSE(d.any_beta());
  CHECK_THROWS_WITH(
      d.push_back(2, {1, 0, 0}, {0, 1, 0}, -0.1),
      "particle_batch::push_back: beta = -0.10000000000000001 must be >= 0 (radiation pressure / gravity)");
  CHECK_THROWS_WITH(d.push_back(2, {1, 0, 0}, {0, 1, 0}, std::numeric_limits<double>::infinity()),
                    "particle_batch::push_back: beta = inf must be finite");
  CHECK(d.size() == 1);
}
