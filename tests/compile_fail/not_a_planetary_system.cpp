// The first parameter must be a planetary system (an ephemeris or
// nbody_planets), not, say, a bare list of bodies.
#include <keeler/keeler.hpp>
int main() {
#ifdef KEELER_CORRECT
  keeler::fixed_orbit_planets<> sys(keeler::constants::G, {});
#else
  std::vector<keeler::massive_body<>> sys;
#endif
  keeler::bulirsch_stoer<decltype(sys)> bs(sys);
  (void)bs;
}
