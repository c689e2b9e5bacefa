#include <keeler/core/random.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace {
// An engine that returns given 64-bit values.
struct fixed_bits {
  using result_type = std::uint64_t;
  std::uint64_t value;
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<std::uint64_t>::max(); }
  result_type operator()() { return value; }
};
}  // namespace

TEST_CASE("keeler::uniform: the documented formula", "[random]") {
  // u = double(g()) / 2^64, below 1, x = fma(b - a, u, a).
  fixed_bits zero{0}, half{std::uint64_t(1) << 63}, top{std::numeric_limits<std::uint64_t>::max()};
  CHECK(keeler::uniform(zero, 120.0, 140.0) == 120.0);
  CHECK(keeler::uniform(half, 120.0, 140.0) == 130.0);
  // 2^64 - 1 rounds to 2^64: u would be 1; the formula takes the double below.
  const double x = keeler::uniform(top, 0.0, 1.0);
  CHECK(x < 1.0);
  CHECK(x == std::nextafter(1.0, 0.0));
  CHECK(keeler::uniform(top, 120.0, 140.0) < 140.0);
  // mt19937_64 is fixed by the standard: its 10000th output from the
  // default seed is 9981545732273789042 ([rand.predef]).
  std::mt19937_64 g;
  for (int i = 1; i < 10000; ++i) g();
  CHECK(g() == 9981545732273789042ull);
}

TEST_CASE("keeler::uniform equals libstdc++'s uniform_real_distribution for mt19937_64", "[random]") {
  // So that seeds used before keeler::uniform give the same numbers under
  // GCC (docs/conventions.md). Only meaningful with libstdc++.
#if defined(__GLIBCXX__) && defined(__FMA__)
  std::mt19937_64 a(2009), b(2009);
  std::uniform_real_distribution<double> d(120.0, 140.0);
  int same = 0;
  for (int i = 0; i < 100000; ++i) same += d(a) == keeler::uniform(b, 120.0, 140.0);
  CHECK(same == 100000);
#else
  SUCCEED("not libstdc++ with FMA: the draws are keeler::uniform's own");
#endif
}
