// keeler/core/kepler_drift.hpp — the Kepler drift: advance a two-body orbit by
// a time dt exactly, for every conic, in scalar and batched (SIMD) form.
//
// Two solvers share the work.
//
// 1. The elliptic lane kernel (drift_elliptic_lane), used first for every
//    particle. It solves Kepler's equation in difference form for
//    x = E1 - E0, the change of eccentric anomaly over the step
//    (Danby 1988, Fundamentals of Celestial Mechanics, sec. 6.8):
//        F(x) = x - ec sin x + es (1 - cos x) - dM = 0,
//        ec = e cos E0 = 1 - r0/a,  es = e sin E0 = (r0 . v0) / sqrt(GM a),
//        dM = n dt reduced to [-pi, pi],  n = sqrt(GM / a^3),
//    by a fixed number of Halley iterations from the series inverse of F's
//    Taylor polynomial, then one Newton correction whose size decides
//    whether the lane converged; sin and cos come from polynomial_sincos
//    (one call per iteration; the last iterate's by rotation through the
//    small last step), so the whole kernel is straight-line arithmetic that
//    the compiler vectorizes over particles. The Gauss f and
//    g functions then give the new state:
//        f = 1 - (a/r0)(1 - cos x),   g = dt - (x - sin x)/n,
//        fdot = -(a/r0) n sin x / F'(x),   gdot = 1 - (1 - cos x)/F'(x),
//    with F'(x) = r/a at the end of the step.
//    Lanes that are not ellipses with e < 0.7, or whose correction is not
//    tiny (a long step at moderate e), are flagged and go to the next solver.
//
// 2. The universal-variable lane kernel (drift_universal_lane), for the
//    lanes the elliptic kernel leaves: hyperbolas, near-parabolas, e >= 0.7
//    and far orbits, in the same vector lanes. It solves the universal
//    equation below by two Halley steps and a Newton check from the series
//    inverse of its Taylor polynomial, with the Stumpff functions by their
//    series; it takes every step that covers a short arc (|beta X^2| < 1),
//    which is every step a Wisdom-Holman map resolves, and hands the rest on.
//
// 3. The universal-variable solver (drift_universal), valid for ellipses,
//    parabolas and hyperbolas alike (Danby 1988 sec. 6.9; Stumpff functions
//    as in Rein & Tamayo 2015, WHFast). With beta = 2 GM/r0 - v0^2,
//    eta0 = r0 . v0 and zeta0 = GM - beta r0, it solves
//        r0 X + eta0 G2(X) + zeta0 G3(X) = dt
//    for X by Laguerre's method (Conway 1986) inside a bracket that always
//    holds the root (the left side increases with X at rate r > 0); steps that
//    leave the bracket are replaced by bisection, and the iteration stops when
//    an increment is below round-off or an iterate repeats. Bracket: for an
//    ellipse the root lies within one period after reducing dt modulo the
//    period, otherwise the bracket is found by doubling. At most 400
//    iterations in all; a solve that does not converge leaves the state
//    untouched and reports drift_status::not_converged, never a NaN.
//
// 4. A hyperbola entered from far out, towards periapsis (|H0| > 1 with dt
//    carrying H towards 0), goes instead through the absolute hyperbolic
//    anomaly: H0 = asinh(e sinh H0 / e) with e sinh H0 = r0 . v0 /
//    sqrt(GM |a|), e = sqrt(1 + h^2 / (GM |a|)), then e sinh H - H =
//    e sinh H0 - H0 + n dt solved by hyperbolic_from_mean (anomaly.hpp), and
//    f, g, fdot, gdot in y = H - H0 (Danby 1988 sec. 6.8). The universal
//    equation cannot take this leg: started far out, its terms eta0 G2 and
//    zeta0 G3 grow as e^|y| and cancel to leave dt, so a drift from 10^8 au
//    in to a few au loses every digit of X and did not converge (such legs
//    were 0.2% of random conics; tests/tools/kepler_sweep.cpp). In the
//    absolute form, e sinh H0 is computed once, to eps, and the root H is
//    small: the end state is as good as its conditioning allows.
//
// The scalar kepler_drift runs the same lane kernels as the batch (then the
// universal solver if both flag the lane). The compiler may fuse
// multiply-adds differently in scalar and vector code, so scalar and batched
// results agree to about 1 eps of |r| rather than bitwise; within the batch,
// every particle goes through the same full-width vector loop (see
// drift_block_lanes), so batched results do not depend on particle order or
// on how a batch is split.
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/detail/lane_select.hpp>
#include <keeler/core/detail/polynomial_sincos.hpp>
#include <keeler/core/elements.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/instruction_set.hpp>
#include <keeler/core/particle_batch.hpp>
#include <keeler/core/vector.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <type_traits>
#include <string>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// Outcome of one Kepler drift.
enum class drift_status {
  ok,             ///< converged; the state was advanced
  not_converged,  ///< the solver failed; the state was left unchanged
};

/// Which solver advanced a particle, and whether it succeeded.
struct drift_result {
  drift_status status = drift_status::ok;
  bool used_universal = false;  ///< true when the elliptic kernel handed over
  int iterations = 0;           ///< universal-solver iterations (0 if unused)
  bool ok() const noexcept { return status == drift_status::ok; }
};

