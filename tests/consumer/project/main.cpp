// An outside program using keeler: one period of a circular orbit must
// return to its start. Exit code 0 means keeler was found and works.
#include <keeler/keeler.hpp>

#include <cmath>
#include <cstdio>

int main() {
  const double gm = keeler::constants::G;  // 1 Msun
  keeler::cartesian_state<> s{{1.0, 0.0, 0.0}, {0.0, std::sqrt(gm), 0.0}};
  const double period = 2 * std::acos(-1.0) / std::sqrt(gm);
  if (!keeler::kepler_drift(s, period, gm).ok()) return 2;
  const double err = (s.r - keeler::vec3<>(1.0, 0.0, 0.0)).norm();
  std::printf("keeler %d.%d.%d consumer: |r - r0| after one period = %.3e au\n", keeler::version.major,
              keeler::version.minor, keeler::version.patch, err);
  return err < 1e-12 ? 0 : 1;
}
