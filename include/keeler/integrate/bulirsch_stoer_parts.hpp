// keeler/integrate/bulirsch_stoer_parts.hpp — the parts of the adaptive
// Gragg-Bulirsch-Stoer method, each over W vector lanes (W independent
// ODEs side by side, one per test particle): the modified midpoint, the
// extrapolation tableau, the error norm and the step/order controller.
//
// References: Bulirsch & Stoer (1966); Deuflhard (1983, 1985), order and
// step-size control; Hairer, Norsett & Wanner (1993), Solving ODEs I,
// sec. II.9 (ODEX), whose controller this follows.
//
//  - modified_midpoint: Gragg's rule over a step H with n (even) substeps,
//      z_0 = y, z_1 = y + h f(y), z_{m+1} = z_{m-1} + 2 h f(z_m), h = H/n,
//    whose error expands in even powers of h (Gragg 1965), carried as the
//    increments d_m = z_m - y (the right-hand side is evaluated at y + d_m):
//    rounding then falls on the increment, a fraction of the state, and not
//    on the state itself at every substep (Hairer, Norsett & Wanner 1993,
//    sec. II.9, on round-off; the integrator adds the extrapolated increment
//    to the state with a compensated sum);
//  - extrapolate: the Aitken-Neville tableau in h^2 (of the increments) for Deuflhard's sequence
//    n_j = 2, 4, 6, ...: T_{j,m} = T_{j,m-1} + (T_{j,m-1} - T_{j-1,m-1}) / ((n_j/n_{j-m})^2 - 1);
//  - error_norm: max over the six components of |T_jj - T_j,j-1| / scale,
//    scale = eps_abs + eps_rel |r| for positions and eps_abs + eps_rel |v| for
//    velocities, |r| and |v| the larger of the step's start y0 and end
//    y0 + hi (hi, lo: increments; one
//    scale per vector: a component that passes through zero does not demand
//    absolute accuracy of itself);
//  - step_controller (HNW II.9, eqs. 9.25-9.30): column j proposes
//    H_j = H 0.94 (0.65 / err_j)^(1/(2j+1)) within [H/50, 4 H] and costs the
//    work A_j per H_j; a step is accepted at column j >= k - 1 once
//    err_j <= 1, rejected at column min(k + 1, last); the next column is the
//    one of least work per unit time, and a step after an accepted column j
//    that goes up an order is stretched by A_{j+1} / A_j. The proposals are
//    formed when the outcome needs them (the accepted column and the one
//    below it; the retry's column), not at every column.
#pragma once

#include <keeler/core/config.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

