// keeler/observe/scattered_light.hpp — model scattered-light images of a
// disk of grains on known orbits, and a Gaussian point-spread function.
//
// Each orbit is a wire, as in disk/wire_binning.hpp: n segments uniform in
// true anomaly, segment k weighted by the fraction w_k of the period spent
// on it and placed at its middle true anomaly, now in 3-D (the inclination
// gives the disk its thickness). A grain of geometric cross-section sigma
// at distance r from a star of luminosity L intercepts sigma L / (4 pi r^2)
// and, with albedo A and phase function p (per steradian, integrating to
// 1), sends A sigma L p(theta) / (4 pi r^2) per steradian toward the
// observer; at distance D from both, the ratio to the star's own flux
// L / (4 pi D^2) is
//   F / F_star = A sigma w_k p(cos theta) / r^2,   cos theta = toward / r,
// independent of D (sigma and r in the same unit; keeler's is au). The
// renderer sums it, for A = 1, over the segments that fall in each pixel:
// an image is in units of the star's flux per pixel for unit albedo (scale
// it by the albedo; divide by the pixel's solid angle for a surface
// brightness). The disk is optically thin (no shadowing, single scattering).
//
// A segment's light is shared between the four pixels about its position
// by bilinear weights (cloud-in-cell), so that an image is smooth at the
// pixel scale and a segment's flux is conserved; what falls off the grid is
// counted in flux_outside(). Positions, weights and fluxes are computed in
// a loop over segments that the compiler vectorizes (phase functions are
// inline and branch-free); only the deposit into the image is scalar.
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/elements.hpp>
#include <keeler/core/error.hpp>
#include <keeler/disk/wire_binning.hpp>
#include <keeler/observe/phase_function.hpp>
#include <keeler/observe/sky_view.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

KEELER_NAMESPACE_BEGIN

namespace detail {

/// The sky positions (pixel column, row) and fluxes of one orbit's
/// segments (see the header comment); restrict parameters so that it
/// vectorizes. pq holds P then Q (3 each), rows the projection's east,
/// north and toward rows (3 each).
template <class T, class Phase>
void scattered_segments_kernel(std::size_t n, const T* __restrict cm, const T* __restrict sm, const T* __restrict gb,
                               T e, T p, T c, const T (&pq)[6], const T (&rows)[9], T cx, T cy, T au_per_pixel, T sigma,
                               const Phase& phase, T* __restrict cols, T* __restrict rws, T* __restrict flux) {
  const T inv_pixel = T(1) / au_per_pixel;
  // The perifocal vectors in sky coordinates: (east, north, toward) of P and Q.
  const T pe = rows[0] * pq[0] + rows[1] * pq[1] + rows[2] * pq[2];
  const T pn = rows[3] * pq[0] + rows[4] * pq[1] + rows[5] * pq[2];
  const T pt = rows[6] * pq[0] + rows[7] * pq[1] + rows[8] * pq[2];
  const T qe = rows[0] * pq[3] + rows[1] * pq[4] + rows[2] * pq[5];
  const T qn = rows[3] * pq[3] + rows[4] * pq[4] + rows[5] * pq[5];
  const T qt = rows[6] * pq[3] + rows[7] * pq[4] + rows[8] * pq[5];
  for (std::size_t k = 0; k < n; ++k) {
    const T d = T(1) / (T(1) + e * cm[k]);
    const T w = c * (gb[k] + T(4) * d * d + gb[k + 1]);
    const T r = p * d;
    const T east = r * (cm[k] * pe + sm[k] * qe), north = r * (cm[k] * pn + sm[k] * qn);
    const T mu = cm[k] * pt + sm[k] * qt;  // toward / r
    cols[k] = cx - east * inv_pixel;
    rws[k] = cy + north * inv_pixel;
    flux[k] = sigma * w * phase(mu) / (r * r);
  }
}

}  // namespace detail

