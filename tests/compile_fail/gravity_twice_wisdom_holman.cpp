// Gravity counted twice: every integrator includes the planetary system's
// gravity, so point_mass_gravity in the force policy is a compile error.
#include <keeler/keeler.hpp>
int main() {
  keeler::nbody_planets<> sys(keeler::constants::G, {});
#ifdef KEELER_CORRECT
  keeler::wisdom_holman wh(sys, {.dt = 1.0}, keeler::no_force{});
#else
  keeler::wisdom_holman wh(sys, {.dt = 1.0}, keeler::force_sum<keeler::point_mass_gravity>{});
#endif
  (void)wh;
}