KEELER_NAMESPACE_BEGIN
namespace bs_parts {

/// Six components (x, y, z, vx, vy, vz) of W lanes.
template <class T, std::size_t W>
struct lane6 {
  alignas(64) T c[6][W];
  T* data() noexcept { return &c[0][0]; }
  const T* data() const noexcept { return &c[0][0]; }
};

/// The most extrapolation columns (order up to 2 max_columns).
inline constexpr int max_columns = 12;

/// Deuflhard's step sequence n_j = 2 (j + 1), the work A_j of columns 0..j
/// in right-hand sides (the first derivative shared: n_0, then n_j - 1 per
/// column), and the tableau's weights 1 / ((n_j / n_{j-m})^2 - 1).
template <class T>
struct sequence {
  std::array<int, max_columns + 1> n{};
  std::array<T, max_columns + 1> work{};
  std::array<std::array<T, max_columns + 1>, max_columns + 1> weight{};
  sequence() {
    for (int j = 0; j <= max_columns; ++j) n[std::size_t(j)] = 2 * (j + 1);
    work[0] = T(n[0]);
    for (int j = 1; j <= max_columns; ++j) work[std::size_t(j)] = work[std::size_t(j - 1)] + T(n[std::size_t(j)] - 1);
    for (int j = 1; j <= max_columns; ++j)
      for (int m = 1; m <= j; ++m) {
        const T r = T(n[std::size_t(j)]) / T(n[std::size_t(j - m)]);
        weight[std::size_t(j)][std::size_t(m)] = T(1) / (r * r - T(1));
      }
  }
};

/// a += s * b, in place.
template <std::size_t W, class T>
void lane_axpy(T* __restrict a, const T* __restrict s, const T* __restrict b) {
  for (std::size_t q = 0; q < 6; ++q)
    for (std::size_t l = 0; l < W; ++l) a[q * W + l] += s[l] * b[q * W + l];
}

/// out = a + b over 6 x W values.
template <std::size_t W, class T>
void lane_add(T* __restrict out, const T* __restrict a, const T* __restrict b) {
  for (std::size_t i = 0; i < 6 * W; ++i) out[i] = a[i] + b[i];
}

/// y + d into (y, c) with the rounding error of each sum kept in c and
/// carried into the next one (Knuth's two-sum, exact in any order of
/// magnitude): the state keeps the increments' accuracy over many steps.
template <class T>
void compensated_add(T& y, T& c, T d) {
  const T x = d + c;
  const T s = y + x;
  const T bb = s - y;
  c = (y - (s - bb)) + (x - bb);
  y = s;
}

/// Scratch for modified_midpoint: the two increments, the derivative, the
/// state y + d_m.
template <class T, std::size_t W>
struct midpoint_work {
  lane6<T, W> za, zb, f, ys;
};

/// Gragg's modified midpoint over the lanes' steps H[l] with n substeps from
/// (t, y) with y' = f0 at the start; rhs(times, state, derivative) is called
/// n - 1 times. Returns the increment z_n - y (one of w.za, w.zb).
template <std::size_t W, class T, class Rhs>
const lane6<T, W>& modified_midpoint(const T* t, const T* H, int n, const lane6<T, W>& y, const lane6<T, W>& f0,
                                     Rhs&& rhs, midpoint_work<T, W>& w) {
  alignas(64) T h[W], h2[W], tm[W];
  for (std::size_t l = 0; l < W; ++l) h[l] = H[l] / T(n), h2[l] = T(2) * h[l];
  lane6<T, W>* pa = &w.za;
  lane6<T, W>* pb = &w.zb;
  w.za = lane6<T, W>{};
  for (std::size_t q = 0; q < 6; ++q)
    for (std::size_t l = 0; l < W; ++l) w.zb.c[q][l] = h[l] * f0.c[q][l];
  for (int m = 1; m < n; ++m) {
    for (std::size_t l = 0; l < W; ++l) tm[l] = t[l] + T(m) * h[l];
    lane_add<W>(w.ys.data(), y.data(), pb->data());
    rhs(tm, w.ys, w.f);
    lane_axpy<W>(pa->data(), h2, w.f.data());
    std::swap(pa, pb);
  }
  return *pb;
}

/// Column j of the tableau: cur[0] must hold T_{j,0}; fills cur[1..j] from
/// the previous column prev[0..j-1].
template <std::size_t W, class T, std::size_t Rows>
void extrapolate(int j, const sequence<T>& seq, std::array<lane6<T, W>, Rows>& cur,
                 const std::array<lane6<T, W>, Rows>& prev) {
  for (int m = 1; m <= j; ++m) {
    T* __restrict out = cur[std::size_t(m)].data();
    const T* __restrict c = cur[std::size_t(m - 1)].data();
    const T* __restrict p = prev[std::size_t(m - 1)].data();
    const T w = seq.weight[std::size_t(j)][std::size_t(m)];
    for (std::size_t i = 0; i < 6 * W; ++i) out[i] = c[i] + (c[i] - p[i]) * w;
  }
}

/// The error norm of the tableau's last two entries hi, lo (increments)
/// against the step's start y0 (see the header), per lane.
template <std::size_t W, class T>
void error_norm(T eps_rel, T eps_abs, const T* __restrict y0, const T* __restrict hi, const T* __restrict lo,
                T* __restrict err) {
  for (std::size_t l = 0; l < W; ++l) {
    T n[4];
    for (std::size_t v = 0; v < 2; ++v) {
      const T* a = y0 + 3 * v * W;
      const T* b = hi + 3 * v * W;
      const T e0 = a[l] + b[l], e1 = a[W + l] + b[W + l], e2 = a[2 * W + l] + b[2 * W + l];
      n[2 * v] = a[l] * a[l] + a[W + l] * a[W + l] + a[2 * W + l] * a[2 * W + l];
      n[2 * v + 1] = e0 * e0 + e1 * e1 + e2 * e2;
    }
    const T sr = eps_abs + eps_rel * std::sqrt(std::max(n[0], n[1]));
    const T sv = eps_abs + eps_rel * std::sqrt(std::max(n[2], n[3]));
    T e = T(0);
    for (std::size_t q = 0; q < 3; ++q) e = std::max(e, std::abs(hi[q * W + l] - lo[q * W + l]));
    T ev = T(0);
    for (std::size_t q = 3; q < 6; ++q) ev = std::max(ev, std::abs(hi[q * W + l] - lo[q * W + l]));
    err[l] = std::max(e / sr, ev / sv);
  }
}

/// What a lane decided at a column.
enum class decision : std::uint8_t { pending, accepted, rejected };

/// One lane's controller state: its target column k, and each column's
/// error norm in the current step.
template <class T>
struct control {
  int k = 3;
  int accepted_column = -1, rejected_column = -1;
  decision d = decision::pending;
  std::array<T, max_columns + 1> err{};
};

/// The step and order controller (see the header); last = max columns - 1.
/// A column's step proposal (a pow) is computed only when the outcome needs
/// it: two per accepted step (the accepted column and the one below), one
/// per rejected step, instead of one for every column from k - 2 on.
template <class T>
struct step_controller {
  int last = 7;

