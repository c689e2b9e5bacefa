#include <keeler/forces/point_mass_gravity.hpp>

#include <keeler/core/constants.hpp>

#include "test_helpers.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using keeler::vec3;

TEST_CASE("point-mass gravity: direct terms, Kepler term and indirect term", "[forces]") {
  // Star at the origin (gm 1), planet at (10, 0, 0) with gm 1e-3.
  std::vector<vec3<>> pos{{0, 0, 0}, {10, 0, 0}}, vel{{0, 0, 0}, {0, 0.3, 0}};
  std::vector<double> gm{1.0, 1e-3}, hill{0, 0};
  keeler::body_field<> f;
  f.position = pos;
  f.velocity = vel;
  f.gm = gm;
  f.hill_radius = hill;
  std::vector<double> x{3, 12}, y{4, 0}, z{0, 0}, zero{0, 0}, ax(2, 0), ay(2, 0), az(2, 0);
  const keeler::particle_view<> p{x.data(), y.data(), z.data(), zero.data(), zero.data(), zero.data(), zero.data(), 2};
  const keeler::acceleration_view<> a{ax.data(), ay.data(), az.data(), 2};
  keeler::point_mass_gravity{}.add_acceleration(f, p, a);
  // Particle 0 at (3, 4, 0): star pulls with 1/25 toward -r_hat; planet at
  // distance sqrt(49 + 16) = sqrt(65) along (7, -4).
  const double d = std::sqrt(65.0);
  CHECK(ax[0] == Approx(-3.0 / 125 + 1e-3 * 7 / (d * d * d)).epsilon(1e-14));
  CHECK(ay[0] == Approx(-4.0 / 125 - 1e-3 * 4 / (d * d * d)).epsilon(1e-14));
  // Particle 1 at (12, 0, 0): star 1/144 inward, planet 1e-3/4 inward.
  CHECK(ax[1] == Approx(-1.0 / 144 - 1e-3 / 4).epsilon(1e-14));
  // With the drift's Kepler term (gm 1) removed and an indirect term.
  std::fill(ax.begin(), ax.end(), 0.0);
  std::fill(ay.begin(), ay.end(), 0.0);
  f.kepler_gm = 1.0;
  f.frame_acceleration = vec3<>(1e-5, 0, 0);
  keeler::point_mass_gravity{}.add_acceleration(f, p, a);
  CHECK(ax[1] == Approx(-1e-3 / 4 - 1e-5).epsilon(1e-12));
  CHECK(std::abs(ay[1]) < 1e-18);
}

TEST_CASE("point-mass kernel: bodies per particle (lanes) and shared bodies agree", "[forces]") {
  // Bulirsch-Stoer's lanes give each particle its own planet positions; the
  // Wisdom-Holman kick shares them. With the same positions in every lane
  // and the indirect term from 1/r_p^3 per lane, the lane loops must equal
  // the shared pass (five planets: two groups) with the frame acceleration
  // c = sum G m r_p / r_p^3 and the star as a body at the origin.
  constexpr std::size_t n = 8;
  const double gm_star = 2.3 * keeler::constants::G;
  std::vector<vec3<>> planets{{100, 5, 1}, {-50, 80, -2}, {30, -140, 0.5}, {200, 10, 3}, {-7, -9, 1}};
  std::vector<double> pgm{1e-3, 2e-4, 5e-5, 3e-3, 1e-6};
  std::vector<double> x(n), y(n), z(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = 120 + 3.0 * i, y[i] = -40 + 11.0 * i, z[i] = 0.1 * i;
  // Lane form: the star, then each planet with its indirect term.
  std::vector<double> ax(n), ay(n), az(n);
  keeler::detail::lane_star<n>(gm_star, x.data(), y.data(), z.data(), ax.data(), ay.data(), az.data());
  for (std::size_t j = 0; j < 5; ++j) {
    std::vector<double> px(n, planets[j].x()), py(n, planets[j].y()), pz(n, planets[j].z()),
        q(n, 1 / std::pow(planets[j].norm(), 3));
    keeler::detail::lane_planet<n>(pgm[j], x.data(), y.data(), z.data(), px.data(), py.data(), pz.data(), q.data(),
                                   ax.data(), ay.data(), az.data());
  }
  // Shared form through a heliocentric field (star at the origin as body 0).
  keeler::body_field_storage<> s;
  s.position.push_back(vec3<>::Zero()), s.gm.push_back(gm_star);
  for (std::size_t j = 0; j < 5; ++j) {
    s.position.push_back(planets[j]), s.gm.push_back(pgm[j]);
    s.frame_acceleration += pgm[j] / std::pow(planets[j].norm(), 3) * planets[j];
  }
  s.velocity.assign(6, vec3<>::Zero()), s.hill.assign(6, 0.0);
  std::vector<double> bx(n, 0.0), by(n, 0.0), bz(n, 0.0), zero(n, 0.0);
  keeler::point_mass_gravity{}.add_acceleration(
      s.view(0),
      keeler::particle_view<>{x.data(), y.data(), z.data(), zero.data(), zero.data(), zero.data(), zero.data(), n},
      keeler::acceleration_view<>{bx.data(), by.data(), bz.data(), n});
  double worst = 0;
  for (std::size_t i = 0; i < n; ++i)
    worst = std::max(worst, keeler_test::rel_err(vec3<>(ax[i], ay[i], az[i]), vec3<>(bx[i], by[i], bz[i])));
  // The two sum the same terms in another order: a few ulp of |a|.
  CHECK(worst < 16 * keeler_test::eps<double>);
}
