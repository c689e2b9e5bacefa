// tests/support/kepler_sweep.hpp — random conics for the Kepler drift and
// the measures of its error against their conditioning; used by the sweep
// tool (tests/tools/kepler_sweep.cpp, whose header explains them) and by the
// unit tests that keep its hardest cases.
#pragma once

#include <keeler/core/kepler_drift.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace keeler_test::sweep {
using vec = keeler::vec3<double>;
constexpr double pi = std::numbers::pi;
constexpr double eps = std::numeric_limits<double>::epsilon();

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Counter-based draws for conic `index`: draw k is splitmix64 of a mix of
// (seed, index, k), in [0, 1) from its top 53 bits.
struct draws {
  std::uint64_t base;
  std::uint64_t k = 0;
  draws(std::uint64_t seed, std::uint64_t index) : base(splitmix64(seed * 0x632be59bd9b4e019ull) ^ splitmix64(index)) {}
  double u() { return double(splitmix64(base + 0x9e3779b97f4a7c15ull * ++k) >> 11) * 0x1p-53; }
  double u(double a, double b) { return a + (b - a) * u(); }
  double log_u(double lo, double hi) { return std::pow(10.0, u(lo, hi)); }
  vec direction() {
    const double z = u(-1, 1), phi = u(0, 2 * pi), s = std::sqrt(std::max(0.0, 1 - z * z));
    return {s * std::cos(phi), s * std::sin(phi), z};
  }
};

struct conic {
  vec r, v;
  double gm, dt;
  int family;  // 0 Cartesian; 1 ellipse, 2 e -> 1-, 3 parabola, 4 e -> 1+, 5 hyperbola
  double e;
};

inline const char* family_name[] = {"cartesian", "ellipse", "e->1-", "parabola", "e->1+", "hyperbola"};

inline conic draw_conic(std::uint64_t seed, std::uint64_t index) {
  draws d(seed, index);
  conic c{};
  c.gm = 4 * pi * pi * d.log_u(-6, 1);
  if (d.u() < 0.5) {
    const double r = d.log_u(-3, 5);
    const double v = d.log_u(-2, std::log10(30.0)) * std::sqrt(c.gm / r);
    c.r = r * d.direction();
    c.v = v * d.direction();
    c.family = 0;
  } else {
    const double q = d.log_u(-3, 5);
    const int kind = 1 + int(d.u() * 5);
    c.family = kind;
    switch (kind) {
      case 1:
        c.e = d.u(0, 0.99);
        break;
      case 2:
        c.e = 1 - d.log_u(-14, -2);
        break;
      case 3:
        c.e = 1;
        break;
      case 4:
        c.e = 1 + d.log_u(-14, -2);
        break;
      default:
        c.e = d.log_u(std::log10(1.01), 4);
        break;
    }
    // Orientation: P towards periapsis, Q along the motion there.
    const vec P = d.direction();
    vec w = d.direction();
    vec Q = (w - w.dot(P) * P);
    if (Q.norm() < 1e-6) Q = P.unitOrthogonal();
    Q.normalize();
    const double f_max = c.e < 1 ? pi : std::acos(-1 / c.e);
    double f = d.u(-1, 1) * f_max;
    const double p = q * (1 + c.e);
    auto radius = [&](double ff) { return p / (1 + c.e * std::cos(ff)); };
    for (int k = 0; k < 200 && !(radius(f) > 0 && radius(f) <= 1e5); ++k) f *= 0.5;
    const double r = radius(f), vs = std::sqrt(c.gm / p);
    c.r = r * (std::cos(f) * P + std::sin(f) * Q);
    c.v = vs * (-std::sin(f) * P + (c.e + std::cos(f)) * Q);
  }
  const double r0 = c.r.norm();
  const double alpha = 2 / r0 - c.v.squaredNorm() / c.gm;  // 1/a
  const double s = alpha > 0 ? 1 / alpha : r0;
  const double period = 2 * pi * std::sqrt(s * s * s / c.gm);
  c.dt = (d.u() < 0.5 ? -1 : 1) * d.log_u(-6, 6) * period;
  return c;
}

inline double energy(const vec& r, const vec& v, double gm) { return 0.5 * v.squaredNorm() - gm / r.norm(); }