namespace detail {

/// Halley iterations of the elliptic lane kernel (e < 0.7) after its Taylor
/// start. The batch runs every particle with one iteration (enough in the
/// Wisdom-Holman regime, |dM| <~ 0.5 at e <~ 0.3: the start is good to ~1e-5
/// and Halley cubes that), gathers the lanes whose Newton check fails and
/// runs those again with three (most longer steps and moderate e), and only
/// then hands what is left to the universal solver, which is as exact but
/// several times slower (the tests count each).
inline constexpr int elliptic_fast_iterations = 1;
/// The revision of the drift's arithmetic, part of the Wisdom-Holman map's
/// checkpoint fingerprint: 3 since the lanes the elliptic kernel leaves go
/// to the universal-variable lanes before the scalar solver (those
/// particles' results differ from revision 2 by round-off; CHANGELOG.md
/// lists the revisions).
inline constexpr int kepler_drift_revision = 3;
inline constexpr int elliptic_rescue_iterations = 3;

/// One particle through the elliptic kernel with Iterations Halley steps;
/// returns false (state untouched) when the lane must go further. Branch-free
/// apart from the final select, so that a loop over particles calling it
/// vectorizes. One straight-line function on purpose: the compiler must
/// inline it whole into the lane loop and keep every intermediate in
/// registers; cut into calls, it would neither vectorize nor read better.
template <int Iterations, bool Masks = true, class T>
[[gnu::always_inline]] inline bool drift_elliptic_lane(T& x, T& y, T& z, T& vx, T& vy, T& vz, T gm, T dt, T& inv_r,
                                                       bool& candidate) {
  using std::sqrt, std::abs, std::nearbyint;
  constexpr T two_pi = T(2) * std::numbers::pi_v<T>;
  // Divisions and square roots are what a lane's time goes to (docs/
  // wisdom_holman.md, "Operations per particle-step"), so the kernel takes
  // each quantity from those already made: six divisions (1/GM, 1/r0,
  // 1/(1 - ec), the Halley step, 1/F'(x) for the check, g's 1/n; 1/GM is
  // hoisted out of the loop when all lanes share GM), two square roots, one
  // sin/cos per Halley step.
  const T r0 = sqrt(x * x + y * y + z * z);
  const T v2 = vx * vx + vy * vy + vz * vz;
  const T u = x * vx + y * vy + z * vz;
  const T inv_gm = T(1) / gm;
  const T inv_r0 = T(1) / r0;
  const T rv2 = r0 * v2 * inv_gm;   // r0 v0^2 / GM
  const T ec_raw = rv2 - T(1);      // e cos E0 = 1 - r0/a
  const T d1 = T(2) - rv2;          // 1 - ec = r0 / a (> 0.3 for e < 0.7)
  const T alpha_raw = d1 * inv_r0;  // 1/a
  const T sqrt_gm_alpha = sqrt(gm * alpha_raw);
  const T es_raw = u * sqrt_gm_alpha * inv_gm;  // e sin E0 = r0.v0 / sqrt(GM a)
  // Moderate ellipses only: for e > 0.7 the f and g functions of this form
  // lose digits to cancellation near periapsis (g = ((r0/a) sin x +
  // es (1 - cos x))/n with es < 0), so such orbits go to the universal solver.
  // The lane goes on with the raw values whatever they are: a lane that is
  // not such an ellipse computes NaN or garbage and is rejected by the final
  // select. (& rather than &&, no select of a constant in place of a raw
  // value, and every select between values already computed: GCC threads
  // arithmetic into the arm of a select such as `elliptic ? alpha_raw : 1`,
  // and under -ftrapping-math if-conversion may not speculate that
  // arithmetic back out of the branch without AVX-512's masked operations,
  // so with AVX2 the loop did not vectorize at all.)
  const bool elliptic = (alpha_raw > T(0)) & (gm > T(0)) & (ec_raw * ec_raw + es_raw * es_raw < T(0.49));
  const T alpha = alpha_raw, ec = ec_raw, es = es_raw;
  const T inv_d1 = T(1) / d1;         // a / r0
  const T n = alpha * sqrt_gm_alpha;  // mean motion sqrt(GM / a^3)
  const T dm_raw = n * dt;
  const T dm = dm_raw - two_pi * nearbyint(dm_raw * (T(1) / two_pi));
  // Start from the quartic Taylor model of F about x = 0, divided by
  // 1 - ec: w = dM / (1 - ec) = x + A x^2 + B x^3 + C x^4 with A = es / (2
  // (1 - ec)), B = ec / (6 (1 - ec)), C = -es / (24 (1 - ec)), inverted by
  // its series (x = w - A w^2 + (2A^2 - B) w^3 + (5AB - 5A^3 - C) w^4 + ...;
  // error ~ e w^5 / 10, ~1e-5 for the paper's dust and planetesimals: e ~ 0.1,
  // dM ~ 0.25). Where that start is not finite, |w| > 1.2 or it lies more
  // than 1.5 from dM (the root has |x - dM| <= 2 e < 1.4), the lane starts
  // from dM itself, a value already computed (see above: a clip computed
  // for that arm alone is what GCC sinks into a branch).
  const T w = dm * inv_d1;
  const T cA = T(0.5) * es * inv_d1, cB = (T(1) / T(6)) * ec * inv_d1, cC = (T(-1) / T(24)) * es * inv_d1;
  const T xs = w * (T(1) + w * (-cA + w * ((T(2) * cA * cA - cB) + w * (T(5) * cA * (cB - cA * cA) - cC))));
  const bool w_small = abs(w) <= T(1.2), xs_near = abs(xs - dm) <= T(1.5);
  const bool xs_ok =
      (xs == xs) & w_small & xs_near;  // finite and near  NOLINT(misc-redundant-expression): false for NaN
  T xe = lane_select<Masks>(xs_ok, xs, dm);
  auto sc = polynomial_sincos<Masks>(xe);
  T delta = T(0);
  for (int it = 0; it < Iterations; ++it) {
    if (it > 0) sc = polynomial_sincos<Masks>(xe);
    const T F = xe - ec * sc.s + es * sc.omc - dm;
    const T F1 = T(1) - ec * sc.c + es * sc.s;
    const T F2 = ec * sc.s + es * sc.c;
    // Halley: x -= 2 F F1 / (2 F1^2 - F F2).
    delta = T(-2) * F * F1 / (T(2) * F1 * F1 - F * F2);
    xe += delta;
  }
  // sin, cos and 1 - cos at the last iterate, by rotating those before it
  // through the last Halley step delta, whose own sin and 1 - cos are short
  // series (|delta| < 2^-8, checked: the terms left are below delta^7/5040
  // ~ 1e-20); a lane whose last step is larger has not converged anyway.
  const T d2 = delta * delta;
  const T sin_d = delta * (T(1) - d2 * (T(1) / T(6)) * (T(1) - d2 * (T(1) / T(20))));
  const T omc_d = d2 * T(0.5) * (T(1) - d2 * (T(1) / T(12)) * (T(1) - d2 * (T(1) / T(30))));
  const T cos_d = T(1) - omc_d;
  const T s1 = sc.s * cos_d + sc.c * sin_d;
  const T c1 = sc.c * cos_d - sc.s * sin_d;
  const T omc1 =
      sc.omc * cos_d + omc_d + sc.s * sin_d;  // 1 - cos(x + d) = (1 - cos d) + (1 - cos x) cos d + sin x sin d
  const T F = xe - ec * s1 + es * omc1 - dm;
  const T F1 = T(1) - ec * c1 + es * s1;  // = r / a > 0
  const T F2 = ec * s1 + es * c1;
  // Final Newton correction, applied with sin/cos rotated to first order;
  // accepted when |dx| < 2^-34, which bounds the error left to dx^2 (1 + |F''/F'|) / 2.
  const T inv_F1 = T(1) / F1;
  const T dx = -F * inv_F1;
  const bool dx_small = abs(dx) < T(5.8e-11), delta_small = abs(delta) < T(0.00390625);
  const bool converged = dx_small & delta_small & (F1 > T(0));
  const T s = s1 + dx * c1;
  const T one_minus_c = omc1 + dx * s1;
  const T inv_F1n = inv_F1 * (T(1) - dx * F2 * inv_F1);  // a / r at the end: 1 / F'(x + dx) to O(dx^2)
  const T f = T(1) - inv_d1 * one_minus_c;
  // g = dt - (x - sin x)/n, written without the cancellation between dt and
  // x/n: by Kepler's equation it equals ((r0/a) sin x + es (1 - cos x)) / n.
  // (A division by n, not a product with 1/n made of a^2 sqrt(GM/a) / GM:
  // that one carried the rounding of 1/GM, the same in every step, into g
  // alone and biased the energy by 0.1 eps per step, 25 times the other
  // forms; tests/integrate/wisdom_holman.test.cpp, forward and back.)
  const T g = (d1 * s + es * one_minus_c) / n;
  const T fdot = -n * s * inv_d1 * inv_F1n;
  const T gdot = T(1) - one_minus_c * inv_F1n;
  // 1/r at the end, (1/a)(a/r): what a kick's Kepler term needs, without a
  // square root and a division of its own (garbage where the lane fails).
  inv_r = alpha * inv_F1n;
  const bool ok = elliptic & converged;
  candidate = elliptic;
  const T nx = f * x + g * vx, ny = f * y + g * vy, nz = f * z + g * vz;
  const T nvx = fdot * x + gdot * vx, nvy = fdot * y + gdot * vy, nvz = fdot * z + gdot * vz;
  // lane_select, not ?: (lane_select.hpp: a conditional store here kept the
  // loop scalar with AVX2).
  x = lane_select<Masks>(ok, nx, x), y = lane_select<Masks>(ok, ny, y), z = lane_select<Masks>(ok, nz, z);
  vx = lane_select<Masks>(ok, nvx, vx), vy = lane_select<Masks>(ok, nvy, vy), vz = lane_select<Masks>(ok, nvz, vz);
  return ok;
}

/// The lane kernel without the end's 1/r and whether the lane is an ellipse
/// with e < 0.7 (the compiler drops what is not used).
template <int Iterations, bool Masks = true, class T>
[[gnu::always_inline]] inline bool drift_elliptic_lane(T& x, T& y, T& z, T& vx, T& vy, T& vz, T gm, T dt) {
  T inv_r;
  bool candidate;
  return drift_elliptic_lane<Iterations, Masks>(x, y, z, vx, vy, vz, gm, dt, inv_r, candidate);
}

/// 1/n! for n < N, in T: n! is formed by products of T, exact while its
/// odd part fits the significand (to 22! in double), then inverted; the
/// same constants with every compiler.
template <class T, std::size_t N>
constexpr std::array<T, N> inverse_factorials() {
  std::array<T, N> out{};
  T f = T(1);
  for (std::size_t n = 0; n < N; ++n) {
    if (n > 1) f *= T(n);
    out[n] = T(1) / f;
  }
  return out;
}

/// G1, G2, G0 and the universal equation's F, F', F'' at X, from the
/// Stumpff series in z = beta X^2 (drift_universal_lane).
template <class T>
struct universal_terms {
  T g1, g2, g0, F, F1, F2, zz;
};
template <class T>
[[gnu::always_inline]] inline universal_terms<T> universal_lane_terms(T X, T beta, T r0, T eta0, T zeta0, T dt) {
  const T zz = beta * X * X;
  // c2 = sum (-z)^k / (2k+2)!, c3 = sum (-z)^k / (2k+3)!, k = 0..10, by
  // Horner's rule in -z (the loop has a constant trip count: the compiler
  // unrolls it into the lane loop).
  constexpr auto inv_factorial = inverse_factorials<T, 24>();
  const T mz = -zz;
  T c2 = inv_factorial[22], c3 = inv_factorial[23];
  for (int k = 9; k >= 0; --k) c2 = inv_factorial[2 * k + 2] + mz * c2, c3 = inv_factorial[2 * k + 3] + mz * c3;
  const T X2 = X * X;
  const T g1 = X * (T(1) - zz * c3), g2 = X2 * c2, g3 = X2 * X * c3;
  const T g0 = T(1) - zz * c2;
  return {g1, g2, g0, r0 * X + eta0 * g2 + zeta0 * g3 - dt, r0 + eta0 * g1 + zeta0 * g2, eta0 * g0 + zeta0 * g1, zz};
}

/// Halley iterations of the universal-variable lane kernel after its start:
/// one for every lane the elliptic kernel leaves, three for the few that one
/// does not finish (long arcs), as the elliptic kernel's two passes.
inline constexpr int universal_lane_iterations = 1;
inline constexpr int universal_rescue_iterations = 3;

/// One particle through the universal-variable lane kernel: any conic
/// (hyperbolas, near-parabolas, e >= 0.7, far orbits) whose step covers a
/// short arc, |beta X^2| < 4 (beta = 2 GM/r0 - v0^2; for an ellipse, a
/// change of eccentric anomaly below 2 radians), which is every orbit the
/// Wisdom-Holman step resolves. It solves r0 X + eta0 G2(X) +
/// zeta0 G3(X) = dt as drift_universal does, but in straight-line
/// arithmetic that vectorizes: the Stumpff functions c2, c3 by their series
/// (11 terms, truncation below 4^11/24! < 7e-18 for |z| < 4), the start from the series
/// inverse of the quartic Taylor polynomial of the left side (as the
/// elliptic kernel's: dt/r0 = X + A X^2 + B X^3 + C X^4), Iterations Halley
/// steps, then a Newton correction dx, accepted when |dx| < 2^-34 |X| (the
/// error left, dx^2 |F''| / (2 F'), is then round-off) and applied to the
/// G-functions to first order: three divisions (1/r0, the Halley step, 1/F')
/// and one square root. Returns false, state
/// untouched, for a lane that must go to drift_universal: a long arc, a
/// correction not small, or a result that is not finite; and for a lane not
/// active (a vector loop over a block whose other lanes are done).
template <int Iterations, bool Masks = true, class T>
[[gnu::always_inline]] inline bool drift_universal_lane(T& x, T& y, T& z, T& vx, T& vy, T& vz, T gm, T dt, T& inv_r,
                                                        bool active = true) {
  using std::sqrt, std::abs;
  const T r2 = x * x + y * y + z * z;
  const T r0 = sqrt(r2);
  const T inv_r0 = T(1) / r0;
  const T v2 = vx * vx + vy * vy + vz * vz;
  const T eta0 = x * vx + y * vy + z * vz;
  const T beta = T(2) * gm * inv_r0 - v2;
  const T zeta0 = gm - beta * r0;
  // The start: w = dt / r0 = X + A X^2 + B X^3 + C X^4 with A = eta0 / (2 r0),
  // B = zeta0 / (6 r0), C = -eta0 beta / (24 r0), inverted by its series.
  const T w = dt * inv_r0;
  const T cA = T(0.5) * eta0 * inv_r0, cB = (T(1) / T(6)) * zeta0 * inv_r0, cC = (T(-1) / T(24)) * eta0 * beta * inv_r0;
  T X = w * (T(1) + w * (-cA + w * ((T(2) * cA * cA - cB) + w * (T(5) * cA * (cB - cA * cA) - cC))));
  for (int it = 0; it < Iterations; ++it) {
    const auto e = universal_lane_terms(X, beta, r0, eta0, zeta0, dt);
    X += T(-2) * e.F * e.F1 / (T(2) * e.F1 * e.F1 - e.F * e.F2);  // Halley
  }
  const auto e = universal_lane_terms(X, beta, r0, eta0, zeta0, dt);
  const T inv_F1 = T(1) / e.F1;
  const T dx = -e.F * inv_F1;
  const bool dx_small = abs(dx) <= T(5.8e-11) * abs(X), arc_short = abs(e.zz) < T(4);
  const bool converged = dx_small & arc_short & (e.F1 > T(0));
  // The G-functions and r at X + dx to first order (dG_n/dX = G_(n-1),
  // dF'/dX = F''); what is left, O(dx^2), is below round-off.
  const T g1 = e.g1 + dx * e.g0, g2 = e.g2 + dx * e.g1;
  const T rn = e.F1 + dx * e.F2;                          // r at the end
  const T inv_rn = inv_F1 * (T(1) - dx * e.F2 * inv_F1);  // 1/r to O(dx^2)
  const T f = T(1) - gm * g2 * inv_r0;
  const T g = r0 * g1 + eta0 * g2;
  const T fdot = -gm * g1 * inv_r0 * inv_rn;
  const T gdot = T(1) - gm * g2 * inv_rn;
  inv_r = inv_rn;
  const T nx = f * x + g * vx, ny = f * y + g * vy, nz = f * z + g * vz;
  const T nvx = fdot * x + gdot * vx, nvy = fdot * y + gdot * vy, nvz = fdot * z + gdot * vz;
  const T check = nx + ny + nz + nvx + nvy + nvz;
  const bool finite = check - check == T(0);  // NOLINT(misc-redundant-expression): false for NaN and infinity
  const bool ok = converged & (gm > T(0)) & (rn > T(0)) & finite & active;
  x = lane_select<Masks>(ok, nx, x), y = lane_select<Masks>(ok, ny, y), z = lane_select<Masks>(ok, nz, z);
  vx = lane_select<Masks>(ok, nvx, vx), vy = lane_select<Masks>(ok, nvy, vy), vz = lane_select<Masks>(ok, nvz, vz);
  return ok;
}

/// Universal-variable G-functions G1, G2, G3 at X for energy parameter beta
/// (G_n = X^n c_n(beta X^2), c_n the Stumpff functions).
template <class T>
struct g_functions {
  T g1, g2, g3;
};

template <class T>
g_functions<T> universal_g(T beta, T X) {
  using std::sqrt, std::sin, std::sinh, std::abs;
  const T z = beta * X * X;
  if (abs(z) < T(1)) {
    // c2 = 1/2! - z/4! + z^2/6! ..., c3 = 1/3! - z/5! + ...; 12 terms give
    // truncation < 1/27! for |z| < 1.
    T c2 = T(0), c3 = T(0);
    T t2 = T(1) / T(2), t3 = T(1) / T(6);
    for (int k = 0; k < 12; ++k) {
      c2 += t2, c3 += t3;
      t2 *= -z / T((2 * k + 3) * (2 * k + 4));
      t3 *= -z / T((2 * k + 4) * (2 * k + 5));
    }
    const T X2 = X * X;
    return {X * (T(1) - z * c3), X2 * c2, X2 * X * c3};
  }
  if (z > T(0)) {
    const T sb = sqrt(beta), yy = sb * X;
    const T sh = sin(T(0.5) * yy);
    return {sin(yy) / sb, T(2) * sh * sh / beta, (yy - sin(yy)) / (beta * sb)};
  }
  const T sb = sqrt(-beta), yy = sb * X;
  const T sh = sinh(T(0.5) * yy);
  return {sinh(yy) / sb, T(2) * sh * sh / -beta, (sinh(yy) - yy) / (-beta * sb)};
}

/// The new state f r + g v, fdot r + gdot v, written only if it is finite
/// and the new radius rn positive; false (state untouched) otherwise.
template <class T>
bool apply_f_and_g(vec3<T>& r, vec3<T>& v, T f, T g, T fdot, T gdot, T rn) {
  const vec3<T> rn_vec = f * r + g * v;
  const vec3<T> vn_vec = fdot * r + gdot * v;
  if (!(rn_vec.allFinite() && vn_vec.allFinite() && rn > T(0))) return false;
  r = rn_vec, v = vn_vec;
  return true;
}

/// A hyperbola entered from far out towards periapsis (|H0| > 1 and dt
/// carrying H towards 0 or past it), by the absolute hyperbolic anomaly; see
/// the header comment. Returns false, with r and v untouched and res
/// unchanged, when the case is not one for this form.
template <class T>
bool drift_hyperbolic_inbound(vec3<T>& r, vec3<T>& v, T dt, T gm, drift_result& res) {
  using std::sqrt, std::abs, std::asinh, std::sinh, std::isfinite;
  const T r0 = r.norm();
  const T beta = T(2) * gm / r0 - v.squaredNorm();  // = -GM/|a|
  if (!(beta < T(0))) return false;
  const T abs_a = gm / -beta;
  const T sqrt_gma = sqrt(gm * abs_a);
  const T n = sqrt_gma / (abs_a * abs_a);  // sqrt(GM / |a|^3)
  const T es0 = r.dot(v) / sqrt_gma;       // e sinh H0
  const T h2 = r.cross(v).squaredNorm();
  const T e = sqrt(T(1) + h2 / (gm * abs_a));  // no cancellation for a hyperbola
  const T e_minus_1 = h2 / (gm * abs_a) / (T(1) + e);
  const T H0 = asinh(es0 / e);
  if (!(abs(H0) > T(1)) || !(H0 * dt < T(0)) || !isfinite(n * dt)) return false;
  if (!(e_minus_1 > T(0))) return false;  // a radial orbit: the universal solver
  // Kepler's equation e sinh H - H = M with M = M0 + n dt, M0 = e sinh H0 - H0
  // from the state's e sinh H0 (hyperbolic_from_mean brackets and solves it).
  const T M = (es0 - H0) + n * dt;
  if (!isfinite(M)) return false;
  const T H = hyperbolic_from_mean(M, e);
  res.used_universal = true;
  // Gauss f and g in the change y = H - H0 (Danby 1988, sec. 6.8), with
  // cosh y - 1 = 2 sinh^2(y/2) and the new radius |a| ((e - 1) + e (cosh H - 1)),
  // both free of cancellation.
  const T y = H - H0;
  const T shy = sinh(y), sh_half = sinh(T(0.5) * y), ch_half_H = sinh(T(0.5) * H);
  const T cosh_y_m1 = T(2) * sh_half * sh_half;
  const T rn = abs_a * (e_minus_1 + T(2) * e * ch_half_H * ch_half_H);
  const T f = T(1) - abs_a / r0 * cosh_y_m1;
  const T g = dt - (shy - y) / n;
  const T fdot = -sqrt_gma * shy / (r0 * rn);
  const T gdot = T(1) - abs_a * cosh_y_m1 / rn;
  if (!apply_f_and_g(r, v, f, g, fdot, gdot, rn)) res.status = drift_status::not_converged;
  return true;
}

/// The universal-variable solver for any conic; see the header comment.
/// One function: a straight-line numerical kernel (the start, the Laguerre
/// iteration inside its bracket, f and g) read best in the order of the
/// algorithm in Danby sec. 6.9.
template <class T>
drift_result drift_universal(vec3<T>& r, vec3<T>& v, T dt, T gm) {
  drift_result hres;
  if (drift_hyperbolic_inbound(r, v, dt, gm, hres)) return hres;
  using std::sqrt, std::abs, std::nearbyint, std::isfinite, std::pow;
  constexpr T eps = std::numeric_limits<T>::epsilon();
  constexpr T pi = std::numbers::pi_v<T>;
  drift_result res;
  res.used_universal = true;
  const T r0 = r.norm();
  const T eta0 = r.dot(v);
  const T beta = T(2) * gm / r0 - v.squaredNorm();
  const T zeta0 = gm - beta * r0;
  T dtr = dt;
  T lo, hi;
  auto F = [&](T X) {
    const auto G = universal_g(beta, X);
    return r0 * X + eta0 * G.g2 + zeta0 * G.g3 - dtr;
  };
  if (beta > T(0)) {
    const T period = T(2) * pi * gm / (beta * sqrt(beta));
    if (isfinite(period) && abs(dt) > T(0.5) * period) dtr = dt - period * nearbyint(dt / period);
    const T x_period = T(2) * pi / sqrt(beta);  // F(x_period) = period - dtr >= 0
    if (isfinite(x_period)) {
      lo = dtr >= T(0) ? T(0) : -x_period;
      hi = dtr >= T(0) ? x_period : T(0);
    } else {
      lo = hi = T(0);
    }
  } else {
    lo = hi = T(0);
  }
  if (dtr == T(0)) return res;
  if (lo == hi) {  // find the far end of the bracket by doubling
    T X = dtr / r0;
    int k = 0;
    for (; k < 2100; ++k) {
      const T Fx = F(X);
      if (dtr > T(0) ? (!isfinite(Fx) || Fx > T(0)) : (!isfinite(Fx) || Fx < T(0))) break;
      X *= T(2);
      ++res.iterations;
    }
    if (k == 2100 || !isfinite(X)) {
      res.status = drift_status::not_converged;
      return res;
    }
    lo = dtr > T(0) ? T(0) : X;
    hi = dtr > T(0) ? X : T(0);
  }
  // Start from dt/r0 (exact for a short step), clipped into the bracket.
  T X = dtr / r0;
  if (!(X > lo && X < hi)) X = T(0.5) * (lo + hi);
  T X_prev = X, X_prev2 = X;
  bool converged = false;
  constexpr T n_lag = T(5);
  for (int it = 0; it < 400; ++it) {
    ++res.iterations;
    const auto G = universal_g(beta, X);
    const T Fx = r0 * X + eta0 * G.g2 + zeta0 * G.g3 - dtr;
    if (!isfinite(Fx)) {  // overflow of sinh/cosh: X is too far out
      (X > T(0) ? hi : lo) = X;
      X = T(0.5) * (lo + hi);
      continue;
    }
    if (Fx == T(0)) {
      converged = true;
      break;
    }
    (Fx > T(0) ? hi : lo) = X;
    const T G0 = T(1) - beta * G.g2;
    const T F1 = r0 + eta0 * G.g1 + zeta0 * G.g2;  // = r > 0
    const T F2 = eta0 * G0 + zeta0 * G.g1;
    const T disc = sqrt(abs((n_lag - T(1)) * (n_lag - T(1)) * F1 * F1 - n_lag * (n_lag - T(1)) * Fx * F2));
    T X_new = X - n_lag * Fx / (F1 + disc);
    if (!(X_new > lo && X_new < hi)) X_new = T(0.5) * (lo + hi);
    const bool tiny = abs(X_new - X) <= T(2) * eps * abs(X_new);
    const bool repeats = X_new == X_prev || X_new == X_prev2;
    X_prev2 = X_prev, X_prev = X;
    X = X_new;
    if (tiny || repeats || hi - lo <= T(2) * eps * (abs(lo) > abs(hi) ? abs(lo) : abs(hi))) {
      converged = true;
      break;
    }
  }
  if (!converged) {
    res.status = drift_status::not_converged;
    return res;
  }
  const auto G = universal_g(beta, X);
  const T rn = r0 + eta0 * G.g1 + zeta0 * G.g2;
  const T f = T(1) - gm * G.g2 / r0;
  const T g = r0 * G.g1 + eta0 * G.g2;
  const T fdot = -gm * G.g1 / (r0 * rn);
  const T gdot = T(1) - gm * G.g2 / rn;
  if (!apply_f_and_g(r, v, f, g, fdot, gdot, rn)) res.status = drift_status::not_converged;
  return res;
}

template <class T>
void check_drift_args(const char* where, T dt, T gm) {
  require_finite(where, "dt", dt);
  check_gm(where, gm);
}

}  // namespace detail

