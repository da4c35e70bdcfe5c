// Body-force Poiseuille and Couette flow between half-way bounce-back walls (DESIGN 5.2-5.3).
// Walls at z = 1/2 and z = H + 1/2 (cell centres z = 1..H), so with h = z - 1/2:
//   Poiseuille: u(h) = g h (H - h) / (2 nu),   Couette: u(h) = U h / H.
#include <gtest/gtest.h>

#include <cmath>

#include "lbm_test_util.hpp"

using namespace lbm;

namespace {

double poiseuille_l2(CollisionModel model, double tau, int H, double* max_rel = nullptr) {
  const double nu = (tau - 0.5) / 3.0, umax = 0.01;
  const double g = 8.0 * nu * umax / (double(H) * H);
  FluidParams p;
  p.model = model;
  p.tau = tau;
  p.gravity = {g, 0.0, 0.0};
  FluidSolver<double> s(test::channel(1, 1, H), p);
  const double t_visc = double(H) * H / (M_PI * M_PI * nu);  // decay time of the slowest mode
  test::run_to_steady(s, 1e-17, long(40 * t_visc) + 1000);
  const auto u = test::profile_x(s);
  double e2 = 0, r2 = 0, emax = 0;
  for (int z = 1; z <= H; ++z) {
    const double h = z - 0.5, ua = g * h * (H - h) / (2.0 * nu);
    e2 += (u[z - 1] - ua) * (u[z - 1] - ua);
    r2 += ua * ua;
    emax = std::fmax(emax, std::fabs(u[z - 1] - ua) / umax);
  }
  if (max_rel) *max_rel = emax;
  return std::sqrt(e2 / r2);
}

}  // namespace

TEST(Poiseuille, TrtMagicIsExactForAnyTau) {
  // Ginzburg & d'Humieres (2003): with Lambda = 3/16 the bounce-back wall sits exactly half-way.
  for (double tau : {0.51, 0.6, 0.8, 1.0, 2.0, 5.0}) {
    double emax = 0;
    const double l2 = poiseuille_l2(CollisionModel::trt, tau, tau < 0.55 ? 6 : 12, &emax);
    EXPECT_LT(l2, 1e-10) << "tau = " << tau;
    EXPECT_LT(emax, 1e-10) << "tau = " << tau;
  }
}

TEST(Poiseuille, BgkConvergesAtSecondOrder) {
  const double tau = 1.5;  // BGK wall slip grows with tau: a visible, resolution-dependent error
  const double e8 = poiseuille_l2(CollisionModel::bgk, tau, 8);
  const double e16 = poiseuille_l2(CollisionModel::bgk, tau, 16);
  const double e32 = poiseuille_l2(CollisionModel::bgk, tau, 32);
  EXPECT_GT(e8, 1e-4);  // the error is real, so the order below is meaningful
  const double o1 = std::log2(e8 / e16), o2 = std::log2(e16 / e32);
  EXPECT_NEAR(o1, 2.0, 0.15);
  EXPECT_NEAR(o2, 2.0, 0.15);
}

TEST(Couette, LinearProfileBetweenMovingLidAndBed) {
  for (CollisionModel m : {CollisionModel::bgk, CollisionModel::trt}) {
    const int H = 16;
    const double U = 0.02;
    FluidParams p;
    p.model = m;
    p.tau = 0.8;
    FluidSolver<double> s(test::channel(1, 1, H), p);
    s.set_wall_velocity(1, {U, 0.0, 0.0});
    const double nu = (p.tau - 0.5) / 3.0;
    test::run_to_steady(s, 1e-17, long(40 * H * H / (M_PI * M_PI * nu)) + 1000);
    const auto u = test::profile_x(s);
    for (int z = 1; z <= H; ++z) EXPECT_NEAR(u[z - 1], U * (z - 0.5) / H, 1e-12 * U + 1e-15) << "z = " << z;
    // The lid drags the fluid, the fluid drags the bed: equal and opposite shear, nu dU/dz per area.
    const double shear = nu * U / H * 1.0;  // rho = 1, area = 1 cell
    EXPECT_NEAR(s.wall_force(0)[0], shear, 1e-3 * shear);
    EXPECT_NEAR(s.wall_force(1)[0], -shear, 1e-3 * shear);
  }
}