  /// The first target column for a fresh lane.
  int first_column() const { return std::max(3, std::min(4, last)); }

  /// Column j's error err: accept, reject or go on.
  void observe(control<T>& c, int j, T err) const {
    c.err[std::size_t(j)] = err;
    if (j >= c.k - 1 && err <= T(1)) {
      c.d = decision::accepted, c.accepted_column = j;
    } else if (j >= std::min(c.k + 1, last)) {
      c.d = decision::rejected, c.rejected_column = j;
    }
  }
  /// Column j's proposal for the step after a step of H (HNW II.9):
  /// H 0.94 (0.65 / err_j)^(1/(2j+1)) within [H/50, 4 H].
  T proposed_step(const control<T>& c, int j, T H) const {
    const T err = c.err[std::size_t(j)];
    T fac = (err > T(0) && std::isfinite(err)) ? T(0.94) * std::pow(T(0.65) / err, T(1) / T(2 * j + 1)) : T(4);
    if (!std::isfinite(err)) fac = T(0.02);
    return H * std::clamp(fac, T(0.02), T(4));
  }
  /// Column j's work per unit time with its proposal h.
  T work_per_time(int j, T h) const { return work_of(j) / std::abs(h); }
  /// The step to retry with after a rejected step of H: the proposal of
  /// column min(k, last), or H / 10 if the rejecting column's error was not
  /// finite.
  T retry_step(const control<T>& c, T H) const {
    if (!std::isfinite(c.err[std::size_t(c.rejected_column)])) return H * T(0.1);
    return proposed_step(c, std::min(c.k, last), H);
  }
  /// After an accepted step of H: the next step, and the next target column
  /// (never below 3: columns below 2, order 6, misjudge their error).
  T next_step(control<T>& c, T H) const {
    const int ja = c.accepted_column;
    const T h_here = proposed_step(c, ja, H), w_here = work_per_time(ja, h_here);
    const T h_down = ja >= 1 ? proposed_step(c, ja - 1, H) : h_here;
    const T w_down = ja >= 1 ? work_per_time(ja - 1, h_down) : w_here;
    int knew = ja;
    if (ja >= 2 && w_down < T(0.8) * w_here)
      knew = ja - 1;
    else if (ja + 1 <= last && ja >= 1 && w_here < T(0.9) * w_down)
      knew = ja + 1;
    const T next = knew > ja ? h_here * work_of(ja + 1) / work_of(ja) : knew < ja ? h_down : h_here;
    c.k = std::max(knew, 3);
    return next;
  }

  T work_of(int j) const { return seq.work[std::size_t(j)]; }
  sequence<T> seq{};
};

}  // namespace bs_parts
KEELER_NAMESPACE_END