/// Advances (r, v) along the two-body orbit about GM by dt, in place.
///
/// Valid for every conic and any finite dt (forward or backward, any number
/// of periods). Throws invalid_input for GM <= 0, a non-finite or zero-radius
/// state or a non-finite dt. If the solver does not converge the state is
/// left unchanged and the result says drift_status::not_converged.
template <class T>
[[nodiscard]] drift_result kepler_drift(vec3<T>& r, vec3<T>& v, T dt, T GM) {
  // The lane kernel rejects every invalid input (NaN and infinity fail its
  // comparisons, GM <= 0 and r = 0 fail its ellipse test), so the checks that
  // name the bad value run only on the way to the universal solver.
  // (Masks = false: plain selects, cheaper in scalar code, the same values.)
  if (detail::drift_elliptic_lane<detail::elliptic_fast_iterations, false>(r.x(), r.y(), r.z(), v.x(), v.y(), v.z(), GM,
                                                                           dt))
    return {};
  if (detail::drift_elliptic_lane<detail::elliptic_rescue_iterations, false>(r.x(), r.y(), r.z(), v.x(), v.y(), v.z(),
                                                                             GM, dt))
    return {};
  T inv_r;
  if (detail::drift_universal_lane<detail::universal_lane_iterations, false>(r.x(), r.y(), r.z(), v.x(), v.y(), v.z(),
                                                                             GM, dt, inv_r) ||
      detail::drift_universal_lane<detail::universal_rescue_iterations, false>(r.x(), r.y(), r.z(), v.x(), v.y(), v.z(),
                                                                               GM, dt, inv_r)) {
    drift_result res;
    res.used_universal = true;
    return res;
  }
  detail::check_drift_args("kepler_drift", dt, GM);
  detail::check_state("kepler_drift", r, v);
  return detail::drift_universal(r, v, dt, GM);
}

