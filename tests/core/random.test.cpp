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
}

// Only meaningful with libstdc++ (elsewhere the draws are keeler::uniform's own).
#if defined(__GLIBCXX__) && defined(__FMA__)
TEST_CASE("keeler::uniform equals libstdc++'s uniform_real_distribution for mt19937_64", "[random]") {
  // So that seeds used before keeler::uniform give the same numbers under
  // GCC (docs/conventions.md).
  std::mt19937_64 a(2009), b(2009);
  std::uniform_real_distribution<double> d(120.0, 140.0);
  int same = 0;
  for (int i = 0; i < 100000; ++i) same += d(a) == keeler::uniform(b, 120.0, 140.0);
  CHECK(same == 100000);
}
#endif
