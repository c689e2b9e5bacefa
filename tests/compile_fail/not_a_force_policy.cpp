// A type that is not a force policy (no velocity_dependent, no
// add_acceleration) given as the Force parameter.
#include <keeler/keeler.hpp>
struct thrust {
  double magnitude;
#ifdef KEELER_CORRECT
  static constexpr bool velocity_dependent = false;
  void add_acceleration(const keeler::body_field<>&, const keeler::particle_view<>& p,
                        const keeler::acceleration_view<>& a) const {
    for (std::size_t i = 0; i < p.n; ++i) a.az[i] += magnitude;
  }
#endif
};
int main() {
  keeler::fixed_orbit_planets<> sys(keeler::constants::G, {});
  keeler::bulirsch_stoer bs(sys, {}, thrust{1e-6});
  (void)bs;
}