/// Overload for a cartesian_state.
template <class T>
[[nodiscard]] drift_result kepler_drift(cartesian_state<T>& s, T dt, T GM) {
  return kepler_drift(s.r, s.v, dt, GM);
}

/// What a batched drift did.
struct batch_drift_result {
  std::size_t universal = 0;         ///< particles handed to universal variables (vector lanes or the scalar solver)
  std::size_t universal_scalar = 0;  ///< of those, the ones the scalar solver took
  std::vector<std::size_t> failed;   ///< indices left unchanged (not converged)
  bool ok() const noexcept { return failed.empty(); }
};

namespace detail {

/// Lanes per block of the batched drift. Every particle is computed in a
/// block of exactly this many lanes, or, in the batch's last, partial block,
/// in blocks of exactly drift_tail_lanes (the last of them an aligned local
/// copy padded with copies of a real particle), so the compiler emits
/// full-width vector loops with no scalar remainder, both of the same kernel,
/// and a particle's result never depends on where it sits in the batch:
/// reordering particles or splitting the batch across threads gives bitwise
/// the same states.
inline constexpr std::size_t drift_block_lanes = 256;
/// Lanes per block of a batch's last, partial block: whole blocks of this
/// many lanes run in place and only the last is padded, so a short tail
/// costs at most this many lanes less one in padding, not a 256-lane block
/// (32: one iteration of the vectorized loop with AVX-512, two with AVX2).
/// The same kernel, so a lane's result is the same in either block size.
inline constexpr std::size_t drift_tail_lanes = 32;
/// Lanes per block of the passes over lanes gathered from across a batch
/// (the elliptic rescue, the universal-variable lanes and their rescue):
/// small, so that a few slow lanes do not cost a whole 256-lane block, and
/// 32, not 16: GCC 12 ran the 16-lane loop twice as slowly per lane, and
/// Clang's iteration holds 32 lanes with AVX-512 (KEELER_LANE_LOOP). Every
/// gathered lane goes through the same loop, keeping results independent
/// of order.
inline constexpr std::size_t drift_rescue_lanes = 32;

template <class T, std::size_t Lanes = drift_block_lanes>
struct alignas(64) drift_block {
  T x[Lanes], y[Lanes], z[Lanes];
  T vx[Lanes], vy[Lanes], vz[Lanes];
  T gm[Lanes];
};

/// A lane's converged flag. Its width sets how many lanes GCC puts in one
/// iteration of the vectorized loop (the narrowest type in the loop fills a
/// vector): one byte made 32 lanes per iteration with AVX2, eight vectors
/// per variable of the kernel and ~1800 spills to the stack in a body of
/// 3200 instructions; eight bytes made 4 lanes, one vector each, no spills,
/// but a single dependency chain of the whole kernel per iteration with
/// nothing to overlap it; two bytes make 16 lanes, four independent chains
/// and few spills, and were fastest.
using drift_flag = std::uint16_t;

/// Lanes gathered from across a batch for a second vectorized pass, in a
/// block of Lanes (padded with copies of its first lane), with where each
/// came from.
template <class T, std::size_t Lanes>
struct drift_queue {
  static constexpr std::size_t lanes = Lanes;
  drift_block<T, Lanes> blk;
  alignas(64) T inv_r3[Lanes];
  std::size_t index[Lanes];
  drift_flag ok[Lanes];
  std::size_t n = 0;

