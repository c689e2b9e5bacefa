// A removal rule must be default-constructible and have flag(...).
#include <keeler/keeler.hpp>
struct far_away {
#ifdef KEELER_CORRECT
  void flag(const keeler::body_field<>&, const keeler::particle_view<>&, keeler::removal_cause*, std::int32_t*) const {}
#else
  double r_max = 1e4;
#endif
};
int main() {
  keeler::nbody_planets<> sys(keeler::constants::G, {});
  keeler::wisdom_holman wh(sys, {.dt = 1.0}, keeler::no_force{}, far_away{});
  (void)wh;
}
