// Helpers shared by the tests: tolerances stated as multiples of the machine
// epsilon of the scalar type under test, and relative errors of vectors.
#pragma once

#include <keeler/core/random.hpp>
#include <keeler/core/vector.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>

namespace keeler_test {

/// std::uniform_real_distribution's interface over keeler::uniform: the same
/// draws for every compiler and standard library (docs/conventions.md).
struct uniform_real {
  double a, b;
  uniform_real(double lo, double hi) : a(lo), b(hi) {}
  template <class URBG>
  double operator()(URBG& g) const {
    return keeler::uniform(g, a, b);
  }
};

/// Machine epsilon of T.
template <class T>
constexpr T eps = std::numeric_limits<T>::epsilon();

/// |a - b| / max(|b|, tiny).
template <class T>
T rel_err(T a, T b) {
  using std::abs;
  return abs(a - b) / std::max(abs(b), std::numeric_limits<T>::min());
}

/// An empty directory keeler_<name> under the system's temporary directory.
inline std::filesystem::path fresh_temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("keeler_" + name);
  std::filesystem::remove_all(d);
  return d;
}

/// |a - b| / |b| for 3-vectors.
template <class T>
T rel_err(const keeler::vec3<T>& a, const keeler::vec3<T>& b) {
  return (a - b).norm() / b.norm();
}

/// Absolute difference of two angles, folded into [0, pi].
template <class T>
T angle_diff(T a, T b) {
  using std::abs, std::remainder;
  return abs(remainder(a - b, T(2) * T(3.14159265358979323846264338327950288L)));
}

/// Distance in units in the last place between two doubles of equal sign.
inline std::int64_t ulp_distance(double a, double b) {
  std::int64_t ia, ib;
  std::memcpy(&ia, &a, sizeof a);
  std::memcpy(&ib, &b, sizeof b);
  if (ia < 0) ia = std::numeric_limits<std::int64_t>::min() - ia;
  if (ib < 0) ib = std::numeric_limits<std::int64_t>::min() - ib;
  return ia > ib ? ia - ib : ib - ia;
}

}  // namespace keeler_test
