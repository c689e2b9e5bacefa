// keeler/systems/detail/piecewise_table.hpp — a body's motion as a table of
// polynomial pieces, shared by the planetary systems that tabulate their
// planets (fixed_orbit_planets, planet_ephemeris).
//
// Each piece holds, for x, y, z, 1/r^3 and vx, vy, vz, the degree-7
// Chebyshev interpolant at the 8 Chebyshev nodes of the piece, stored in the
// power basis of the piece's variable u in [-1, 1]: an evaluation is one
// Horner sum of fused multiply-adds on 4-wide vectors, no trigonometry, no
// division. The caller decides how a time maps to (piece, u).
#pragma once

#include <keeler/core/config.hpp>

#include <keeler/core/detail/eigen.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <type_traits>
#include <vector>

KEELER_NAMESPACE_BEGIN
namespace detail {

template <class T>
class piecewise_table {
 public:
  static constexpr std::size_t degree = 7;
  static constexpr std::size_t coefficients = degree + 1;
  using four = Eigen::Array<T, 4, 1>;
  /// The values at one node: x, y, z, 1/r^3, vx, vy, vz, (unused).
  using sample = std::array<T, 8>;

  /// The k-th Chebyshev node in [-1, 1], cos(pi (k + 1/2) / 8) (k = 0 is
  /// the node nearest u = +1).
  static T node(std::size_t k) { return std::cos(std::numbers::pi_v<T> * (T(k) + T(0.5)) / T(coefficients)); }
  /// Points between the nodes (and the ends) at which a piece is checked.
  static constexpr std::array<double, 8> check_points = {-1, -0.9, -0.5, 0, 0.35, 0.8, 0.97, 1};

  std::size_t pieces() const noexcept { return pos_.size() / (coefficients * 4); }
  void clear() { pos_.clear(), vel_.clear(); }
  void reserve(std::size_t pieces) { pos_.reserve(pieces * coefficients * 4), vel_.reserve(pieces * coefficients * 4); }

  /// Appends a piece from the values at the nodes u_k = node(k): a discrete
  /// cosine transform to the Chebyshev coefficients, then the power basis
  /// of u, sum_n c_n T_n(u) = sum_k a_k u^k, both in long double (the c_n
  /// fall fast enough that the a_k carry no more rounding than the Chebyshev
  /// sum would).
  void append(const std::array<sample, coefficients>& at_nodes) {
    const auto& m = basis();
    const std::size_t base = pos_.size();
    pos_.resize(base + coefficients * 4), vel_.resize(base + coefficients * 4);
    for (std::size_t q = 0; q < 8; ++q) {
      std::array<long double, coefficients> cheb{};
      for (std::size_t i = 0; i < coefficients; ++i) {
        long double sum = 0;
        for (std::size_t k = 0; k < coefficients; ++k) sum += (long double)at_nodes[k][q] * m.dct[i][k];
        cheb[i] = sum;
      }
      for (std::size_t k = 0; k < coefficients; ++k) {
        long double a = 0;
        for (std::size_t n = 0; n < coefficients; ++n) a += cheb[n] * m.power[n][k];
        (q < 4 ? pos_ : vel_)[base + k * 4 + q % 4] = T(a);
      }
    }
  }

  /// Appends a copy of piece p of another table.
  void append_piece(const piecewise_table& other, std::size_t p) {
    const std::size_t w = coefficients * 4;
    pos_.insert(pos_.end(), other.pos_.begin() + std::ptrdiff_t(p * w),
                other.pos_.begin() + std::ptrdiff_t((p + 1) * w));
    vel_.insert(vel_.end(), other.vel_.begin() + std::ptrdiff_t(p * w),
                other.vel_.begin() + std::ptrdiff_t((p + 1) * w));
  }

  /// x, y, z, 1/r^3 of a piece at u.
  four position(std::size_t piece, T u) const { return horner(&pos_[piece * coefficients * 4], u); }
  /// vx, vy, vz, 0 of a piece at u.
  four velocity(std::size_t piece, T u) const { return horner(&vel_[piece * coefficients * 4], u); }

  /// Positions and 1/r^3 at B points (piece[l], u[l]) at once: the loops
  /// have constant trip counts, so the B Horner chains stay in registers and
  /// overlap.
  template <std::size_t B>
  void positions(const std::int32_t* piece, const T* u, T* x, T* y, T* z, T* inv_r3) const {
    const T* c[B];
    four v[B];
    for (std::size_t l = 0; l < B; ++l) {
      c[l] = &pos_[std::size_t(piece[l]) * coefficients * 4];
      v[l] = Eigen::Map<const four>(c[l] + degree * 4);
    }
    for (std::size_t i = degree; i-- > 0;) {
#pragma GCC unroll 16
      for (std::size_t l = 0; l < B; ++l) v[l] = v[l] * u[l] + Eigen::Map<const four>(c[l] + i * 4);
    }
    // Out as structure of arrays: four lanes at a time by a 4x4 transpose
    // in registers, the rest one by one.
    std::size_t l = 0;
    for (; l + 4 <= B; l += 4) store_transposed(&v[l], x + l, y + l, z + l, inv_r3 + l);
    for (; l < B; ++l) x[l] = v[l][0], y[l] = v[l][1], z[l] = v[l][2], inv_r3[l] = v[l][3];
  }