  bool full() const { return n == Lanes; }
  void push(std::size_t i, T x, T y, T z, T vx, T vy, T vz, T gm) {
    blk.x[n] = x, blk.y[n] = y, blk.z[n] = z, blk.vx[n] = vx, blk.vy[n] = vy, blk.vz[n] = vz, blk.gm[n] = gm;
    index[n++] = i;
  }
  void pad() {
    for (std::size_t k = n; k < Lanes; ++k) {
      blk.x[k] = blk.x[0], blk.y[k] = blk.y[0], blk.z[k] = blk.z[0];
      blk.vx[k] = blk.vx[0], blk.vy[k] = blk.vy[0], blk.vz[k] = blk.vz[0], blk.gm[k] = blk.gm[0];
    }
  }
};

/// A lane's outcome in the vectorized loops: converged, and (from the
/// elliptic kernel) whether the lane is an ellipse with e < 0.7, which
/// decides where a lane the kernel did not finish goes next.
inline constexpr drift_flag lane_done = 1, lane_elliptic = 2;

/// The elliptic kernel (Universal = false), which sets a lane's flag, or the
/// universal-variable one, which takes only lanes whose flag is still 0 (not
/// done, not an ellipse the elliptic kernel can take) and adds lane_done.
template <bool Universal, int Iterations, class T>
[[gnu::always_inline]] inline drift_flag drift_lane(T& x, T& y, T& z, T& vx, T& vy, T& vz, T gm, T dt, T& inv_r,
                                                    drift_flag flag) {
  if constexpr (Universal) {
    const bool done = drift_universal_lane<Iterations>(x, y, z, vx, vy, vz, gm, dt, inv_r, flag == 0);
    return drift_flag(flag | drift_flag(done));
  } else {
    bool elliptic;
    const bool done = drift_elliptic_lane<Iterations>(x, y, z, vx, vy, vz, gm, dt, inv_r, elliptic);
    return drift_flag(drift_flag(done) | drift_flag(drift_flag(elliptic) << 1));
  }
}

/// The vectorized loop over exactly Lanes lanes starting at the given
/// pointers; ok[k] says whether lane k converged (else it is unchanged), and
/// for the universal kernel, which lanes to take (see drift_lane). With
/// inv_r3, also inv_r3[k] = 1/r^3 at the end of lane k (where it converged).
template <bool Universal, int Iterations, std::size_t Lanes, class T, class GmOf>
[[gnu::always_inline]] inline void drift_lanes_here(T* __restrict x, T* __restrict y, T* __restrict z, T* __restrict vx,
                                                    T* __restrict vy, T* __restrict vz, GmOf gm_of, T dt,
                                                    drift_flag* __restrict ok, T* __restrict inv_r3) {
  if (inv_r3) {
    KEELER_LANE_LOOP
    for (std::size_t k = 0; k < Lanes; ++k) {  // vectorizes: drift lanes with 1/r^3 (tests/vectorize)
      T ir;
      const drift_flag was = Universal ? ok[k] : drift_flag(0);  // the elliptic pass sets the flags
      ok[k] = drift_lane<Universal, Iterations>(x[k], y[k], z[k], vx[k], vy[k], vz[k], gm_of(k), dt, ir, was);
      // A lane another pass finished keeps its 1/r^3.
      inv_r3[k] = lane_select(Universal && (was & lane_done), inv_r3[k], ir * ir * ir);
    }
  } else {
    KEELER_LANE_LOOP
    for (std::size_t k = 0; k < Lanes; ++k) {  // vectorizes: drift lanes (tests/vectorize)
      T ir;
      const drift_flag was = Universal ? ok[k] : drift_flag(0);
      ok[k] = drift_lane<Universal, Iterations>(x[k], y[k], z[k], vx[k], vy[k], vz[k], gm_of(k), dt, ir, was);
    }
  }
}

/// drift_lanes_here compiled for the CPU's instruction set (instruction_set.hpp).
template <int Iterations, std::size_t Lanes, bool Universal = false, class T, class GmOf>
void drift_lanes(T* x, T* y, T* z, T* vx, T* vy, T* vz, GmOf gm_of, T dt, drift_flag* ok, T* inv_r3) {
  dispatch([&] { drift_lanes_here<Universal, Iterations, Lanes>(x, y, z, vx, vy, vz, gm_of, dt, ok, inv_r3); });
}

/// What m lanes' flags say together: every lane done, and how many lanes
/// the universal-variable kernel must take (flag 0: not done, not an ellipse
/// the elliptic kernel takes), by one vectorized pass over the flags.
struct block_outcome {
  bool all_done;
  std::size_t universal;
};
inline block_outcome block_flags(std::size_t m, const drift_flag* __restrict ok) {
  drift_flag all = lane_done, universal = 0;  // m <= 256 lanes: a count of two bytes
  dispatch([&] {
    drift_flag a = lane_done, u = 0;
    for (std::size_t k = 0; k < m; ++k)  // vectorizes: drift flags (tests/vectorize)
      a &= ok[k], u = drift_flag(u + drift_flag(ok[k] == 0));
    all = a, universal = u;
  });
  return {(all & lane_done) != 0, universal};
}

/// Whether a lane may be bound: false only where r v^2 >= 2.01 GM, i.e.
/// r^2 v^4 >= 4.04 GM^2 (no square root, no division), which is far enough
/// from the parabola (r v^2 = 2 GM) that the elliptic kernel, whose
/// rounding errs by a few ulp, surely rejects the lane as unbound. So a
/// block none of whose lanes may be bound gives the same results without
/// the elliptic kernel as with it.
template <class T>
[[gnu::always_inline]] inline bool maybe_bound(T x, T y, T z, T vx, T vy, T vz, T gm) {
  const T r2 = x * x + y * y + z * z, v2 = vx * vx + vy * vy + vz * vz;
  return !(r2 * (v2 * v2) >= T(4.04) * (gm * gm));  // NaN: maybe (the kernel rejects it either way)
}
template <std::size_t Lanes, class T, class GmOf>
[[gnu::always_inline]] inline bool any_maybe_bound_here(const T* __restrict x, const T* __restrict y,
                                                        const T* __restrict z, const T* __restrict vx,
                                                        const T* __restrict vy, const T* __restrict vz, GmOf gm_of) {
  unsigned any = 0;
  for (std::size_t k = 0; k < Lanes; ++k)  // vectorizes: bound check (tests/vectorize)
    any |= unsigned(maybe_bound(x[k], y[k], z[k], vx[k], vy[k], vz[k], gm_of(k)));
  return any != 0;
}
template <std::size_t Lanes, class T, class GmOf>
bool any_maybe_bound(const T* x, const T* y, const T* z, const T* vx, const T* vy, const T* vz, GmOf gm_of) {
  bool any = true;
  dispatch([&] { any = any_maybe_bound_here<Lanes>(x, y, z, vx, vy, vz, gm_of); });
  return any;
}

/// 1/|r|^3 of a position, as a kick's central term computes it (for the
/// lanes the elliptic kernel did not finish).
template <class T>
T inverse_cube_radius(T x, T y, T z) {
  const T r2 = x * x + y * y + z * z;
  return T(1) / (r2 * std::sqrt(r2));
}

/// The batched drift over [first, last) with gm_of(i) the central GM of
/// particle i (the same for all, or one per particle for radiation). With
/// inv_r3 (indexed like the batch), inv_r3[i] = 1/r^3 at particle i's new
/// position (the Wisdom-Holman kick's Kepler term): from the elliptic
/// kernel's own 1/r where it finished the lane, else 1/|r|^3 of the
/// position it ends at (the universal solver's, or the unchanged one of a
/// failed solve).
template <class T, class GmOf>
batch_drift_result kepler_drift_range(particle_batch<T>& batch, std::size_t first, std::size_t last, T dt, GmOf gm_of,
                                      T* inv_r3 = nullptr) {
  const bool cube = inv_r3 != nullptr;
  batch_drift_result out;
  T* px = batch.x();
  T* py = batch.y();
  T* pz = batch.z();
  T* pvx = batch.vx();
  T* pvy = batch.vy();
  T* pvz = batch.vz();
  drift_flag ok[drift_block_lanes];
  // Lanes the fast pass leaves, gathered across blocks: ellipses with
  // e < 0.7 for the elliptic kernel's rescue pass, the rest (and what the
  // rescue leaves) for the universal-variable lanes, what those leave for
  // their rescue pass (three Halley steps) and what that leaves for the
  // scalar solver.
  drift_queue<T, drift_rescue_lanes> rescue;
  drift_queue<T, drift_rescue_lanes> universal_lanes, universal_rescue;

  auto scalar_universal = [&](std::size_t i) {
    vec3<T> r(px[i], py[i], pz[i]), v(pvx[i], pvy[i], pvz[i]);
    drift_result res;
    try {
      check_gm("kepler_drift (batch)", gm_of(i));
      check_state("kepler_drift (batch)", r, v);
      res = drift_universal(r, v, dt, gm_of(i));
    } catch (const invalid_input& err) {
      throw invalid_input(std::string(err.what()) + " (particle index " + std::to_string(i) + ", id " +
                          std::to_string(batch.id(i)) + ")");
    }
    ++out.universal_scalar;
    if (!res.ok())
      out.failed.push_back(i);  // r and v are unchanged
    else
      px[i] = r.x(), py[i] = r.y(), pz[i] = r.z(), pvx[i] = v.x(), pvy[i] = v.y(), pvz[i] = v.z();
    if (cube) inv_r3[i] = inverse_cube_radius(px[i], py[i], pz[i]);
  };
  // Runs a queue's lanes; `left` takes each lane the kernel did not finish.
  auto run_queue = [&]<bool Universal, int Iterations>(auto& q, auto left) {
    q.pad();
    std::fill(q.ok, q.ok + q.lanes, drift_flag(0));  // every lane for the universal kernel
    const T* g = q.blk.gm;
    drift_lanes<Iterations, std::remove_reference_t<decltype(q)>::lanes, Universal>(
        q.blk.x, q.blk.y, q.blk.z, q.blk.vx, q.blk.vy, q.blk.vz, [g](std::size_t k) { return g[k]; }, dt, q.ok,
        cube ? q.inv_r3 : nullptr);
    const std::size_t n = q.n;
    q.n = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = q.index[k];
      if (!(q.ok[k] & lane_done)) {
        left(i);
        continue;
      }
      px[i] = q.blk.x[k], py[i] = q.blk.y[k], pz[i] = q.blk.z[k];
      pvx[i] = q.blk.vx[k], pvy[i] = q.blk.vy[k], pvz[i] = q.blk.vz[k];
      if (cube) inv_r3[i] = q.inv_r3[k];
    }
  };
  auto run_universal_rescue = [&] {
    run_queue.template operator()<true, universal_rescue_iterations>(universal_rescue, scalar_universal);
  };
  auto to_universal_rescue = [&](std::size_t i) {
    universal_rescue.push(i, px[i], py[i], pz[i], pvx[i], pvy[i], pvz[i], gm_of(i));
    if (universal_rescue.full()) run_universal_rescue();
  };
  auto run_universal_lanes = [&] {
    out.universal += universal_lanes.n;
    run_queue.template operator()<true, universal_lane_iterations>(universal_lanes, to_universal_rescue);
  };
  auto to_universal = [&](std::size_t i) {
    universal_lanes.push(i, px[i], py[i], pz[i], pvx[i], pvy[i], pvz[i], gm_of(i));
    if (universal_lanes.full()) run_universal_lanes();
  };
  auto run_rescue = [&] { run_queue.template operator()<false, elliptic_rescue_iterations>(rescue, to_universal); };

