// kepler_orbit: a planet's orbit about Fomalhaut propagated with keeler's
// Kepler drift, checked at every step against the analytic solution
// (mean anomaly advancing at the mean motion n).
//
//   kepler_orbit [steps]
//
// Prints one line per step: time (yr), x, y (au), r (au), true anomaly (rad),
// the position error against the analytic orbit (au) and the relative
// energy error. Fomalhaut b-like orbit: a = 115 au, e = 0.1, 2.3 Msun.
#include <keeler/keeler.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::stoi(argv[1]) : 24;
  const double gm = keeler::constants::G * 2.3;  // Msun au^3 / yr^2
  const keeler::orbital_elements<> el{115.0, 0.1, 0.0, 0.0, 0.0, 0.0};
  const double n = std::sqrt(gm / (el.a * el.a * el.a));
  const double period = 2 * std::numbers::pi / n;
  const double dt = period / 12;
  auto s = keeler::state_from_elements(el, gm);
  const double e0 = 0.5 * s.v.squaredNorm() - gm / s.r.norm();
  std::printf("# a = %.1f au, e = %.2f, M_star = 2.3 Msun, period = %.3f yr, dt = %.3f yr\n", el.a, el.e, period, dt);
  std::printf("# %10s %12s %12s %10s %9s %11s %11s\n", "t_yr", "x_au", "y_au", "r_au", "f_rad", "pos_err_au", "dE/E");
  double worst = 0;
  for (int k = 1; k <= steps; ++k) {
    const auto res = keeler::kepler_drift(s, dt, gm);
    if (!res.ok()) {
      std::fprintf(stderr, "kepler_orbit: drift failed at step %d\n", k);
      return EXIT_FAILURE;
    }
    const double t = k * dt;
    const auto ref = keeler::state_from_elements(
        keeler::orbital_elements<>::from_mean_anomaly(el.a, el.e, el.inc, el.Omega, el.omega, n * t), gm);
    const double err = (s.r - ref.r).norm();
    worst = err > worst ? err : worst;
    const double en = 0.5 * s.v.squaredNorm() - gm / s.r.norm();
    const auto now = keeler::elements_from_state(s, gm);
    std::printf("  %10.3f %12.6f %12.6f %10.6f %9.5f %11.3e %11.3e\n", t, s.r.x(), s.r.y(), s.r.norm(), now.f, err,
                (en - e0) / std::abs(e0));
  }
  std::printf("# worst position error %.3e au over %d steps\n", worst, steps);
  return worst < 1e-9 ? EXIT_SUCCESS : EXIT_FAILURE;
}
