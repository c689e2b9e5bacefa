// The hot loops a user's build must vectorize: the batched Kepler drift, the
// Wisdom-Holman kick and the removal checks, instantiated as the map
// instantiates them.
// tests/vectorize/check.cmake compiles this with the compiler's
// vectorization report and finds each loop marked "vectorizes:" in the
// headers among the loops reported vectorized.
#include <keeler/keeler.hpp>

keeler::batch_drift_result drift(keeler::particle_batch<double>& b, double dt, double gm) {
  return keeler::kepler_drift(b, dt, gm);
}

void kepler_map(keeler::particle_batch<double>& b) {
  const keeler::massive_body<> planet{0.0377, {{109, 0, 0}, {0, 0.96, 0}}};
  keeler::wisdom_holman wh(keeler::fixed_orbit_planets<>(90.8, {planet}), {.dt = 41.0});
  wh.integrate(b, 0.0, 410.0);
}

void kepler_map_with_removal(keeler::particle_batch<double>& b) {
  const keeler::massive_body<> planet{0.0377, {{109, 0, 0}, {0, 0.96, 0}}};
  keeler::wisdom_holman wh(keeler::fixed_orbit_planets<>(90.8, {planet}), {.dt = 41.0}, keeler::no_force{},
                           keeler::hill_or_distance(1000.0));
  wh.integrate(b, 0.0, 410.0);
}

// The map's own planets (barycentric): the drift hands the kick 1/r^3 for
// its Kepler term.
void nbody_map(keeler::particle_batch<double>& b) {
  const keeler::massive_body<> planet{0.0377, {{109, 0, 0}, {0, 0.96, 0}}};
  keeler::wisdom_holman wh(keeler::nbody_planets<>(90.8, {planet}), {.dt = 41.0}, keeler::no_force{},
                           keeler::hill_or_distance(1000.0));
  wh.integrate(b, 0.0, 410.0);
}

// Bulirsch-Stoer's lanes, each at its own time: the planets' positions from
// the fixed orbits' table and from the table of planets that interact.
void bulirsch_stoer_fixed(keeler::particle_batch<double>& b) {
  const keeler::massive_body<> planet{0.0377, {{109, 0, 0}, {0, 0.96, 0}}};
  keeler::bulirsch_stoer bs(keeler::fixed_orbit_planets<>(90.8, {planet}), {}, keeler::radiation_force<>{});
  bs.integrate(b, 0.0, 410.0);
}

void bulirsch_stoer_ephemeris(keeler::particle_batch<double>& b) {
  const keeler::massive_body<> planet{0.0377, {{109, 0, 0}, {0, 0.96, 0}}};
  keeler::bulirsch_stoer bs(keeler::nbody_planets<>(90.8, {planet}), {}, keeler::radiation_force<>{});
  bs.integrate(b, 0.0, 410.0);
}