  for (std::size_t b = first; b < last; b += drift_block_lanes) {
    const std::size_t m = (last - b < drift_block_lanes) ? last - b : drift_block_lanes;
    if (m == drift_block_lanes) {  // a full block: in place
      const auto gm_block = [&](std::size_t k) { return gm_of(b + k); };
      // A block of unbound particles (its first one unbound, then all of
      // them) skips the elliptic kernel, which would reject every lane.
      if (!maybe_bound(px[b], py[b], pz[b], pvx[b], pvy[b], pvz[b], gm_of(b)) &&
          !any_maybe_bound<drift_block_lanes>(px + b, py + b, pz + b, pvx + b, pvy + b, pvz + b, gm_block)) {
        std::fill(ok, ok + m, drift_flag(0));
      } else {
        drift_lanes<elliptic_fast_iterations, drift_block_lanes>(px + b, py + b, pz + b, pvx + b, pvy + b, pvz + b,
                                                                 gm_block, dt, ok, cube ? inv_r3 + b : nullptr);
      }
    } else {  // the last, partial block: tail blocks in place, the last through a padded local copy
      std::size_t d = 0;
      for (; d + drift_tail_lanes <= m; d += drift_tail_lanes) {
        const std::size_t c = b + d;
        drift_lanes<elliptic_fast_iterations, drift_tail_lanes>(
            px + c, py + c, pz + c, pvx + c, pvy + c, pvz + c, [&](std::size_t k) { return gm_of(c + k); }, dt, ok + d,
            cube ? inv_r3 + c : nullptr);
      }
      if (d < m) {
        const std::size_t c = b + d, mt = m - d;
        drift_block<T, drift_tail_lanes> blk;
        for (std::size_t k = 0; k < drift_tail_lanes; ++k) {
          const std::size_t i = c + (k < mt ? k : 0);  // pad with a real particle
          blk.x[k] = px[i], blk.y[k] = py[i], blk.z[k] = pz[i];
          blk.vx[k] = pvx[i], blk.vy[k] = pvy[i], blk.vz[k] = pvz[i];
          blk.gm[k] = gm_of(i);
        }
        const T* g = blk.gm;
        alignas(64) T block_inv_r3[drift_tail_lanes];
        drift_lanes<elliptic_fast_iterations, drift_tail_lanes>(
            blk.x, blk.y, blk.z, blk.vx, blk.vy, blk.vz, [g](std::size_t k) { return g[k]; }, dt, ok + d,
            cube ? block_inv_r3 : nullptr);
        for (std::size_t k = 0; k < mt; ++k) {
          px[c + k] = blk.x[k], py[c + k] = blk.y[k], pz[c + k] = blk.z[k];
          pvx[c + k] = blk.vx[k], pvy[c + k] = blk.vy[k], pvz[c + k] = blk.vz[k];
          if (cube) inv_r3[c + k] = block_inv_r3[k];
        }
      }
    }
    // Usually every lane of a block converged: one vectorized pass over the
    // flags says so, and the lane-by-lane scan (a branch per particle)
    // runs only for a block that has a lane to finish. A block where a
    // quarter or more of the lanes are for the universal-variable kernel
    // (unbound, e >= 0.7) runs it in place, over the whole block, which is
    // cheaper than gathering them: copying lanes out of a vector register
    // and back costs about what the kernel does. A lane's result is the
    // same either way (the same kernel on the same values).
    const block_outcome outcome = block_flags(m, ok);
    if (outcome.all_done) continue;
    const bool in_place = m == drift_block_lanes && outcome.universal >= drift_block_lanes / 4;
    if (in_place) {
      out.universal += outcome.universal;
      drift_lanes<universal_lane_iterations, drift_block_lanes, true>(
          px + b, py + b, pz + b, pvx + b, pvy + b, pvz + b, [&](std::size_t k) { return gm_of(b + k); }, dt, ok,
          cube ? inv_r3 + b : nullptr);
    }
    for (std::size_t k = 0; k < m; ++k) {
      if (ok[k] & lane_done) continue;
      const std::size_t i = b + k;  // unchanged by the passes so far
      if (ok[k] & lane_elliptic) {
        rescue.push(i, px[i], py[i], pz[i], pvx[i], pvy[i], pvz[i], gm_of(i));
        if (rescue.full()) run_rescue();
      } else if (in_place) {
        to_universal_rescue(i);  // the universal lanes ran in place and left it
      } else {
        to_universal(i);
      }
    }
  }
  if (rescue.n > 0) run_rescue();
  if (universal_lanes.n > 0) run_universal_lanes();
  if (universal_rescue.n > 0) run_universal_rescue();
  std::sort(out.failed.begin(), out.failed.end());
  return out;
}

}  // namespace detail

