// Moving spheres: a neutrally buoyant sphere stays put; a heavy sphere reaches the Schiller-Naumann
// terminal velocity. Both run the full coupled step (coverage -> PSM fluid -> forces -> DEM).
#include <cmath>
#include <gtest/gtest.h>

#include "psm_fixture.hpp"

using namespace psmtest;

namespace {

struct Settle {
  double u_mean, u_sn, re;
  double drift;  // |x - x0| / d
};

// Sphere of density ratio s in a box periodic in x, y with a bed and a lid (z walls).
Settle settle(double s, int W, int H, double d, double tau, double g_lb, int steps, int avg) {
  const lbm::UnitConverter units(1e-3, 1e-3, 1000.0);  // lattice velocity = SI velocity
  const double g = units.acceleration_to_si(g_lb);
  lbm::FluidParams fp;
  fp.model = lbm::CollisionModel::trt;
  fp.tau = tau;
  fp.gravity = {0.0, 0.0, -g_lb};
  lbm::FluidSolver<double> fluid(box(W, W, H, {true, true, false}), fp);
  fluid.initialize([&](int, int, int z, double& rho, std::array<double, 3>& u) {
    rho = 1.0 + 3.0 * g_lb * (0.5 * H - (z - 0.5));
    u = {0, 0, 0};
  });
  auto dem = dem_system(s * units.rho_ref(), {0, 0, -g});
  const double z0 = H - 1.5 * d - 2;
  const dem::Vec3 x0 = at(units, 0.5 * W + 0.3, 0.5 * W + 0.1, z0);
  dem->add_particle({x0, units.length_to_si(0.5 * d), 0, false});
  coupling::CouplingParams cp;
  cp.dem_substeps = 2;
  coupling::CoupledStep<double> cs(fluid, *dem, units, cp);
  double um = 0.0;
  for (int k = 0; k < steps; ++k) {
    cs.step();
    if (k >= steps - avg) um += dem->particles().v[0].z / avg;
  }
  const double nu = (tau - 0.5) / 3.0;
  // Schiller-Naumann: (s - 1) V g = 1/2 U^2 A C_D K, C_D = 24/Re (1 + 0.15 Re^0.687), solved for U.
  // K: the box is periodic in x and y, a (dilute) simple-cubic array of settling spheres with a
  // return flow; its drag is raised by Hasimoto's (1959) factor K = 1/(1 - 1.7601 phi^(1/3) + phi
  // - 1.5593 phi^2) (exact for Stokes flow; applied to the whole drag, an upper bound of the
  // hindrance at Re ~ 1-10, where the wake weakens the interaction). phi = V / (W W H).
  const double phi = M_PI / 6.0 * d * d * d / (double(W) * W * H);
  const double K = 1.0 / (1.0 - 1.7601 * std::cbrt(phi) + phi - 1.5593 * phi * phi);
  double U = 1e-3;
  for (int it = 0; it < 200; ++it) {
    const double re = U * d / nu;
    const double cd = K * 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687));
    U = std::sqrt((s - 1.0) * g_lb * (2.0 * d / 3.0) * 2.0 / cd);
  }
  return {-units.velocity_to_lattice(um), U, U * d / nu, norm(dem->particles().x[0] - x0) / units.length_to_si(d)};
}

}  // namespace

TEST(PsmSettling, NeutrallyBuoyantSphereStaysPut) {
  const auto r = settle(1.0, 24, 40, 8.0, 0.8, 2e-4, 2000, 500);
  std::printf("[neutral] displacement after 2000 steps: %.2e d, mean vertical velocity %.2e (lattice)\n", r.drift, r.u_mean);
  EXPECT_LT(r.drift, 0.01);
}

TEST(PsmSettling, HeavySphereTerminalVelocitySchillerNaumann) {
#ifdef DEBRIS_PSM_LONG
  const int W = 64, H = 200;
  const double d = 10.0;
#else
  const int W = 40, H = 140;
  const double d = 8.0;
#endif
  for (double gl : {1.5e-4, 4.5e-4}) {
    const auto r = settle(2.5, W, H, d, 0.6, gl, 2200, 600);
    std::printf("[terminal] d = %.0f, W = %d: U = %.5f, Schiller-Naumann %.5f (Re %.1f), error %+.2f%%\n", d, W, r.u_mean,
                r.u_sn, r.re, 100.0 * (r.u_mean / r.u_sn - 1.0));
    EXPECT_NEAR(r.u_mean / r.u_sn, 1.0, 0.10);
  }
}
