// keeler/secular/laplace_lagrange.hpp — classical Laplace-Lagrange secular
// theory for N planets and for test particles (Murray & Dermott 1999, ch. 7).
//
// With the eccentricity vectors h_j = e_j sin varpi_j, k_j = e_j cos varpi_j
// and inclination vectors p_j = I_j sin Omega_j, q_j = I_j cos Omega_j, the
// secular equations to second order in e and I are dh/dt = A k, dk/dt = -A h,
// dp/dt = B q, dq/dt = -B p, with (M&D eqs. 7.128-7.131)
//   A_jj =  n_j/4 sum_{k != j} m_k/(m_c + m_j) alpha_jk abar_jk b_{3/2}^(1)(alpha_jk)
//   A_jk = -n_j/4 m_k/(m_c + m_j) alpha_jk abar_jk b_{3/2}^(2)(alpha_jk)
//   B_jj = -n_j/4 sum_{k != j} m_k/(m_c + m_j) alpha_jk abar_jk b_{3/2}^(1)(alpha_jk)
//   B_jk =  n_j/4 m_k/(m_c + m_j) alpha_jk abar_jk b_{3/2}^(1)(alpha_jk)
// where alpha_jk = a_j/a_k and abar_jk = a_j/a_k for an external perturber
// (a_j < a_k), and alpha_jk = a_k/a_j, abar_jk = 1 for an internal one.
// The solution is a sum of eigenmodes: h_j = sum_i e_ji sin(g_i t + beta_i),
// k_j = sum_i e_ji cos(g_i t + beta_i), g_i the eigenvalues of A, and
// likewise p, q with B and f_i (M&D eqs. 7.41-7.42, 7.63-7.64).
//
// A test particle at semimajor axis a (M&D sec. 7.8) precesses freely at
//   A = n/4 sum_j m_j/m_c alpha_j abar_j b_{3/2}^(1)(alpha_j)
// (B = -A for the nodes) and is forced by
//   A_j = -n/4 m_j/m_c alpha_j abar_j b_{3/2}^(2)(alpha_j),
//   B_j =  n/4 m_j/m_c alpha_j abar_j b_{3/2}^(1)(alpha_j):
//   h_forced(t) = -sum_i nu_i / (A - g_i) sin(g_i t + beta_i),
//   nu_i = sum_j A_j e_ji (and cos for k; p, q with B_j, B, f_i, gamma_i).
// For one planet on a fixed orbit this is the paper's eq. (ll):
// e_forced = e_pl b_{3/2}^(2)(alpha) / b_{3/2}^(1)(alpha), alpha = a_pl/a for
// a particle outside the planet (a_pl/a -> a/a_pl inside it).
//
// Units: masses in solar masses, a in au, frequencies in rad/yr, G from
// keeler/core/constants.hpp. A planet's mean motion is sqrt(G (m_c + m)/a^3)
// unless given (M&D's worked example uses observed mean motions).
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/constants.hpp>
#include <keeler/core/error.hpp>
#include <keeler/secular/laplace_coefficients.hpp>

#include <keeler/core/detail/eigen.hpp>

#include <cmath>
#include <complex>
#include <cstddef>
#include <string>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// One planet for Laplace-Lagrange theory (angles in radians).
template <class T = double>
struct secular_planet {
  T mass = T(0);  ///< Msun
  T a = T(0);     ///< au
  T e = T(0);
  T varpi = T(0);        ///< longitude of periapsis
  T inc = T(0);          ///< inclination
  T Omega = T(0);        ///< longitude of the ascending node
  T mean_motion = T(0);  ///< rad/yr; 0: sqrt(G (m_c + m) / a^3)
};

/// Eccentricity and inclination vectors (h, k) = e (sin varpi, cos varpi),
/// (p, q) = I (sin Omega, cos Omega) at one time.
template <class T = double>
struct secular_vectors {
  T h = T(0), k = T(0), p = T(0), q = T(0);
  T e() const { return std::hypot(h, k); }
  T varpi() const { return std::atan2(h, k); }
  T inc() const { return std::hypot(p, q); }
  T Omega() const { return std::atan2(p, q); }
};

namespace detail {
/// The alpha and alpha-bar of M&D eqs. 7.128-7.131 for a body at a perturbed
/// by one at a_k.
template <class T>
std::pair<T, T> alpha_pair(T a, T a_k) {
  return a < a_k ? std::pair{a / a_k, a / a_k} : std::pair{a_k / a, T(1)};
}
}  // namespace detail

/// Laplace-Lagrange secular theory for N planets about a central mass.
template <class T = double>
class laplace_lagrange {
 public:
  using matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  using vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;

