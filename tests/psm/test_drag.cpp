// Drag of fixed spheres in periodic boxes, driven by a body force on the fluid (Stokes flow):
// Zick & Homsy (1982) simple-cubic arrays and the dilute (Hasimoto) limit.
// Normalisation (header of data/reference/zick_homsy_1982_sc.csv): F = 6 pi mu a K U_s, U_s the
// superficial velocity; with a body force f on the fluid and no mean pressure gradient the force on
// the sphere is F_p = f (1 - phi) L^3 and K = F_p / ((1 - phi) 6 pi mu a U_s).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "psm_fixture.hpp"

using namespace psmtest;

namespace {

std::map<double, double> zick_homsy() {
  std::ifstream in(std::string(DEBRIS_SOURCE_DIR) + "/data/reference/zick_homsy_1982_sc.csv");
  std::map<double, double> k;
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) { header = true; continue; }
    std::stringstream ss(line);
    std::string a, b;
    std::getline(ss, a, ',');
    std::getline(ss, b, ',');
    k[std::stod(a)] = std::stod(b);
  }
  return k;
}

struct DragResult {
  double K, balance;  // K measured; F_p / (f (1 - phi) L^3)
  double phi;
  long steps;
};

// Periodic cube of L cells, sphere of volume fraction phi at the centre (d = L (6 phi/pi)^(1/3)).
DragResult drag(int L, double phi, double tau) {
  const double d = L * std::cbrt(6.0 * phi / pi);
  const lbm::UnitConverter units(1e-3, 1e-3, 1000.0);  // dx = dt = 1e-3: lattice velocities = SI
  lbm::FluidParams fp;
  fp.model = lbm::CollisionModel::trt;
  fp.tau = tau;
  const double nu = (tau - 0.5) / 3.0;
  const double f = 1e-6;  // lattice body force: Re = U d / nu << 1
  fp.gravity = {f, 0.0, 0.0};
  lbm::FluidSolver<double> fluid(box(L, L, L, {true, true, true}), fp);
  auto dem = dem_system(2500.0, {0, 0, 0});
  const double c = 0.5 * (L + 1) + 0.13;  // off the lattice symmetry on purpose
  dem->add_particle({at(units, c, c - 0.21, c + 0.07), units.length_to_si(0.5 * d), 0, false});
  coupling::CouplingParams cp;
  cp.move_particles = false;
  coupling::CoupledStep<double> cs(fluid, *dem, units, cp);
  double U_old = 0.0, U = 0.0, Fp = 0.0;
  long s = 0;
  const double cells = double(L) * L * L;
  for (; s < 200000; ++s) {
    cs.step();
    if (s % 200 == 199) {
      // superficial velocity: the mean of u_x over the cross-section half a period from the sphere
      // (no covered cell there; by mass conservation the flux is the same through every section)
      const int xp = (int(std::lround(c + 0.5 * L)) - 1) % L + 1;
      double sum = 0.0;
      for (int z = 1; z <= L; ++z)
        for (int y = 1; y <= L; ++y) sum += fluid.velocity(fluid.grid().index(xp, y, z))[0];
      U = sum / (double(L) * L);
      Fp = units.force_to_lattice(cs.hydro_force()[0].x);
      if (std::abs(U - U_old) < 1e-6 * std::abs(U) && s > 2000) break;
      U_old = U;
    }
  }
  const double phi_discrete = cs.psm().stats().solid_volume / cells;
  const double a = 0.5 * d, mu = nu;  // rho = 1
  const double K = Fp / ((1.0 - phi) * 6.0 * pi * mu * a * U);
  (void)phi_discrete;
  return {K, Fp / (f * (1.0 - phi) * cells), phi, s};
}

// tau of the drag runs (1 by default; DEBRIS_PSM_TAU overrides it for the sensitivity runs of docs/psm.md)
double tau_env() {
  const char* e = std::getenv("DEBRIS_PSM_TAU");
  return e ? std::atof(e) : 1.0;
}

}  // namespace

