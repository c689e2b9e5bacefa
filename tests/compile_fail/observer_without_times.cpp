// An observer must say when it wants the particles (times(t0, t1)); a bare
// callable is not one: wrap it with keeler::observe_every or observe_at.
#include <keeler/keeler.hpp>
int main() {
  keeler::fixed_orbit_planets<> sys(keeler::constants::G, {});
  keeler::bulirsch_stoer bs(sys);
  keeler::particle_batch<> b;
  auto look = [](double, const keeler::particle_batch<>&) {};
#ifdef KEELER_CORRECT
  bs.integrate(b, 0.0, 1.0, keeler::observe_every(0.5, look));
#else
  bs.integrate(b, 0.0, 1.0, look);
#endif
}
