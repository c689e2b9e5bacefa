// blowout_grain: dust grains released at rest relative to a parent body on a
// circular orbit at 130 au about Fomalhaut (2.3 Msun), for several beta,
// integrated with radiation pressure and Poynting-Robertson drag (keeler's
// Bulirsch-Stoer, eps = 1e-10) for 10^4 yr — all sizes in one batch and one
// run, each grain with its own beta.
//
//   blowout_grain
//
// Prints per beta the grain's osculating e and a (about G M (1 - beta)) after
// the run against e = beta / (1 - beta), a = R / (1 - e) (Chiang et al. 2009,
// eqs. e and a), or where it passed r = 3000 au if it escaped (beta >= 1/2
// is unbound; 0.6 and 0.9 here, away from the parabolic 1/2).
// The difference is PR drag, which shrinks a and e; the program exits
// nonzero if a bound grain is further from the theory than twice the
// orbit-averaged PR change over the run (Wyatt & Whipple 1950: da/dt =
// -(eta/a)(2 + 3e^2)/(1 - e^2)^(3/2), de/dt = -(5 eta/2a^2) e/(1 - e^2)^(1/2),
// eta = G M beta / c) plus 1e-6, or if an unbound one stayed.
#include <keeler/keeler.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>

int main() {
  const double gm = keeler::constants::G * 2.3, R = 130.0, t_end = 1e4;
  const keeler::cartesian_state<> parent{{R, 0, 0}, {0, std::sqrt(gm / R), 0}};
  std::printf("# grain released from a circular parent at %.0f au, 2.3 Msun, %.0e yr with PR drag\n", R, t_end);
  std::printf("# %6s %10s %10s %10s %10s %10s %s\n", "beta", "e", "e_theory", "a_au", "a_theory", "PR_da_au", "status");
  const double betas[] = {0.0, 0.05, 0.1, 0.2, 0.4, 0.6, 0.9};
  keeler::particle_batch<> grains;
  for (int k = 0; k < 7; ++k) grains.push_back(k, parent, betas[k]);
  keeler::bulirsch_stoer bs(keeler::fixed_orbit_planets<>(gm, {}), {.eps_rel = 1e-10}, keeler::radiation_force<>{},
                            keeler::hill_or_distance(3000.0));
  bs.integrate(grains, 0.0, t_end);
  bool ok = true;
  std::size_t left = 0;
  for (int k = 0; k < 7; ++k) {
    const double beta = betas[k];
    if (left >= grains.size() || grains.id(left) != k) {  // removed: find its record
      for (const auto& rec : bs.removals())
        if (rec.id == k)
          std::printf("  %6.2f %10s %10s %10s %10s %10s escaped: r = %.0f au at t = %.0f yr\n", rec.beta, "-", "-", "-",
                      "-", "-", rec.heliocentric.r.norm(), rec.t);
      ok &= beta >= 0.5;
      continue;
    }
    const auto el = keeler::grain_elements(grains, left++, gm);  // about G M (1 - beta)
    const double e_th = beta / (1 - beta), a_th = R / (1 - e_th);
    const bool bound = beta < 0.5;
    const double eta = gm * beta / keeler::constants::c, one_e2 = (1 - e_th) * (1 + e_th);
    const double da = eta / a_th * (2 + 3 * e_th * e_th) / std::pow(one_e2, 1.5) * t_end;
    const double de = 2.5 * eta / (a_th * a_th) * e_th / std::sqrt(one_e2) * t_end;
    std::printf("  %6.2f %10.6f %10.6f %10.4f %10.4f %10.4f %s\n", beta, el.e, e_th, el.a, a_th, -da,
                bound ? "bound" : "bound?!");
    ok &= bound && std::abs(el.e - e_th) <= 2 * de + 1e-6 && std::abs(el.a - a_th) <= 2 * da + 1e-6 * a_th;
  }
  return ok ? EXIT_SUCCESS : EXIT_FAILURE;
}
