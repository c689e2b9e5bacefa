// keeler/secular/laplace_coefficients.hpp — Laplace coefficients and their
// derivatives with respect to alpha.
//
//   b_s^(j)(alpha) = (1/pi) Int_0^{2 pi} cos(j psi) / (1 - 2 alpha cos psi + alpha^2)^s dpsi
//
// (Murray & Dermott 1999, eq. 6.67), for real s > 0, integer j >= 0 and
// 0 <= alpha < 1, and d^n b / d alpha^n for any n >= 0. Two methods, each
// where it is accurate:
//
// - alpha <= 0.95: the hypergeometric series (Murray & Dermott eq. 6.68 in
//   series form; Brouwer & Clemence 1961, ch. 15),
//     b_s^(j) = 2 (s)_j / j! alpha^j sum_k (s)_k (s+j)_k / (k! (j+1)_k) alpha^(2k),
//   all terms positive (no cancellation, whatever j), differentiated term by
//   term for the derivatives; it converges like alpha^(2k).
// - alpha > 0.95: the trapezoidal rule on [0, pi], which converges
//   geometrically for this periodic analytic integrand (the error of N points
//   is the aliased coefficient b^(2N - j) ~ alpha^(2N)); N doubles until two
//   sums agree to 1e-16, up to 2^24 points. The denominator is written
//   (1 - alpha)^2 + 4 alpha sin^2(psi/2), exact near psi = 0 as alpha -> 1.
//   The n-th alpha-derivative of D^(-s), D = 1 - 2 alpha cos psi + alpha^2,
//   comes from the Gegenbauer generating function: since
//   D(alpha + h) = D (1 - 2 x t + t^2) with t = -h / sqrt(D) and
//   x = (cos psi - alpha) / sqrt(D),
//     d^n/dalpha^n D^(-s) = n! D^(-s - n/2) C_n^(s)(x),   |x| <= 1.
//
// Accuracy (tests/secular/laplace_coefficients.test.cpp): ~1e-15 relative
// for alpha up to 0.999 (the trapezoid needs ~2 x 10^4 points there; the
// cost grows as 1/(1 - alpha)), derivatives likewise to 1e-13.
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

KEELER_NAMESPACE_BEGIN

