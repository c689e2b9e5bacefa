// Gravity counted twice in Bulirsch-Stoer, with a drag term beside it.
#include <keeler/keeler.hpp>
struct drag {
  static constexpr bool velocity_dependent = true;
  void add_acceleration(const keeler::body_field<>&, const keeler::particle_view<>& p,
                        const keeler::acceleration_view<>& a) const {
    for (std::size_t i = 0; i < p.n; ++i) a.ax[i] -= 0.1 * p.vx[i];
  }
};
int main() {
  keeler::fixed_orbit_planets<> sys(keeler::constants::G, {});
#ifdef KEELER_CORRECT
  keeler::bulirsch_stoer bs(sys, {}, keeler::force_sum<drag>{});
#else
  keeler::bulirsch_stoer bs(sys, {}, keeler::force_sum<keeler::point_mass_gravity, drag>{});
#endif
  (void)bs;
}