/// Renders orbits of grains into a sky image (see the header comment).
/// Phase is any phase_function; one renderer makes one image.
template <class T = double, phase_function<T> Phase = henyey_greenstein<T>>
class scattered_light_renderer {
 public:
  scattered_light_renderer(const sky_view<T>& view, const sky_grid<T>& grid, Phase phase, std::size_t segments = 1000)
      : projection_(view), image_(grid), phase_(std::move(phase)), n_(checked_segments(segments)), angles_(n_) {
    g_b_.resize(n_ + 1);
    col_.resize(n_), row_.resize(n_), flux_.resize(n_);
    for (int j = 0; j < 3; ++j) {
      rows_[j] = projection_.east_row()[j];
      rows_[3 + j] = projection_.north_row()[j];
      rows_[6 + j] = projection_.toward_row()[j];
    }
  }

  /// Adds the light of grains of total geometric cross-section sigma (au^2)
  /// spread along a bound orbit (a, e, inc, Omega, omega; au, rad). Returns
  /// false, and counts it, for an unbound orbit (e >= 1), which has no wire.
  bool add(const orbital_elements<T>& el, T cross_section) {
    constexpr const char* where = "scattered_light_renderer::add";
    detail::require_finite(where, "e", el.e);
    detail::require(el.e >= T(0), where, "e", el.e, "must be >= 0");
    detail::require_finite(where, "cross_section", cross_section);
    detail::require(cross_section >= T(0), where, "cross_section", cross_section, "must be >= 0");
    if (!(el.e < T(1))) {
      ++unbound_;
      return false;
    }
    detail::require(el.a > T(0), where, "a", el.a, "must be > 0 for an ellipse");
    segments(el, cross_section);
    deposit();
    ++bound_;
    return true;
  }

  const sky_image<T>& image() const noexcept { return image_; }
  const sky_projection<T>& projection() const noexcept { return projection_; }
  const Phase& phase() const noexcept { return phase_; }
  /// Flux of the segments (or the parts of their bilinear footprint) that
  /// fell outside the grid.
  T flux_outside() const noexcept { return outside_; }
  std::size_t bound_orbits() const noexcept { return bound_; }
  std::size_t unbound_orbits() const noexcept { return unbound_; }
  std::size_t segments() const noexcept { return n_; }

 private:
  static std::size_t checked_segments(std::size_t segments) {
    detail::require(segments >= 4, "scattered_light_renderer", "segments", segments, "must be >= 4");
    return segments;
  }

  void segments(const orbital_elements<T>& el, T sigma) {
    const T e = el.e, p = el.a * (T(1) - e) * (T(1) + e);
    const perifocal_basis<T> basis(el);
    const T pq[6] = {basis.P.x(), basis.P.y(), basis.P.z(), basis.Q.x(), basis.Q.y(), basis.Q.z()};
    const sky_grid<T>& g = image_.grid;
    const T au_per_pixel = g.scale * projection_.view().distance_pc;  // 1 arcsec at 1 pc is 1 au
    detail::dispatch([&] {  // compiled for the CPU's instruction set (core/instruction_set.hpp)
      const T c = detail::wire_weight_terms(angles_, e, g_b_.data());
      detail::scattered_segments_kernel(n_, angles_.cos_m.data(), angles_.sin_m.data(), g_b_.data(), e, p, c, pq, rows_,
                                        g.centre_x(), g.centre_y(), au_per_pixel, sigma, phase_, col_.data(),
                                        row_.data(), flux_.data());
    });
  }

