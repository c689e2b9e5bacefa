// keeler/disk/wire_binning.hpp — orbits spread into "wires" and binned on an
// eccentric grid, giving a surface-density profile (Chiang et al. 2009,
// Step 3).
//
// Each bound orbit is cut into n segments uniform in true anomaly (the paper
// uses 1000). Segment k spans [f_k, f_{k+1}], f_k = 2 pi k / n; its weight is
// the fraction of the period spent on it,
//   w_k = (1/2 pi) Int_{f_k}^{f_{k+1}} dM/df df,
//   dM/df = (1 - e^2)^(3/2) / (1 + e cos f)^2   (from r^2 df/dt = h, n a^2 sqrt(1 - e^2) = h),
// by Simpson's rule on the segment (relative error ~(2 pi / n)^4 e / (1 - e)^4;
// the sum over the orbit is the composite rule of a smooth periodic function,
// exact to round-off, so the weights of an orbit sum to 1). The segment sits
// at its middle true anomaly; its (x, y) (the projection on the reference
// plane of the 3-D orbit) falls in one annulus of the grid, which receives
// the weight. Dividing each annulus's sum by its area gives N(a). Unbound
// orbits (e >= 1) have no wire: they are counted and skipped.
//
// The cosines and sines of the segment angles are the same for every orbit
// and are tabulated once; per orbit, the weights, positions and grid bins
// are computed in loops over segments that the compiler vectorizes, and only
// the final scatter into the histogram is scalar (docs/disk.md has the
// speed: ns per segment in BM_wire_binning).
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/elements.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/instruction_set.hpp>
#include <keeler/core/particle_batch.hpp>
#include <keeler/disk/eccentric_grid.hpp>
#include <keeler/disk/grains.hpp>
#include <keeler/disk/optical_depth.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <span>
#include <vector>

KEELER_NAMESPACE_BEGIN

namespace detail {

/// The angles every wire of n segments is cut at: cos f at the segment
/// boundaries f_k = 2 pi k / n (k = 0..n) and cos f, sin f at their middles
/// (tabulated once, shared by every orbit).
template <class T>
struct wire_angles {
  std::size_t n;
  std::vector<T> cos_b, cos_m, sin_m;

  explicit wire_angles(std::size_t segments) : n(segments), cos_b(segments + 1), cos_m(segments), sin_m(segments) {
    constexpr T two_pi = T(2) * std::numbers::pi_v<T>;
    for (std::size_t k = 0; k <= n; ++k) cos_b[k] = std::cos(two_pi * T(k) / T(n));
    for (std::size_t k = 0; k < n; ++k) {
      cos_m[k] = std::cos(two_pi * (T(k) + T(0.5)) / T(n));
      sin_m[k] = std::sin(two_pi * (T(k) + T(0.5)) / T(n));
    }
  }
};

/// Simpson's rule for the time fractions of an orbit of eccentricity e on
/// its segments: fills g_b[k] = (1 + e cos f_k)^-2 at the boundaries and
/// returns c, with which segment k's weight is
///   w_k = c (g_b[k] + 4 d_k^2 + g_b[k + 1]),  d_k = 1 / (1 + e cos f_mid,k)
/// (c = (1 - e^2)^(3/2) / (2 pi) * (2 pi / n) / 6; see the header comment).
template <class T>
T wire_weight_terms(const wire_angles<T>& angles, T e, T* __restrict g_b) {
  constexpr T two_pi = T(2) * std::numbers::pi_v<T>;
  const T s = std::sqrt((T(1) - e) * (T(1) + e));
  for (std::size_t k = 0; k <= angles.n; ++k) {
    const T d = T(1) / (T(1) + e * angles.cos_b[k]);
    g_b[k] = d * d;
  }
  return s * s * s / two_pi * (two_pi / T(angles.n)) / T(6);
}

/// The per-segment loop of wire_binner (restrict parameters, so that it
/// vectorizes): weight by Simpson's rule, position at the middle true
/// anomaly, and the grid bin (-1 outside).
template <class T>
void wire_segments_kernel(std::size_t n, const T* __restrict cm, const T* __restrict sm, const T* __restrict gb, T e,
                          T p, T c, T px, T py, T qx, T qy, T ge, T gc, T gs, T ginv, T a0, T inv_da, T nb,
                          T* __restrict xs, T* __restrict ys, T* __restrict ws, std::int32_t* __restrict bins) {
  for (std::size_t k = 0; k < n; ++k) {
    const T d = T(1) / (T(1) + e * cm[k]);
    ws[k] = c * (gb[k] + T(4) * d * d + gb[k + 1]);
    const T r = p * d;
    const T x = r * (cm[k] * px + sm[k] * qx), y = r * (cm[k] * py + sm[k] * qy);
    xs[k] = x, ys[k] = y;
    const T ag = (std::sqrt(x * x + y * y) + ge * (x * gc + y * gs)) * ginv;
    const T u = (ag - a0) * inv_da;
    const bool inside = (u >= T(0)) & (u < nb);
    bins[k] = inside ? std::int32_t(u) : std::int32_t(-1);
  }
}

}  // namespace detail