  /// Writes the 4x4 block v[0..3] (a lane's x, y, z, 1/r^3 each) transposed:
  /// a[k] = v[k][0], b[k] = v[k][1], ... For double, eight register shuffles
  /// (GCC >= 12 and Clang: __builtin_shufflevector on 4-double vectors).
  /// Not Eigen's transposeInPlace: for a fixed 4x4 matrix it swaps elements
  /// one by one through memory, and the vector loads right after those
  /// scalar stores stall on store forwarding (Bulirsch-Stoer's hottest
  /// spot before this).
  static void store_transposed(const four* v, T* a, T* b, T* c, T* d) {
#if defined(__clang__) || (defined(__GNUC__) && __GNUC__ >= 12)
    if constexpr (std::is_same_v<T, double>) {
      typedef double v4d __attribute__((vector_size(32)));
      v4d r0, r1, r2, r3;
      std::memcpy(&r0, v[0].data(), sizeof r0), std::memcpy(&r1, v[1].data(), sizeof r1);
      std::memcpy(&r2, v[2].data(), sizeof r2), std::memcpy(&r3, v[3].data(), sizeof r3);
      const v4d t0 = __builtin_shufflevector(r0, r1, 0, 4, 2, 6);  // x0 x1 z0 z1
      const v4d t1 = __builtin_shufflevector(r0, r1, 1, 5, 3, 7);  // y0 y1 w0 w1
      const v4d t2 = __builtin_shufflevector(r2, r3, 0, 4, 2, 6);  // x2 x3 z2 z3
      const v4d t3 = __builtin_shufflevector(r2, r3, 1, 5, 3, 7);  // y2 y3 w2 w3
      const v4d xs = __builtin_shufflevector(t0, t2, 0, 1, 4, 5), zs = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
      const v4d ys = __builtin_shufflevector(t1, t3, 0, 1, 4, 5), ws = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
      std::memcpy(a, &xs, sizeof xs), std::memcpy(b, &ys, sizeof ys);
      std::memcpy(c, &zs, sizeof zs), std::memcpy(d, &ws, sizeof ws);
      return;
    }
#endif
    for (std::size_t k = 0; k < 4; ++k) a[k] = v[k][0], b[k] = v[k][1], c[k] = v[k][2], d[k] = v[k][3];
  }

  /// The largest relative difference of piece `piece` from exact values
  /// at u (|r| and |v| scale the vectors, 1/r^3 itself).
  T difference(std::size_t piece, T u, const sample& exact) const {
    const four r = position(piece, u), v = velocity(piece, u);
    const T rn = std::sqrt(exact[0] * exact[0] + exact[1] * exact[1] + exact[2] * exact[2]);
    const T vn = std::sqrt(exact[4] * exact[4] + exact[5] * exact[5] + exact[6] * exact[6]);
    T err = std::abs(r[3] - exact[3]) / exact[3];
    for (int q = 0; q < 3; ++q)
      err = std::max({err, std::abs(r[q] - exact[q]) / rn, std::abs(v[q] - exact[q + 4]) / vn});
    return err;
  }

  std::size_t bytes() const noexcept { return (pos_.size() + vel_.size()) * sizeof(T); }

 private:
  struct basis_matrices {
    std::array<std::array<long double, coefficients>, coefficients> dct{}, power{};
  };
  // dct[i][k] = (2 - [i = 0]) / N cos(pi i (k + 1/2) / N); power[n][k] = the
  // coefficient of u^k in T_n(u) (T_{n+1} = 2 u T_n - T_{n-1}).
  static const basis_matrices& basis() {
    static const basis_matrices m = [] {
      basis_matrices b;
      constexpr std::size_t N = coefficients;
      for (std::size_t i = 0; i < N; ++i)
        for (std::size_t k = 0; k < N; ++k)
          b.dct[i][k] =
              (i == 0 ? 1.0L : 2.0L) / (long double)N *
              std::cos(std::numbers::pi_v<long double> * (long double)i * ((long double)k + 0.5L) / (long double)N);
      b.power[0][0] = 1;
      b.power[1][1] = 1;
      for (std::size_t n = 1; n + 1 < N; ++n)
        for (std::size_t k = 0; k < N; ++k) b.power[n + 1][k] = (k > 0 ? 2 * b.power[n][k - 1] : 0) - b.power[n - 1][k];
      return b;
    }();
    return m;
  }

  static four horner(const T* c, T u) {
    four v = Eigen::Map<const four>(c + degree * 4);
    for (std::size_t i = degree; i-- > 0;) v = v * u + Eigen::Map<const four>(c + i * 4);
    return v;
  }

  std::vector<T> pos_;  // [piece][power of u][x, y, z, 1/r^3]
  std::vector<T> vel_;  // [piece][power of u][vx, vy, vz, 0]
};

}  // namespace detail
KEELER_NAMESPACE_END
