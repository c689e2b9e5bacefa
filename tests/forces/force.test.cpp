#include <keeler/forces/force.hpp>

#include <keeler/forces/point_mass_gravity.hpp>
#include <keeler/forces/radiation.hpp>

#include <catch2/catch.hpp>

#include <limits>
#include <string>
#include <vector>

namespace {
// A position-only push along +x, and a velocity-dependent drag along x.
struct push {
  static constexpr bool velocity_dependent = false;
  double g;
  void add_acceleration(const keeler::body_field<>&, const keeler::particle_view<>& p,
                        const keeler::acceleration_view<>& a) const {
    for (std::size_t i = 0; i < p.n; ++i) a.ax[i] += g;
  }
};
struct drag {
  static constexpr bool velocity_dependent = true;
  double k;
  void add_acceleration(const keeler::body_field<>&, const keeler::particle_view<>& p,
                        const keeler::acceleration_view<>& a) const {
    for (std::size_t i = 0; i < p.n; ++i) a.ax[i] -= k * p.vx[i];
  }
};
struct not_a_policy {
  double k;
};

struct one_particle {
  double x = 2, y = 0, z = 0, vx = 1, vy = 0, vz = 0, beta = 0.3, ax = 0, ay = 0, az = 0;
  keeler::particle_view<> view() const { return {&x, &y, &z, &vx, &vy, &vz, &beta, 1}; }
  keeler::acceleration_view<> accel() { return {&ax, &ay, &az, 1}; }
};
}  // namespace

TEST_CASE("force policies: the concept and what a sum declares", "[forces]") {
  STATIC_REQUIRE(keeler::force_policy<push>);
  STATIC_REQUIRE(keeler::force_policy<keeler::radiation_force<>>);
  STATIC_REQUIRE(keeler::force_policy<keeler::no_force>);
  STATIC_REQUIRE_FALSE(keeler::force_policy<not_a_policy>);
  using sum = keeler::force_sum<push, drag>;
  STATIC_REQUIRE(sum::velocity_dependent);
  STATIC_REQUIRE_FALSE(keeler::force_sum<push>::velocity_dependent);
  STATIC_REQUIRE_FALSE(keeler::no_force::velocity_dependent);
  // Gravity is the integrators' own; a sum that contains it says so.
  STATIC_REQUIRE(keeler::system_gravity_v<keeler::point_mass_gravity>);
  STATIC_REQUIRE(keeler::system_gravity_v<keeler::force_sum<push, keeler::point_mass_gravity>>);
  STATIC_REQUIRE_FALSE(keeler::system_gravity_v<sum>);
  // beta and the central fraction come only with a term that has them.
  STATIC_REQUIRE(keeler::uses_beta_v<keeler::force_sum<push, keeler::radiation_force<>>>);
  STATIC_REQUIRE_FALSE(keeler::uses_beta_v<sum>);
  STATIC_REQUIRE(keeler::has_central_part_v<keeler::force_sum<drag, keeler::radiation_force<>>>);
  STATIC_REQUIRE_FALSE(keeler::has_central_part_v<sum>);
  // The opt-in wrapper keeps what its policy declares.
  STATIC_REQUIRE(keeler::midpoint_kick_accepted_v<keeler::midpoint_kick<drag>>);
  STATIC_REQUIRE_FALSE(keeler::midpoint_kick_accepted_v<drag>);
  STATIC_REQUIRE(keeler::midpoint_kick<keeler::radiation_force<>>::uses_beta);
  STATIC_REQUIRE(keeler::has_central_part_v<keeler::midpoint_kick<keeler::radiation_force<>>>);
}

TEST_CASE("force_sum adds its terms; the parts split them by velocity dependence", "[forces]") {
  keeler::body_field<> f;
  const keeler::force_sum<push, drag> sum{push{0.25}, drag{0.5}};
  one_particle p;
  sum.add_acceleration(f, p.view(), p.accel());
  CHECK(p.ax == 0.25 - 0.5);
  one_particle q;
  keeler::detail::add_acceleration_part<false>(sum, f, q.view(), q.accel());
  CHECK(q.ax == 0.25);
  one_particle r;
  keeler::detail::add_acceleration_part<true>(keeler::midpoint_kick<keeler::force_sum<push, drag>>{sum}, f, r.view(),
                                              r.accel());
  CHECK(r.ax == -0.5);
  one_particle s;
  keeler::detail::add_acceleration_part<true>(push{1}, f, s.view(), s.accel());  // a single position-only term
  CHECK(s.ax == 0);
}