/// One orbit's wire: segment positions in the reference plane and weights.
template <class T = double>
struct wire {
  std::vector<T> x, y, weight;
};

/// Accumulates wires of orbits on an eccentric grid (see the header comment).
template <class T = double>
class wire_binner {
 public:
  explicit wire_binner(eccentric_grid<T> grid, std::size_t segments = 1000)
      : grid_(std::move(grid)), n_(checked_segments(segments)), angles_(n_) {
    g_b_.resize(n_ + 1);
    x_.resize(n_), y_.resize(n_), w_.resize(n_);
    bin_.resize(n_);
    sums_.assign(grid_.size(), T(0));
  }

  const eccentric_grid<T>& grid() const noexcept { return grid_; }
  std::size_t segments() const noexcept { return n_; }

  /// Adds the wire of an orbit, scaled by weight; returns false (and counts
  /// it) for an unbound orbit. Only a, e, inc, Omega, omega are used.
  bool add(const orbital_elements<T>& el, T weight = T(1)) {
    detail::require_finite("wire_binner::add", "e", el.e);
    detail::require(el.e >= T(0), "wire_binner::add", "e", el.e, "must be >= 0");
    if (!(el.e < T(1))) {
      ++unbound_;
      return false;
    }
    detail::require(el.a > T(0), "wire_binner::add", "a", el.a, "must be > 0 for an ellipse");
    compute(el);
    const T* __restrict w = w_.data();
    const std::int32_t* __restrict bin = bin_.data();
    for (std::size_t k = 0; k < n_; ++k) {
      if (bin[k] >= 0)
        sums_[std::size_t(bin[k])] += weight * w[k];
      else
        outside_ += weight * w[k];
    }
    ++bound_;
    return true;
  }

  /// The wire of an orbit without binning it (for inspection and tests).
  wire<T> segments_of(const orbital_elements<T>& el) {
    detail::require(el.e >= T(0) && el.e < T(1), "wire_binner::segments_of", "e", el.e,
                    "must satisfy 0 <= e < 1 (a bound orbit)");
    compute(el);
    return {x_, y_, w_};
  }

  /// Adds the wire of every particle of a batch, each orbit referred to
  /// G M_star (1 - beta) with the particle's own beta (grain_elements);
  /// returns how many were bound. A batch of grains of many sizes bins as
  /// the sum of its one-beta parts.
  std::size_t add(const particle_batch<T>& particles, T gm_star, T weight = T(1)) {
    std::size_t bound = 0;
    for (std::size_t i = 0; i < particles.size(); ++i) bound += add(grain_elements(particles, i, gm_star), weight);
    return bound;
  }