/// Advances every particle of the batch [first, last) about one central GM.
///
/// The elliptic kernel runs vectorized over particles; particles it cannot
/// finish (hyperbolic, near-parabolic, or slow to converge) are re-solved one
/// by one with the universal-variable solver. Particles whose solve fails are
/// left unchanged and listed in the result. Throws invalid_input (naming the
/// particle's index and id) for a non-finite state.
template <class T>
batch_drift_result kepler_drift(particle_batch<T>& batch, std::size_t first, std::size_t last, T dt, T GM) {
  detail::check_drift_args("kepler_drift (batch)", dt, GM);
  detail::require(first <= last && last <= batch.size(), "kepler_drift (batch)", "last", last,
                  "must satisfy first <= last <= batch.size()");
  return detail::kepler_drift_range(batch, first, last, dt, [GM](std::size_t) { return GM; });
}

/// Advances the whole batch about one central GM.
template <class T>
batch_drift_result kepler_drift(particle_batch<T>& batch, T dt, T GM) {
  return kepler_drift(batch, 0, batch.size(), dt, GM);
}

/// Advances the whole batch, particle i about its own gm[i] (e.g. the
/// radiation-reduced GM (1 - beta) of a dust grain). gm.size() == batch.size().
template <class T>
batch_drift_result kepler_drift(particle_batch<T>& batch, T dt, std::span<const T> gm) {
  detail::require_finite("kepler_drift (batch)", "dt", dt);
  detail::require(gm.size() == batch.size(), "kepler_drift (batch)", "gm.size()", gm.size(), "must equal batch.size()");
  const T* g = gm.data();
  return detail::kepler_drift_range(batch, 0, batch.size(), dt, [g](std::size_t i) { return g[i]; });
}

KEELER_NAMESPACE_END
