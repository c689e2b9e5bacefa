// An integrator that says it carries its planets through a checkpoint must
// be able to take them back (reset_system); run_checkpointed refuses one
// that cannot.
#include <keeler/keeler.hpp>

#include <vector>

struct my_integrator {
  using scalar_type = double;
  using system_type = keeler::nbody_planets<>;
  using options_type = int;
  using stats_type = int;
  static constexpr keeler::integrator_kind kind{100};
  static constexpr bool carries_planets = true;
  template <class Observer = keeler::no_observer>
  int integrate(keeler::particle_batch<>&, double, double, Observer&& = {}) {
    return 0;
  }
  const std::vector<keeler::removal_record<>>& removals() const { return r; }
  const system_type& system() const { return s; }
  std::vector<double> fingerprint() const { return {100.0}; }
#ifdef KEELER_CORRECT
  void reset_system(system_type x) { s = std::move(x); }
#endif
  std::vector<keeler::removal_record<>> r;
  system_type s{keeler::constants::G, {}};
};

int main() {
  my_integrator i;
  keeler::particle_batch<> b;
  (void)keeler::run_checkpointed(i, b, 0.0, 1.0, {.dir = "x", .chunk = 1.0});
}