  /// m_central in Msun; planets with distinct semimajor axes.
  laplace_lagrange(T m_central, std::vector<secular_planet<T>> planets) : mc_(m_central), planets_(std::move(planets)) {
    constexpr const char* where = "laplace_lagrange";
    detail::require_finite(where, "m_central", m_central);
    detail::require(m_central > T(0), where, "m_central", m_central, "must be > 0");
    detail::require(!planets_.empty(), where, "planets.size()", planets_.size(), "must be >= 1");
    const std::size_t n = planets_.size();
    for (std::size_t j = 0; j < n; ++j) {
      auto& p = planets_[j];
      detail::require(p.mass >= T(0), where, "planet mass", p.mass, "must be >= 0");
      detail::require(p.a > T(0), where, "planet a", p.a, "must be > 0");
      detail::require(p.e >= T(0) && p.e < T(1), where, "planet e", p.e, "must satisfy 0 <= e < 1");
      for (std::size_t k = 0; k < j; ++k)
        detail::require(planets_[k].a != p.a, where, "planet a", p.a,
                        "must differ between planets (alpha = 1 has no Laplace coefficient)");
      if (p.mean_motion == T(0)) p.mean_motion = std::sqrt(constants::G_v<T> * (mc_ + p.mass) / (p.a * p.a * p.a));
    }
    A_ = matrix::Zero(n, n);
    B_ = matrix::Zero(n, n);
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t k = 0; k < n; ++k) {
        if (j == k) continue;
        const auto [al, ab] = detail::alpha_pair(planets_[j].a, planets_[k].a);
        const T c = planets_[j].mean_motion / T(4) * planets_[k].mass / (mc_ + planets_[j].mass) * al * ab;
        const T b1 = laplace_coefficient(T(1.5), 1, al), b2 = laplace_coefficient(T(1.5), 2, al);
        A_(j, j) += c * b1;
        A_(j, k) = -c * b2;
        B_(j, j) -= c * b1;
        B_(j, k) = c * b1;
      }
    solve_modes(A_, planets_, true, g_, E_, S_, beta_);
    solve_modes(B_, planets_, false, f_, I_, T_, gamma_);
  }

  const matrix& A() const noexcept { return A_; }
  const matrix& B() const noexcept { return B_; }
  /// Eigenfrequencies g_i of A and f_i of B (rad/yr).
  const vector& g() const noexcept { return g_; }
  const vector& f() const noexcept { return f_; }
  /// Eigenvectors scaled to the initial conditions: column i is e_ji (I_ji).
  matrix e_modes() const { return E_ * S_.asDiagonal(); }
  matrix i_modes() const { return I_ * T_.asDiagonal(); }
  /// Mode phases beta_i, gamma_i.
  const vector& beta() const noexcept { return beta_; }
  const vector& gamma() const noexcept { return gamma_; }

  /// Planet j's secular vectors at time t (yr from the epoch of the elements).
  secular_vectors<T> planet(std::size_t j, T t) const {
    secular_vectors<T> out;
    for (Eigen::Index i = 0; i < g_.size(); ++i) {
      const T ej = E_(Eigen::Index(j), i) * S_(i), ij = I_(Eigen::Index(j), i) * T_(i);
      out.h += ej * std::sin(g_(i) * t + beta_(i));
      out.k += ej * std::cos(g_(i) * t + beta_(i));
      out.p += ij * std::sin(f_(i) * t + gamma_(i));
      out.q += ij * std::cos(f_(i) * t + gamma_(i));
    }
    return out;
  }

  /// A test particle at semimajor axis a: free precession rate A (rad/yr;
  /// the nodal rate is B = -A).
  T free_precession(T a) const {
    T A = T(0);
    for (const auto& p : planets_)
      A += particle_coupling(a, p) * laplace_coefficient(T(1.5), 1, detail::alpha_pair(a, p.a).first);
    return A;
  }

  /// The forced eccentricity and inclination vectors of a test particle at
  /// semimajor axis a, at time t.
  secular_vectors<T> forced(T a, T t) const {
    detail::require(a > T(0), "laplace_lagrange::forced", "a", a, "must be > 0");
    const T A = free_precession(a);
    const T B = -A;
    secular_vectors<T> out;
    for (Eigen::Index i = 0; i < g_.size(); ++i) {
      T nu = T(0), mu = T(0);
      for (std::size_t j = 0; j < planets_.size(); ++j) {
        const T c = particle_coupling(a, planets_[j]);
        const T al = detail::alpha_pair(a, planets_[j].a).first;
        nu += -c * laplace_coefficient(T(1.5), 2, al) * E_(Eigen::Index(j), i) * S_(i);
        mu += c * laplace_coefficient(T(1.5), 1, al) * I_(Eigen::Index(j), i) * T_(i);
      }
      out.h -= nu / (A - g_(i)) * std::sin(g_(i) * t + beta_(i));
      out.k -= nu / (A - g_(i)) * std::cos(g_(i) * t + beta_(i));
      if (f_(i) != B) {
        out.p -= mu / (B - f_(i)) * std::sin(f_(i) * t + gamma_(i));
        out.q -= mu / (B - f_(i)) * std::cos(f_(i) * t + gamma_(i));
      }
    }
    return out;
  }

 private:
  // n/4 m_j/m_c alpha abar for a massless particle at a.
  T particle_coupling(T a, const secular_planet<T>& p) const {
    detail::require(a != p.a, "laplace_lagrange", "a", a, "must differ from every planet's semimajor axis");
    const auto [al, ab] = detail::alpha_pair(a, p.a);
    const T n = std::sqrt(constants::G_v<T> * mc_ / (a * a * a));
    return n / T(4) * p.mass / mc_ * al * ab;
  }

  // Eigen-decomposition of M and the mode amplitudes S_i >= 0 and phases
  // fitted to the planets' initial (h, k) (or (p, q)).
  static void solve_modes(const matrix& M, const std::vector<secular_planet<T>>& pl, bool ecc, vector& freq,
                          matrix& vec, vector& amp, vector& phase) {
    const Eigen::Index n = M.rows();
    Eigen::EigenSolver<matrix> es(M);
    if (es.info() != Eigen::Success) throw numerical_failure("laplace_lagrange: eigen-decomposition failed");
    freq = es.eigenvalues().real();
    vec = es.eigenvectors().real();
    // Normalize each eigenvector to unit length with a positive largest entry.
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Index big;
      vec.col(i).cwiseAbs().maxCoeff(&big);
      vec.col(i) /= vec.col(i).norm() * (vec(big, i) < T(0) ? T(-1) : T(1));
    }
    vector x0(n), y0(n);
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto& p = pl[std::size_t(j)];
      x0(j) = ecc ? p.e * std::sin(p.varpi) : p.inc * std::sin(p.Omega);
      y0(j) = ecc ? p.e * std::cos(p.varpi) : p.inc * std::cos(p.Omega);
    }
    const vector s_sin = vec.colPivHouseholderQr().solve(x0);
    const vector s_cos = vec.colPivHouseholderQr().solve(y0);
    amp.resize(n);
    phase.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      amp(i) = std::hypot(s_sin(i), s_cos(i));
      phase(i) = std::atan2(s_sin(i), s_cos(i));
    }
  }

  T mc_;
  std::vector<secular_planet<T>> planets_;
  matrix A_, B_, E_, I_;
  vector g_, f_, S_, T_, beta_, gamma_;
};

