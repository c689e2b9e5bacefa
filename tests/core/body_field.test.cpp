// The vocabulary every layer shares: a body_field views its storage, a
// particle_view views a batch, without copying (a policy or rule that writes
// through them, or reads them, sees the integrator's own arrays).
#include <keeler/core/body_field.hpp>

#include <catch2/catch.hpp>

TEST_CASE("body_field_storage::view sees the storage's bodies at the given time", "[body_field]") {
  keeler::body_field_storage<> s;
  s.position = {{0, 0, 0}, {109, 0, 0}, {0, 70, 1}};
  s.velocity = {{0, 0, 0}, {0, 1.2, 0}, {-1.5, 0, 0}};
  s.gm = {90.8, 0.0377, 0.0188};
  s.hill = {0, 5.6, 2.9};
  s.frame_acceleration = {1e-6, 2e-6, 0};
  s.kepler_gm = 90.8;
  const auto f = s.view(123.0);
  CHECK(f.t == 123.0);
  CHECK(f.size() == 3);
  // The spans are the storage's arrays (no copy) in the same order.
  CHECK(f.position.data() == s.position.data());
  CHECK(f.gm.data() == s.gm.data());
  CHECK(f.hill_radius.data() == s.hill.data());
  CHECK(f.velocity[2] == keeler::vec3<>(-1.5, 0, 0));
  CHECK(f.hill_radius[1] == 5.6);
  CHECK(f.frame_acceleration == s.frame_acceleration);
  CHECK(f.kepler_gm == 90.8);
}

TEST_CASE("particle_view::of views the batch's own arrays, beta included", "[body_field]") {
  keeler::particle_batch<> b;
  b.push_back(7, {{1, 2, 3}, {4, 5, 6}}, 0.1);
  b.push_back(9, {{-1, -2, -3}, {-4, -5, -6}}, 0.2);
  const auto p = keeler::particle_view<>::of(b);
  REQUIRE(p.n == 2);
  CHECK(p.x == b.x());
  CHECK(p.vz == b.vz());
  CHECK(p.beta == b.beta());
  CHECK(p.y[1] == -2);
  CHECK(p.vx[0] == 4);
  CHECK(p.beta[1] == 0.2);
  // An acceleration_view writes where it points.
  double ax[2] = {0, 0}, ay[2] = {0, 0}, az[2] = {0, 0};
  const keeler::acceleration_view<> a{ax, ay, az, 2};
  a.ax[1] += 3.5;
  CHECK(ax[1] == 3.5);
}
