// What every integrator shares (integrate/driver.hpp): the fingerprint
// names the kind first and the masses last; removals are kept in the order
// of each run, after those of earlier calls; statistics add up.
#include <keeler/integrate/driver.hpp>

#include <keeler/core/constants.hpp>

#include <keeler/integrate/bulirsch_stoer.hpp>
#include <keeler/integrate/wisdom_holman.hpp>
#include <keeler/systems/fixed_orbits.hpp>

#include <catch2/catch.hpp>

#include <vector>

namespace {
// A minimal integrator on the driver, to reach its protected parts.
struct probe_options {
  double dt = 1;
};
class probe : public keeler::integrator_driver<probe_options, keeler::fixed_orbit_planets<>, keeler::no_force,
                                               keeler::no_removal> {
  using driver =
      keeler::integrator_driver<probe_options, keeler::fixed_orbit_planets<>, keeler::no_force, keeler::no_removal>;

 public:
  explicit probe(keeler::fixed_orbit_planets<> s) : driver(std::move(s), {2.5}, {}, {}) {}
  std::vector<double> fingerprint() const { return fingerprint_of(keeler::integrator_kind{100}, {options().dt}); }
  void record(std::vector<keeler::removal_record<>> r, double dir) { record_removals(std::move(r), dir); }
};

keeler::removal_record<> removed(std::int64_t id, double t) {
  keeler::removal_record<> r;
  r.id = id, r.t = t, r.cause = keeler::removal_cause::other;
  return r;
}
}  // namespace

TEST_CASE("the fingerprint: the kind, the integrator's settings, then the masses", "[driver]") {
  const double gm_star = keeler::constants::G * 2.3, gm_pl = 0.0377;
  const keeler::fixed_orbit_planets<> sys(
      gm_star,
      {{gm_pl, keeler::state_from_elements(keeler::orbital_elements<>{109.0, 0.1, 0, 0, 0, 0}, gm_star + gm_pl)}});
  CHECK(probe(sys).fingerprint() == std::vector<double>{100.0, 2.5, gm_star, gm_pl});
  // The library's integrators name theirs: the kinds differ, so neither continues the other's checkpoint.
  const auto wh = keeler::wisdom_holman(sys, {.dt = 3.0}).fingerprint();
  const auto bs = keeler::bulirsch_stoer(sys).fingerprint();
  CHECK(wh.front() == double(int(keeler::integrator_kind::wisdom_holman)));
  CHECK(bs.front() == double(int(keeler::integrator_kind::bulirsch_stoer)));
  CHECK(wh[1] == 3.0);
  CHECK(wh.back() == gm_pl);
  CHECK(bs.back() == gm_pl);
}

TEST_CASE("removals: each call's in the order of its run (time, then id), after the earlier calls'", "[driver]") {
  probe p(keeler::fixed_orbit_planets<>(keeler::constants::G, {}));
  p.record({removed(5, 3.0), removed(2, 1.0), removed(4, 3.0)}, 1.0);
  p.record({removed(1, -1.0), removed(3, -2.0)}, -1.0);  // a backward run: later is more negative
  std::vector<std::int64_t> ids;
  for (const auto& r : p.removals()) ids.push_back(r.id);
  CHECK(ids == std::vector<std::int64_t>{2, 4, 5, 1, 3});
}

TEST_CASE("the integrators' shared checks name the value and the rule", "[driver]") {
  CHECK_THROWS_WITH(keeler::detail::check_threads("x", 0), "x: options.threads = 0 must be >= 1");
  CHECK_THROWS_WITH(keeler::detail::check_span("y", 0.0, HUGE_VAL), Catch::Contains("y: t1 = inf must be finite"));
  CHECK_NOTHROW(keeler::detail::check_span("y", 0.0, -1.0));
}

TEST_CASE("statistics of threads add up", "[driver]") {
  std::vector<keeler::bulirsch_stoer_stats> parts(3);
  for (std::size_t k = 0; k < parts.size(); ++k)
    parts[k].accepted = k + 1, parts[k].rejected = 2 * k, parts[k].rhs = 10, parts[k].observation_rhs = k;
  const auto total = keeler::detail::sum_stats<keeler::bulirsch_stoer_stats>(parts);
  CHECK(total.accepted == 6);
  CHECK(total.rejected == 6);
  CHECK(total.rhs == 30);
  CHECK(total.observation_rhs == 3);
  CHECK(total.lane_evaluations == 0);
}