/// The forced eccentricity of a test particle at a from one planet on a
/// fixed orbit (paper eq. ll): e_pl b_{3/2}^(2)(alpha) / b_{3/2}^(1)(alpha),
/// alpha = min(a, a_pl) / max(a, a_pl).
template <class T>
T forced_eccentricity(T a_pl, T e_pl, T a) {
  constexpr const char* where = "forced_eccentricity";
  detail::require(a_pl > T(0), where, "a_pl", a_pl, "must be > 0");
  detail::require(a > T(0) && a != a_pl, where, "a", a, "must be > 0 and differ from a_pl");
  detail::require(e_pl >= T(0) && e_pl < T(1), where, "e_pl", e_pl, "must satisfy 0 <= e_pl < 1");
  const T al = a < a_pl ? a / a_pl : a_pl / a;
  return e_pl * laplace_coefficient(T(1.5), 2, al) / laplace_coefficient(T(1.5), 1, al);
}

/// The inverse: the planet eccentricity that forces e_forced at a.
template <class T>
T planet_eccentricity_for_forced(T a_pl, T e_forced, T a) {
  detail::require(e_forced >= T(0), "planet_eccentricity_for_forced", "e_forced", e_forced, "must be >= 0");
  const T ratio = forced_eccentricity(a_pl, T(1) / T(2), a) * T(2);  // b2 / b1
  const T e_pl = e_forced / ratio;
  detail::require(e_pl < T(1), "planet_eccentricity_for_forced", "e_forced", e_forced,
                  "needs a planet eccentricity >= 1 at this a");
  return e_pl;
}

KEELER_NAMESPACE_END