// Tolerances from the resolution study of docs/accuracy_cost.md ("Drag, Zick & Homsy", B = E, tau = 1,
// |K/K_ZH - 1| with the sign):
//   d       4.0     6.0     7.9     11.9    15.9                    (phi = 0.064)
//           -20.6%  -7.2%   -2.1%   +1.2%   +2.0%
//   d               6.0     8.2     11.9    15.6                    (phi = 0.216)
//                   -21.6%  -8.8%   +1.0%   +1.8%
// Below d ~ 12 the drag converges from below: the deficit against the d >= 12 plateau falls at order
// 2.3-3.1 (4 -> 6 -> 8); from d ~ 12 on it overshoots by 1-2% (the boundary cells act in proportion
// to their solid fraction). Hence:
//   d ~ 12: |error| <= 2.5%, the largest |error| over d = 12-16 (2.0%) plus 0.5% for the sub-cell
//           position of the sphere (not varied in the study);
//   d ~ 8:  the deficit bounded by second order from the d = 6 row, e(d) >= e(6) (6/d)^2
//           (-4.1% at phi 0.064, d 7.94; -11.6% at phi 0.216, d 8.19), and at most the plateau's
//           overshoot above (+2.5%).
// Measured with B = E: +1.66, +1.04, +0.02% at d ~ 12 and -2.11, -8.75% at d ~ 8; the
// Noble-Torczynski weighting (-5.4 ... -11.2% at d ~ 12, -12.6 / -23.1% at d ~ 8, docs/psm.md) fails.
TEST(PsmDrag, ZickHomsySimpleCubic) {
  const auto ref = zick_homsy();
  ASSERT_GE(ref.size(), 5u);
  // lo, hi: the accepted range of K/K_ZH - 1
  struct Case { double phi; int L; double lo, hi; };
  auto d_of = [](const Case& c) { return c.L * std::cbrt(6.0 * c.phi / pi); };
  constexpr double kPlateau = 0.025;
  const double e6_064 = -0.072, e6_216 = -0.216;  // the d = 6 rows of the study
  auto d8 = [&](double phi, int L, double e6) {
    Case c{phi, L, 0, kPlateau};
    const double d = d_of(c);
    c.lo = e6 * (6.0 / d) * (6.0 / d);
    return c;
  };
#ifdef DEBRIS_PSM_LONG
  const std::vector<Case> cases = {{0.064, 25, -kPlateau, kPlateau}, {0.125, 20, -kPlateau, kPlateau},
                                   {0.216, 17, -kPlateau, kPlateau}, {0.343, 14, -0.05, 0.05},
                                   {0.064, 32, -kPlateau, kPlateau}, {0.125, 26, -kPlateau, kPlateau},
                                   {0.216, 21, -kPlateau, kPlateau},
                                   d8(0.064, 16, e6_064), {0.125, 13, -0.10, 0.10}, d8(0.216, 11, e6_216)};
#else
  const std::vector<Case> cases = {{0.064, 25, -kPlateau, kPlateau}, {0.125, 20, -kPlateau, kPlateau},
                                   {0.216, 17, -kPlateau, kPlateau}, d8(0.064, 16, e6_064), d8(0.216, 11, e6_216)};
#endif
  // DEBRIS_PSM_ONLY_L (sensitivity runs) keeps one box size; a value that matches no case fails
  // rather than passing with nothing run.
  const char* only = std::getenv("DEBRIS_PSM_ONLY_L");
  int run = 0;
  for (const auto& cs : cases) {
    if (only && std::atoi(only) != cs.L) continue;
    ++run;
    const auto r = drag(cs.L, cs.phi, tau_env());
    const double Kref = ref.at(cs.phi);
    const double d = d_of(cs), e = r.K / Kref - 1.0;
    std::printf("[zick-homsy] phi = %.3f  d/dx = %5.2f  L = %d  K = %7.3f  K_ZH = %7.3f  error %+6.2f%% (accepted %+.1f%% ... %+.1f%%)  (force balance %.5f, %ld steps)\n",
                cs.phi, d, cs.L, r.K, Kref, 100.0 * e, 100.0 * cs.lo, 100.0 * cs.hi, r.balance, r.steps);
    EXPECT_GE(e, cs.lo) << "phi " << cs.phi << " d " << d;
    EXPECT_LE(e, cs.hi) << "phi " << cs.phi << " d " << d;
    EXPECT_NEAR(r.balance, 1.0, 1e-3);  // steady: the sphere carries the whole driving force
  }
  if (only) {
    EXPECT_GT(run, 0) << "DEBRIS_PSM_ONLY_L=" << only << " matches no box size of the set";
  }
}

// Single sphere, dilute periodic array: Stokes drag with Hasimoto's (1959) periodic correction,
// K = 1 / (1 - 1.7601 phi^(1/3) + phi - 1.5593 phi^2) (Sangani & Acrivos 1982 expansion, SC).
// B = E: -0.7% at d = 8 (NT weighting: -7.3%). Accepted: the d ~ 8 band of the phi = 0.064 row
// above, [-7.2% (6/8)^2, +2.5%] = [-4.1%, +2.5%] (the deficit at d ~ 8 grows with phi: -0.7, -2.1,
// -8.8% at phi 0.008, 0.064, 0.216, so the phi = 0.064 bound holds a fortiori).
TEST(PsmDrag, SingleSphereStokesHasimoto) {
#ifdef DEBRIS_PSM_LONG
  const int L = 48;
  const double d = 12.0;
#else
  const int L = 32;
  const double d = 8.0;
#endif
  const double phi = pi / 6.0 * d * d * d / (double(L) * L * L);
  const auto r = drag(L, phi, tau_env());
  const double Kh = 1.0 / (1.0 - 1.7601 * std::cbrt(phi) + phi - 1.5593 * phi * phi);
  std::printf("[stokes] d = %.0f, L = %d, phi = %.5f: K = %.4f, Hasimoto K = %.4f, error %+.2f%%\n", d, L, phi, r.K, Kh,
              100.0 * (r.K / Kh - 1.0));
  EXPECT_GE(r.K / Kh - 1.0, std::min(-0.025, -0.072 * (6.0 / d) * (6.0 / d)));  // d = 12 (long set): the plateau
  EXPECT_LE(r.K / Kh - 1.0, 0.025);
}