TEST_CASE("the central fraction of a sum is the sum of its terms'", "[forces]") {
  // radiation_force declares phi = beta once; two of them would cancel
  // twice as much of the star's pull.
  const keeler::force_sum<keeler::radiation_force<>, drag, keeler::radiation_force<>> sum;
  one_particle p;
  double phi = 0.1;
  sum.add_central_fraction(p.view(), &phi);
  CHECK(phi == Approx(0.1 + 2 * 0.3).epsilon(1e-15));
}

TEST_CASE(
    "the integrators' input check: its vectorized pass accepts exactly what the particle-by-particle rules accept",
    "[forces][errors]") {
  // check_particles_for first runs one vectorized pass and, only if that
  // finds a fault, the per-particle checks that name it. If the pass
  // accepted a state the rules reject, a bad state would reach the
  // integrator unreported: every kind of fault, at the first, a middle and
  // the last particle of a batch longer than a vector, must be seen by
  // both; values at the edges of the rules must be accepted by both.
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const double big = std::numeric_limits<double>::max();
  const auto batch = [] {
    keeler::particle_batch<> b;
    for (int i = 0; i < 37; ++i) b.push_back(100 + i, {130.0 + i, 1.0, 0.5}, {0.0, 0.8, 0.01});
    return b;
  };
  const auto rules_accept = [](const keeler::particle_batch<>& b, bool beta_zero) {
    try {
      for (std::size_t i = 0; i < b.size(); ++i) {
        keeler::detail::check_state("test", b.position(i), b.velocity(i));
        if (beta_zero && b.beta()[i] != 0.0) return false;
      }
    } catch (const keeler::invalid_input&) {
      return false;
    }
    return true;
  };
  int faults = 0;
  for (const std::size_t at : {std::size_t(0), std::size_t(17), std::size_t(36)}) {
    for (int comp = 0; comp < 6; ++comp) {
      for (const double bad : {nan, inf, -inf}) {
        auto b = batch();
        double* arrays[6] = {b.x(), b.y(), b.z(), b.vx(), b.vy(), b.vz()};
        arrays[comp][at] = bad;
        CHECK_FALSE(rules_accept(b, true));
        CHECK_FALSE(keeler::detail::batch_passes_input_checks(b, true));
        CHECK_THROWS_WITH(keeler::detail::check_particles_for<keeler::no_force>(b, "where"),
                          Catch::Contains("must be finite"));
        ++faults;
      }
    }
    // r = 0, and r so small that |r|^2 underflows to 0: both rules say |r| must be > 0.
    for (const double r : {0.0, 1e-170}) {
      auto b = batch();
      b.x()[at] = r, b.y()[at] = r, b.z()[at] = r;
      CHECK_FALSE(rules_accept(b, true));
      CHECK_FALSE(keeler::detail::batch_passes_input_checks(b, true));
      CHECK_THROWS_WITH(keeler::detail::check_particles_for<keeler::no_force>(b, "where"), Catch::Contains("|r| = "));
    }
    // beta != 0 without a policy that reads it.
    auto b = batch();
    b.beta()[at] = 0.1;
    CHECK_FALSE(keeler::detail::batch_passes_input_checks(b, true));
    CHECK_THROWS_WITH(keeler::detail::check_particles_for<keeler::no_force>(b, "where"),
                      "where: particle id " + std::to_string(100 + at) +
                          " has beta = 0.10000000000000001, but the force policy reads no beta (add "
                          "keeler::radiation_force, or set beta = 0)");
    CHECK(keeler::detail::batch_passes_input_checks(b, false));
    CHECK_NOTHROW(keeler::detail::check_particles_for<keeler::radiation_force<>>(b, "where"));
  }
  CHECK(faults == 54);
  // At the edges, accepted by both: |x| = the largest double (its square
  // overflows to inf > 0), and r = 1e-160 (its square a subnormal > 0).
  for (const double edge : {big, -big, 1e-160}) {
    auto b = batch();
    b.x()[20] = edge, b.y()[20] = 0.0, b.z()[20] = 0.0, b.vz()[20] = -big;
    CHECK(rules_accept(b, true));
    CHECK(keeler::detail::batch_passes_input_checks(b, true));
    CHECK_NOTHROW(keeler::detail::check_particles_for<keeler::no_force>(b, "where"));
  }
  // Two faults: the message names the first.
  auto b = batch();
  b.vy()[30] = nan, b.vx()[12] = inf;
  CHECK_THROWS_WITH(keeler::detail::check_particles_for<keeler::no_force>(b, "where"),
                    "where: v.x = inf must be finite (particle id 112)");
}