// The radii an arc spans: r0, r1, and periapsis q or apoapsis Q where the
// arc passes them. Their ratio is the cancellation in r1 = f r0 + g v0 (an
// error eps r_max made at the far end is eps r_max / r_min of the near one).
struct arc {
  double r_min, r_max;
  double ratio() const { return r_max / r_min; }
};
inline arc arc_of(const conic& c, const vec& r1, const vec& v1) {
  const double r0 = c.r.norm(), rn = r1.norm();
  arc out{std::min(r0, rn), std::max(r0, rn)};
  const double alpha = 2 / r0 - c.v.squaredNorm() / c.gm;  // 1/a
  const double h2 = c.r.cross(c.v).squaredNorm();
  const double e = (c.v.cross(c.r.cross(c.v)) / c.gm - c.r / r0).norm();
  const double q = h2 / (c.gm * (1 + e));
  const double u0 = c.r.dot(c.v) * c.dt, u1 = r1.dot(v1) * c.dt;  // as seen along the arc
  if (alpha > 0) {
    const double period = 2 * pi * std::sqrt(1 / (c.gm * alpha * alpha * alpha));
    const double Q = 2 / alpha - q;
    if (!(std::abs(c.dt) < 0.5 * period)) return {std::min(out.r_min, q), std::max(out.r_max, Q)};
    if (u0 < 0 && u1 >= 0) out.r_min = std::min(out.r_min, q);
    if (u0 > 0 && u1 <= 0) out.r_max = std::max(out.r_max, Q);
  } else if (u0 < 0 && u1 >= 0) {
    out.r_min = std::min(out.r_min, q);
  }
  return out;
}

// How a drift's end point depends on round-off, relative to r0 (see the
// tool's header): the cancellation over the arc, times the phase error of
// an ellipse.
inline double kappa(const conic& c, const arc& ar) {
  const double r0 = c.r.norm();
  const double alpha = 2 / r0 - c.v.squaredNorm() / c.gm;
  double k = ar.r_max / r0 * ar.ratio();
  if (alpha > 0) {
    const double n = std::sqrt(c.gm * alpha * alpha * alpha);
    const double e = std::min(1.0, (c.v.cross(c.r.cross(c.v)) / c.gm - c.r / r0).norm());
    k *= std::sqrt((1 + e) / std::max(1 - e, 1e-300)) * (1 + 1.5 * n * std::abs(c.dt));
  }
  return k;
}

// The same for a drift there and back: the return leg carries the first
// leg's error, and a hyperbolic flyby magnifies an error in the incoming
// state by r_max / q (the impact parameter's share of it turns the outgoing
// asymptote), so the round trip has kappa times that.
inline double kappa_round_trip(const conic& c, const arc& ar) {
  const double r0 = c.r.norm();
  const double alpha = 2 / r0 - c.v.squaredNorm() / c.gm;
  const bool flyby = alpha <= 0 && ar.r_min < std::min(r0, ar.r_max);  // periapsis on the arc
  return kappa(c, ar) * (flyby ? ar.ratio() : 1.0);
}

/// What one conic's drift did: converged and finite, and each measure in
/// units of eps times its conditioning (NaN when the drift failed).
struct measures {
  bool ok = false;
  bool used_universal = false;
  double energy = std::numeric_limits<double>::quiet_NaN();
  double angular = energy, back = energy;
  vec r1, v1;
};

inline measures measure(const conic& c) {
  measures m;
  vec r = c.r, v = c.v;
  const auto res = keeler::kepler_drift(r, v, c.dt, c.gm);
  m.used_universal = res.used_universal;
  if (!res.ok() || !(r.allFinite() && v.allFinite())) return m;
  m.r1 = r, m.v1 = v;
  const double r0 = c.r.norm(), rn = r.norm();
  const arc ar = arc_of(c, r, v);
  const double e_scale = 0.5 * c.v.squaredNorm() + c.gm / r0 + 0.5 * v.squaredNorm() + c.gm / rn;
  m.energy = std::abs(energy(r, v, c.gm) - energy(c.r, c.v, c.gm)) / (e_scale * ar.ratio()) / eps;
  const double h_scale = r0 * c.v.norm() + rn * v.norm();
  m.angular = (r.cross(v) - c.r.cross(c.v)).norm() / (h_scale * ar.ratio()) / eps;
  vec rb = r, vb = v;
  if (!keeler::kepler_drift(rb, vb, -c.dt, c.gm).ok() || !rb.allFinite()) return m;
  m.back = (rb - c.r).norm() / (kappa_round_trip(c, ar) * r0) / eps;
  m.ok = true;
  return m;
}

/// The bound on each measure, in units of eps times the conditioning: a
/// drift does a few dozen roundings on each term (the G-functions, f and g,
/// r1 = f r0 + g v0), so its error is tens of eps (41 at worst in the first
/// 10^6 conics of seed 1); 256 leaves room for the worst of 10^8 draws and
/// fails a solver that stops three digits short of the root.
inline constexpr double bound = 256;

}  // namespace keeler_test::sweep