namespace detail {

template <class T>
void check_laplace_args(const char* where, T s, int j, T alpha, int n) {
  require_finite(where, "s", s);
  require(s > T(0), where, "s", s, "must be > 0");
  require(j >= 0, where, "j", j, "must be >= 0");
  require_finite(where, "alpha", alpha);
  require(alpha >= T(0) && alpha < T(1), where, "alpha", alpha, "must satisfy 0 <= alpha < 1");
  require(n >= 0, where, "n", n, "must be >= 0");
}

/// Neumaier's compensated sum: the trapezoid adds up to 2^24 terms, and its
/// convergence test must see the truncation error, not accumulated round-off.
template <class T>
struct compensated_sum {
  T sum = T(0), carry = T(0);
  void add(T x) {
    const T t = sum + x;
    carry += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  T value() const { return sum + carry; }
};

/// d^n/dalpha^n of b_s^(j) by the hypergeometric series (alpha <= ~0.95).
template <class T>
T laplace_series(T s, int j, T alpha, int n) {
  using std::pow, std::abs;
  constexpr T eps = std::numeric_limits<T>::epsilon();
  // prefactor 2 (s)_j / j!
  T pre = T(2);
  for (int i = 0; i < j; ++i) pre *= (s + T(i)) / T(i + 1);
  // Term k: c_k alpha^(m), m = j + 2k, c_k = (s)_k (s+j)_k / (k! (j+1)_k);
  // its n-th derivative: c_k m!/(m-n)! alpha^(m - n), zero if m < n. The
  // power alpha^(m - n) is carried from term to term (one pow at the start).
  T c = T(1);
  compensated_sum<T> total;
  const T a2 = alpha * alpha;
  T apow = T(0);
  bool started = false;
  for (int k = 0; k < 100000; ++k) {
    const int m = j + 2 * k;
    T term = T(0);
    if (m >= n) {
      if (!started) apow = m == n ? T(1) : pow(alpha, T(m - n)), started = true;
      T falling = T(1);
      for (int i = 0; i < n; ++i) falling *= T(m - i);
      term = c * falling * apow;
      apow *= a2;
    }
    total.add(term);
    // Once past the largest term, the tail is bounded by term * r / (1 - r)
    // with r -> alpha^2; stop when that is below round-off.
    if (m > n + 2 && term <= eps * T(0.25) * (T(1) - a2) * abs(total.value())) break;
    if (alpha == T(0) && m >= n) break;
    c *= (s + T(k)) * (s + T(j + k)) / (T(k + 1) * T(j + 1 + k));
  }
  return pre * total.value();
}

/// n! D^(-s - n/2) C_n^(s)(x) cos(j psi) / pi, the integrand at psi.
template <class T>
T laplace_integrand(T s, int j, T alpha, int n, T psi) {
  using std::sin, std::cos, std::sqrt, std::pow;
  const T sh = sin(T(0.5) * psi);
  const T d = (T(1) - alpha) * (T(1) - alpha) + T(4) * alpha * sh * sh;
  T value = pow(d, -s);
  if (n > 0) {
    const T root = sqrt(d);
    const T x = (cos(psi) - alpha) / root;
    // Gegenbauer C_n^(s)(x): C_0 = 1, C_1 = 2 s x,
    // k C_k = 2 x (k + s - 1) C_{k-1} - (k + 2 s - 2) C_{k-2}.
    T c0 = T(1), c1 = T(2) * s * x;
    for (int k = 2; k <= n; ++k) {
      const T ck = (T(2) * x * (T(k) + s - T(1)) * c1 - (T(k) + T(2) * s - T(2)) * c0) / T(k);
      c0 = c1, c1 = ck;
    }
    T fact = T(1);
    for (int k = 2; k <= n; ++k) fact *= T(k);
    value *= fact * pow(root, -T(n)) * c1;
  }
  return value * cos(T(j) * psi);
}

/// d^n/dalpha^n of b_s^(j) by the trapezoidal rule on [0, pi].
///
/// The error of the N-point rule falls geometrically, so once the change
/// between N and 2N points is small the 2N-point value is far more accurate
/// than the change: the doubling stops when the change is below 16 eps of the
/// value, or when it stops decreasing at the round-off floor.
template <class T>
T laplace_trapezoid(T s, int j, T alpha, int n) {
  using std::abs;
  constexpr T pi = std::numbers::pi_v<T>;
  constexpr T eps = std::numeric_limits<T>::epsilon();
  std::size_t N = 16;
  while (N < 4 * std::size_t(std::max(j, 0)) + 16) N *= 2;
  compensated_sum<T> sum;
  sum.add(T(0.5) * (laplace_integrand(s, j, alpha, n, T(0)) + laplace_integrand(s, j, alpha, n, pi)));
  for (std::size_t k = 1; k < N; ++k) sum.add(laplace_integrand(s, j, alpha, n, pi * T(k) / T(N)));
  T estimate = T(2) / T(N) * sum.value();
  // A scale for the test that does not vanish when the value does (odd
  // derivatives can pass through zero).
  T scale = T(0);
  for (std::size_t k = 0; k <= N; k += N / 16)
    scale = std::max(scale, abs(laplace_integrand(s, j, alpha, n, pi * T(k) / T(N))));
  T prev_change = std::numeric_limits<T>::infinity();
  while (N < (std::size_t(1) << 24)) {
    for (std::size_t k = 0; k < N; ++k)  // the midpoints
      sum.add(laplace_integrand(s, j, alpha, n, pi * T(2 * k + 1) / T(2 * N)));
    N *= 2;
    const T next = T(2) / T(N) * sum.value();
    const T change = abs(next - estimate);
    const T size = std::max(abs(next), eps * scale);
    estimate = next;
    if (change <= T(16) * eps * size) break;
    if (change >= prev_change && prev_change <= T(1e-9) * size) break;  // round-off floor
    prev_change = change;
  }
  return estimate;
}

template <class T>
T laplace_dispatch(T s, int j, T alpha, int n) {
  return alpha <= T(0.95) ? laplace_series(s, j, alpha, n) : laplace_trapezoid(s, j, alpha, n);
}

}  // namespace detail

/// The Laplace coefficient b_s^(j)(alpha) (see the header comment).
///
///   keeler::laplace_coefficient(1.5, 1, 0.8);   // b_{3/2}^(1)(0.8)
template <class T>
T laplace_coefficient(T s, int j, T alpha) {
  detail::check_laplace_args("laplace_coefficient", s, j, alpha, 0);
  return detail::laplace_dispatch(s, j, alpha, 0);
}

/// The n-th derivative d^n b_s^(j) / d alpha^n (n = 0 gives the coefficient).
template <class T>
T laplace_coefficient_derivative(T s, int j, T alpha, int n) {
  detail::check_laplace_args("laplace_coefficient_derivative", s, j, alpha, n);
  return detail::laplace_dispatch(s, j, alpha, n);
}

KEELER_NAMESPACE_END
