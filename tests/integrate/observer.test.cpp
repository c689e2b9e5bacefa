#include <keeler/integrate/observer.hpp>

#include <catch2/catch.hpp>

#include <vector>

TEST_CASE("observers: the times of a call, in the order of the run", "[observer]") {
  auto ignore = [](double, const keeler::particle_batch<>&) {};
  STATIC_REQUIRE(keeler::observer<keeler::no_observer>);
  STATIC_REQUIRE(keeler::observer<decltype(keeler::observe_every(1.0, ignore))>);
  STATIC_REQUIRE_FALSE(keeler::observer<int>);
  // Every 250 yr from t0: t0 included, and t1 when it falls on the grid.
  auto every = keeler::observe_every(250.0, ignore);
  CHECK(keeler::detail::observation_times(every, 0.0, 1000.0) == std::vector<double>{0, 250, 500, 750, 1000});
  CHECK(keeler::detail::observation_times(every, 100.0, 900.0) == std::vector<double>{100, 350, 600, 850});
  CHECK(keeler::detail::observation_times(every, 1000.0, 0.0) == std::vector<double>{1000, 750, 500, 250, 0});
  // 0.1 * 3 != 0.3 in floating point: the last grid time is t1 itself.
  auto tenth = keeler::observe_every(0.1, ignore);
  const auto t = keeler::detail::observation_times(tenth, 0.0, 0.3);
  REQUIRE(t.size() == 4);
  CHECK(t.back() == 0.3);
  // Given times: those in [t0, t1], sorted in the run's direction, once.
  auto at = keeler::observe_at(std::vector<double>{5, -1, 2, 5, 9, 11}, ignore);
  CHECK(keeler::detail::observation_times(at, 0.0, 10.0) == std::vector<double>{2, 5, 9});
  CHECK(keeler::detail::observation_times(at, 10.0, 0.0) == std::vector<double>{9, 5, 2});
  keeler::no_observer none;
  CHECK(keeler::detail::observation_times(none, 0.0, 10.0).empty());
  CHECK_THROWS_WITH(keeler::observe_every(0.0, ignore), "observe_every: interval = 0 must be > 0 (yr)");
}
