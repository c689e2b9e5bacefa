// A velocity-dependent force in the symplectic map needs the explicit
// opt-in midpoint_kick<F>.
#include <keeler/keeler.hpp>
int main() {
  keeler::nbody_planets<> sys(keeler::constants::G, {});
#ifdef KEELER_CORRECT
  keeler::wisdom_holman wh(sys, {.dt = 1.0}, keeler::midpoint_kick<keeler::radiation_force<>>{});
#else
  keeler::wisdom_holman wh(sys, {.dt = 1.0}, keeler::radiation_force<>{});
#endif
  (void)wh;
}