  /// Summed weights per annulus.
  const std::vector<T>& weights() const noexcept { return sums_; }
  /// Surface density N(a_i): weights / annulus area (orbits per au^2).
  std::vector<T> surface_density() const {
    std::vector<T> out(sums_.size());
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = sums_[i] / grid_.area(i);
    return out;
  }
  std::size_t bound_orbits() const noexcept { return bound_; }
  std::size_t unbound_orbits() const noexcept { return unbound_; }
  /// Weight of segments that fell outside the grid.
  T weight_outside() const noexcept { return outside_; }

 private:
  // Fills x_, y_, w_, bin_ for one bound orbit (vectorized loops).
  static std::size_t checked_segments(std::size_t segments) {
    detail::require(segments >= 4, "wire_binner", "segments", segments, "must be >= 4");
    return segments;
  }

  void compute(const orbital_elements<T>& el) {
    const T e = el.e, p = el.a * (T(1) - e) * (T(1) + e);
    // Perifocal unit vectors P (to periapsis) and Q, reference-plane components.
    const perifocal_basis<T> pq(el);
    const T px = pq.P.x(), py = pq.P.y(), qx = pq.Q.x(), qy = pq.Q.y();
    detail::dispatch([&] {  // compiled for the CPU's instruction set (core/instruction_set.hpp)
      const T c = detail::wire_weight_terms(angles_, e, g_b_.data());
      detail::wire_segments_kernel(n_, angles_.cos_m.data(), angles_.sin_m.data(), g_b_.data(), e, p, c, px, py, qx, qy,
                                   grid_.eccentricity(), grid_.cos_varpi(), grid_.sin_varpi(), grid_.inv_one_minus_e2(),
                                   grid_.a_min(), T(1) / grid_.da(), T(grid_.size()), x_.data(), y_.data(), w_.data(),
                                   bin_.data());
    });
  }

  eccentric_grid<T> grid_;
  std::size_t n_;
  detail::wire_angles<T> angles_;
  std::vector<T> g_b_, x_, y_, w_;
  std::vector<std::int32_t> bin_;
  std::vector<T> sums_;
  std::size_t bound_ = 0, unbound_ = 0;
  T outside_ = T(0);
};

/// The wires of a batch of grains of several beta, one surface-density
/// profile per distinct beta in increasing order (each orbit referred to
/// G M_star (1 - beta)): the input of optical_depth (eq. linearcombo).
template <class T>
std::vector<beta_profile<T>> beta_profiles(const eccentric_grid<T>& grid, const particle_batch<T>& grains, T gm_star,
                                           std::size_t segments = 1000) {
  std::vector<T> betas(grains.beta(), grains.beta() + grains.size());
  std::sort(betas.begin(), betas.end());
  betas.erase(std::unique(betas.begin(), betas.end()), betas.end());
  std::vector<beta_profile<T>> out;
  for (const T beta : betas) {
    wire_binner<T> wb(grid, segments);
    for (std::size_t i = 0; i < grains.size(); ++i)
      if (grains.beta()[i] == beta) wb.add(grain_elements(grains, i, gm_star));
    out.push_back({beta, wb.surface_density()});
  }
  return out;
}

/// Surface density from particle positions alone (the "snapshot" the paper
/// avoided as too noisy): counts per annulus / area / number of particles,
/// so that it is comparable with wire_binner::surface_density() / orbits.
template <class T>
std::vector<T> snapshot_surface_density(const eccentric_grid<T>& grid, std::span<const T> x, std::span<const T> y) {
  detail::require(x.size() == y.size(), "snapshot_surface_density", "y.size()", y.size(), "must equal x.size()");
  std::vector<T> out(grid.size(), T(0));
  for (std::size_t i = 0; i < x.size(); ++i) {
    const long b = grid.bin(x[i], y[i]);
    if (b >= 0) out[std::size_t(b)] += T(1);
  }
  const T inv_n = x.empty() ? T(0) : T(1) / T(x.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] *= inv_n / grid.area(i);
  return out;
}

KEELER_NAMESPACE_END
