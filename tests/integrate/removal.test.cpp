#include <keeler/integrate/removal.hpp>

#include <catch2/catch.hpp>

#include <vector>

namespace {
// The star at the origin and a planet at (100, 0, 0), both at rest, R_H = 5.
keeler::body_field_storage<> star_and_planet() {
  keeler::body_field_storage<> s;
  s.position = {{0, 0, 0}, {100, 0, 0}};
  s.velocity = {{0, 0, 0}, {0, 0, 0}};
  s.gm = {1, 1e-3};
  s.hill = {0, 5};
  return s;
}
}  // namespace

TEST_CASE("removal rules flag by distance and Hill sphere, first rule wins", "[removal]") {
  const auto storage = star_and_planet();
  const auto f = storage.view(0);
  // Particles: inside the Hill sphere; just outside it; beyond 1000; both.
  std::vector<double> x{103, 106, 1200, 0}, y{0, 0, 0, 0}, z{0, 0, 0, 0};
  const keeler::particle_view<> p{x.data(), y.data(), z.data(), x.data(), y.data(), z.data(), z.data(), 4};
  std::vector<keeler::removal_cause> cause(4, keeler::removal_cause::none);
  std::vector<std::int32_t> body(4, -1);
  const auto rules = keeler::removal_rules<keeler::hill_sphere_rule<>, keeler::beyond_distance_rule<>>{
      keeler::hill_sphere_rule<>{1.0}, keeler::beyond_distance_rule<>{1000.0}};
  rules.flag(f, p, cause.data(), body.data());
  CHECK(cause[0] == keeler::removal_cause::hill_sphere);
  CHECK(body[0] == 1);
  CHECK(cause[1] == keeler::removal_cause::none);
  CHECK(cause[2] == keeler::removal_cause::beyond_r_max);
  CHECK(cause[3] == keeler::removal_cause::none);
  // A larger Hill factor catches particle 1 too.
  std::fill(cause.begin(), cause.end(), keeler::removal_cause::none);
  keeler::hill_sphere_rule<>{1.5}.flag(f, p, cause.data(), body.data());
  CHECK(cause[1] == keeler::removal_cause::hill_sphere);
  CHECK_THROWS_WITH(keeler::hill_sphere_rule<>{0.0}, "hill_sphere_rule: factor = 0 must be > 0");
  CHECK(keeler::name(keeler::removal_cause::hill_sphere) == "hill_sphere");
}

TEST_CASE("the Hill-sphere rule with lookback catches a passage between step ends", "[removal]") {
  // Planet at (100, 0, 0) at rest, R_H = 5. Particles moving along y at
  // 1 au/yr, now at y = +8 (so 8 yr ago at y = 0):
  //  0: x = 103 (passed 3 au from the planet 8 yr ago)  -> caught with lookback 10 yr;
  //  1: the same, but lookback 5 yr (the closest point is older) -> kept;
  //  2: x = 107 (closest 7 au > R_H) -> kept;
  //  3: x = 103, moving towards +y from y = -8 (closest approach still ahead) -> kept.
  const auto storage = star_and_planet();
  const auto f = storage.view(0);
  std::vector<double> x{103, 103, 107, 103}, y{8, 8, 8, -8}, z(4, 0.0), vx(4, 0.0), vy(4, 1.0), vz(4, 0.0);
  auto run = [&](double lookback, std::size_t i) {
    keeler::removal_cause c = keeler::removal_cause::none;
    std::int32_t b = -1;
    const keeler::particle_view<> p{&x[i], &y[i], &z[i], &vx[i], &vy[i], &vz[i], &z[i], 1};
    keeler::hill_sphere_rule<>{1.0, lookback}.flag(f, p, &c, &b);
    return c;
  };
  CHECK(run(10, 0) == keeler::removal_cause::hill_sphere);
  CHECK(run(0, 0) == keeler::removal_cause::none);  // the end-of-step check alone misses it
  CHECK(run(5, 1) == keeler::removal_cause::none);
  CHECK(run(10, 2) == keeler::removal_cause::none);
  CHECK(run(10, 3) == keeler::removal_cause::none);
  CHECK_THROWS_WITH(keeler::hill_sphere_rule<>(1.0, -1.0), "hill_sphere_rule: lookback = -1 must be >= 0 (yr)");
}

TEST_CASE("removal rules are default-constructible and remove nothing by default", "[removal]") {
  // Every integrator's default is no_removal; a default r_max is infinite;
  // hill_or_distance builds the paper's pair.
  STATIC_REQUIRE(keeler::removal_rule<keeler::no_removal>);
  STATIC_REQUIRE(keeler::removal_rule<keeler::hill_or_distance_removal<>>);
  const auto storage = star_and_planet();
  const auto f = storage.view(0);
  std::vector<double> x{1e30, 103}, y(2, 0.0), z(2, 0.0);
  const keeler::particle_view<> p{x.data(), y.data(), z.data(), x.data(), y.data(), z.data(), z.data(), 2};
  std::vector<keeler::removal_cause> cause(2, keeler::removal_cause::none);
  std::vector<std::int32_t> body(2, -1);
  keeler::beyond_distance_rule<>{}.flag(f, p, cause.data(), body.data());
  keeler::no_removal{}.flag(f, p, cause.data(), body.data());
  CHECK(cause[0] == keeler::removal_cause::none);
  keeler::hill_or_distance(1000.0).flag(f, p, cause.data(), body.data());
  CHECK(cause[0] == keeler::removal_cause::beyond_r_max);
  CHECK(cause[1] == keeler::removal_cause::hill_sphere);
}

TEST_CASE("removal records sort by time in the run's direction, then id", "[removal]") {
  std::vector<keeler::removal_record<>> r(4);
  r[0].t = 5, r[0].id = 2;
  r[1].t = 1, r[1].id = 9;
  r[2].t = 5, r[2].id = 1;
  r[3].t = 3, r[3].id = 4;
  keeler::detail::sort_removals(r, 1.0);
  CHECK(r[0].id == 9);
  CHECK(r[1].id == 4);
  CHECK(r[2].id == 1);
  CHECK(r[3].id == 2);
  keeler::detail::sort_removals(r, -1.0);  // a backward run meets t = 5 first
  CHECK(r[0].id == 1);
  CHECK(r[1].id == 2);
  CHECK(r[3].id == 9);
}
