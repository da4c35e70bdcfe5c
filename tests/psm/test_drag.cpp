// Drag of fixed spheres in periodic boxes, driven by a body force on the fluid (Stokes flow):
// Zick & Homsy (1982) simple-cubic arrays and the dilute (Hasimoto) limit.
// Normalisation (header of data/reference/zick_homsy_1982_sc.csv): F = 6 pi mu a K U_s, U_s the
// superficial velocity; with a body force f on the fluid and no mean pressure gradient the force on
// the sphere is F_p = f (1 - phi) L^3 and K = F_p / ((1 - phi) 6 pi mu a U_s).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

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

// The CTest set: d ~ 12 at three solid fractions (5%) and d ~ 8 (10%).
// With B = E (lbm/psm/solid_coverage.hpp, Weighting) it passes: +1.7, +1.0, +0.0% at d ~ 12 and
// -2.1, -8.8% at d ~ 8; the Noble-Torczynski weighting under-predicts K by 5-11% (d ~ 12) and
// 12-23% (d ~ 8) at tau = 1 and fails (docs/psm.md).
TEST(PsmDrag, ZickHomsySimpleCubic) {
  const auto ref = zick_homsy();
  ASSERT_GE(ref.size(), 5u);
  struct Case { double phi; int L; double tol; };
#ifdef DEBRIS_PSM_LONG
  const std::vector<Case> cases = {{0.064, 25, 0.05}, {0.125, 20, 0.05}, {0.216, 17, 0.05}, {0.343, 14, 0.05},
                                   {0.064, 32, 0.05}, {0.125, 26, 0.05}, {0.216, 21, 0.05},
                                   {0.064, 16, 0.10}, {0.125, 13, 0.10}, {0.216, 11, 0.10}};
#else
  const std::vector<Case> cases = {{0.064, 25, 0.05}, {0.125, 20, 0.05}, {0.216, 17, 0.05},
                                   {0.064, 16, 0.10}, {0.216, 11, 0.10}};
#endif
  const char* only = std::getenv("DEBRIS_PSM_ONLY_L");  // sensitivity runs: one box size
  for (const auto& cs : cases) {
    if (only && std::atoi(only) != cs.L) continue;
    const auto r = drag(cs.L, cs.phi, tau_env());
    const double Kref = ref.at(cs.phi);
    const double d = cs.L * std::cbrt(6.0 * cs.phi / pi);
    std::printf("[zick-homsy] phi = %.3f  d/dx = %5.2f  L = %d  K = %7.3f  K_ZH = %7.3f  error %+6.2f%%  (force balance %.5f, %ld steps)\n",
                cs.phi, d, cs.L, r.K, Kref, 100.0 * (r.K / Kref - 1.0), r.balance, r.steps);
    EXPECT_NEAR(r.K / Kref, 1.0, cs.tol) << "phi " << cs.phi << " d " << d;
    EXPECT_NEAR(r.balance, 1.0, 1e-3);  // steady: the sphere carries the whole driving force
  }
}

// Single sphere, dilute periodic array: Stokes drag with Hasimoto's (1959) periodic correction,
// K = 1 / (1 - 1.7601 phi^(1/3) + phi - 1.5593 phi^2) (Sangani & Acrivos 1982 expansion, SC).
// B = E: -0.7% at d = 8 (NT weighting: -7.3%).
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
  EXPECT_NEAR(r.K / Kh, 1.0, 0.05);
}
