// keeler/disk/eccentric_grid.hpp — the eccentric grid of Chiang et al.
// (2009), Step 3: nested confocal ellipses with the star at their common
// focus, common eccentricity e_grid and periapsis longitude varpi_grid,
// semimajor axes a_min, a_min + da, ..., a_max.
//
// The grid ellipse through a point (x, y) at distance r and polar angle
// theta has r = a (1 - e^2) / (1 + e cos(theta - varpi)), so
//   a(x, y) = (r + e (x cos varpi + y sin varpi)) / (1 - e^2)
// (no trigonometric function of theta needed). Bin i holds
// a_min + i da <= a < a_min + (i + 1) da; its area, between two confocal
// ellipses of the same e, is pi sqrt(1 - e^2) (a_{i+1}^2 - a_i^2).
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>

#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// Nested confocal ellipses; see the header comment. Angles in radians.
template <class T = double>
class eccentric_grid {
 public:
  eccentric_grid(T e_grid, T varpi_grid, T a_min, T a_max, T da)
      : e_(e_grid), varpi_(varpi_grid), a_min_(a_min), da_(da) {
    constexpr const char* where = "eccentric_grid";
    detail::require_finite(where, "e_grid", e_grid);
    detail::require(e_grid >= T(0) && e_grid < T(1), where, "e_grid", e_grid, "must satisfy 0 <= e_grid < 1");
    detail::require_finite(where, "varpi_grid", varpi_grid);
    detail::require(a_min >= T(0), where, "a_min", a_min, "must be >= 0");
    detail::require(da > T(0), where, "da", da, "must be > 0");
    detail::require(a_max > a_min, where, "a_max", a_max, "must exceed a_min");
    const T nb = std::round((a_max - a_min) / da);
    detail::require(std::abs(nb * da - (a_max - a_min)) <= T(1e-9) * a_max, where, "a_max", a_max,
                    "must be a_min plus a whole number of steps da");
    bins_ = std::size_t(nb);
    cos_varpi_ = std::cos(varpi_grid);
    sin_varpi_ = std::sin(varpi_grid);
    inv_one_minus_e2_ = T(1) / ((T(1) - e_) * (T(1) + e_));
  }

  std::size_t size() const noexcept { return bins_; }
  T eccentricity() const noexcept { return e_; }
  T varpi() const noexcept { return varpi_; }
  T da() const noexcept { return da_; }
  /// Semimajor axis of ellipse i (i = 0..size()); bin i lies between i and i+1.
  T edge(std::size_t i) const noexcept { return a_min_ + T(i) * da_; }
  /// Middle of bin i.
  T centre(std::size_t i) const noexcept { return a_min_ + (T(i) + T(0.5)) * da_; }

  /// Semimajor axis of the grid ellipse through (x, y).
  T semimajor_axis(T x, T y) const noexcept {
    const T r = std::sqrt(x * x + y * y);
    return (r + e_ * (x * cos_varpi_ + y * sin_varpi_)) * inv_one_minus_e2_;
  }

  /// Bin of the point (x, y), or -1 outside the grid.
  long bin(T x, T y) const noexcept { return bin_of(semimajor_axis(x, y)); }
  long bin_of(T a) const noexcept {
    const T u = (a - a_min_) / da_;
    return (u >= T(0) && u < T(bins_)) ? long(u) : -1;
  }

  /// Area of bin i, pi sqrt(1 - e^2) (a_{i+1}^2 - a_i^2).
  T area(std::size_t i) const noexcept {
    const T a0 = edge(i), a1 = edge(i + 1);
    return std::numbers::pi_v<T> * std::sqrt((T(1) - e_) * (T(1) + e_)) * (a1 - a0) * (a1 + a0);
  }

  // For kernels: the constants of semimajor_axis().
  T cos_varpi() const noexcept { return cos_varpi_; }
  T sin_varpi() const noexcept { return sin_varpi_; }
  T inv_one_minus_e2() const noexcept { return inv_one_minus_e2_; }
  T a_min() const noexcept { return a_min_; }

 private:
  T e_, varpi_, a_min_, da_;
  std::size_t bins_ = 0;
  T cos_varpi_ = T(1), sin_varpi_ = T(0), inv_one_minus_e2_ = T(1);
};

KEELER_NAMESPACE_END