  // Bilinear (cloud-in-cell) deposit of each segment into its four pixels.
  void deposit() {
    const auto nx = static_cast<long>(image_.grid.nx), ny = static_cast<long>(image_.grid.ny);
    for (std::size_t k = 0; k < n_; ++k) {
      const T fc = std::floor(col_[k]), fr = std::floor(row_[k]);
      const T tx = col_[k] - fc, ty = row_[k] - fr;
      if (!(fc >= T(-1) && fc < T(nx) && fr >= T(-1) && fr < T(ny))) {  // wholly off the grid (or NaN)
        outside_ += flux_[k];
        continue;
      }
      const long i = static_cast<long>(fc), j = static_cast<long>(fr);
      put(i, j, nx, ny, flux_[k] * (T(1) - tx) * (T(1) - ty));
      put(i + 1, j, nx, ny, flux_[k] * tx * (T(1) - ty));
      put(i, j + 1, nx, ny, flux_[k] * (T(1) - tx) * ty);
      put(i + 1, j + 1, nx, ny, flux_[k] * tx * ty);
    }
  }
  void put(long i, long j, long nx, long ny, T f) {
    if (i >= 0 && i < nx && j >= 0 && j < ny)
      image_.pixels[std::size_t(j * nx + i)] += f;
    else
      outside_ += f;
  }

  sky_projection<T> projection_;
  sky_image<T> image_;
  Phase phase_;
  std::size_t n_;
  detail::wire_angles<T> angles_;
  T rows_[9] = {};
  std::vector<T> g_b_, col_, row_, flux_;
  std::size_t bound_ = 0, unbound_ = 0;
  T outside_ = T(0);
};

/// An image convolved with a circular Gaussian point-spread function of
/// full width at half maximum fwhm (arcsec), separably (rows, then
/// columns), the kernel sampled at pixel centres out to 4 sigma and
/// normalized to sum 1. Beyond the image's edges it is zero: flux within 4
/// sigma of an edge partly leaves the image, elsewhere it is conserved.
template <class T>
sky_image<T> convolve_gaussian_psf(const sky_image<T>& in, T fwhm_arcsec) {
  constexpr const char* where = "convolve_gaussian_psf";
  detail::require_finite(where, "fwhm_arcsec", fwhm_arcsec);
  detail::require(fwhm_arcsec > T(0), where, "fwhm_arcsec", fwhm_arcsec, "must be > 0");
  const T sigma = fwhm_arcsec / in.grid.scale / std::sqrt(T(8) * std::log(T(2)));  // pixels
  const auto radius = static_cast<long>(std::ceil(T(4) * sigma));
  detail::require(radius <= 4096, where, "fwhm_arcsec / scale", fwhm_arcsec / in.grid.scale,
                  "must be below 2000 pixels (the kernel's half width is 4 sigma)");
  std::vector<T> kernel(std::size_t(2 * radius + 1));
  T sum = T(0);
  for (long m = -radius; m <= radius; ++m)
    sum += kernel[std::size_t(m + radius)] = std::exp(-T(0.5) * T(m * m) / (sigma * sigma));
  for (T& v : kernel) v /= sum;
  const auto nx = static_cast<long>(in.grid.nx), ny = static_cast<long>(in.grid.ny);
  sky_image<T> rows_done(in.grid), out(in.grid);
  for (long j = 0; j < ny; ++j)
    for (long i = 0; i < nx; ++i) {
      T s = T(0);
      for (long m = std::max(-radius, -i); m <= std::min(radius, nx - 1 - i); ++m)
        s += kernel[std::size_t(m + radius)] * in.pixels[std::size_t(j * nx + i + m)];
      rows_done.pixels[std::size_t(j * nx + i)] = s;
    }
  for (long j = 0; j < ny; ++j)  // columns: whole rows at a time, so that the inner loop is contiguous
    for (long m = std::max(-radius, -j); m <= std::min(radius, ny - 1 - j); ++m) {
      const T k = kernel[std::size_t(m + radius)];
      const T* __restrict src = rows_done.pixels.data() + (j + m) * nx;
      T* __restrict dst = out.pixels.data() + j * nx;
      for (long i = 0; i < nx; ++i) dst[i] += k * src[i];
    }
  return out;
}

KEELER_NAMESPACE_END
