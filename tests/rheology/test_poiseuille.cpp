// Plane Poiseuille flow of generalised Newtonian fluids between half-way bounce-back walls,
// driven by a body force g (lattice units, rho = 1). Walls at z = 1/2 and z = H + 1/2, so the
// centre is z_c = (H + 1)/2, the half-width h = H/2, and y = z - z_c. The shear stress is
// sigma(y) = rho g |y| (force balance), and the analytic profiles follow from the laws:
//   power law   K |u'|^n = rho g |y|:
//               u(y) = n/(n+1) (rho g/K)^(1/n) (h^(1+1/n) - |y|^(1+1/n))
//   Bingham     mu_p |u'| = rho g |y| - tau_0 for |y| > y0 = tau_0/(rho g), plug for |y| <= y0:
//               u(y) = rho g/(2 mu_p) (h^2 - y^2) - tau_0/mu_p (h - |y|),   u(|y| <= y0) = u(y0)
//   HB          K |u'|^n = rho g |y| - tau_0 for |y| > y0:
//               u(y) = n/(n+1) / (rho g K^(1/n)) [(rho g h - tau_0)^(1+1/n) - (rho g |y| - tau_0)^(1+1/n)],
//               u(|y| <= y0) = u(y0)                       (Bird, Armstrong & Hassager 1987, ch. 4)
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "lbm/rheology/cell_policies.hpp"
#include "rheology_test_util.hpp"

using namespace lbm;

namespace {

// The cap of the bi-viscous regularisation relative to the yielded viscosity. It cannot be made
// arbitrarily large with Guo forcing: in a steady force-driven plug the second moment of the
// forcing term accumulates in Pi^neq as (tau - 1/2)(uF + Fu) (fixed point of one collision,
// Pi' = (1 - w) Pi + (1 - w/2)(uF + Fu)), a frame-dependent normal stress that grows with tau.
// The plug stays unyielded only while 2 (tau_cap - 1/2) |u| |F| << 3 tau_0; with a cap of
// 1000 mu_p (tau_cap = 300) every plug cell was measured marginally yielded at tau ~ 100-280.
// 100 mu_p keeps the plug within a cell and the velocity error below 1% (docs/scene_rheology.md).
constexpr double kCapRatio = 100.0;

double u_power(double y, double h, double g, double K, double n) {
  return n / (n + 1.0) * std::pow(g / K, 1.0 / n) * (std::pow(h, 1.0 + 1.0 / n) - std::pow(std::fabs(y), 1.0 + 1.0 / n));
}
double u_bingham(double y, double h, double g, double ty, double mp) {
  const double ay = std::fmax(std::fabs(y), ty / g);
  return g / (2.0 * mp) * (h * h - ay * ay) - ty / mp * (h - ay);
}
double u_hb(double y, double h, double g, double ty, double K, double n) {
  const double ay = std::fmax(std::fabs(y), ty / g), e = 1.0 + 1.0 / n;
  return n / (n + 1.0) / (g * std::pow(K, 1.0 / n)) * (std::pow(g * h - ty, e) - std::pow(g * ay - ty, e));
}

struct Result {
  double l2 = 0;              // || u - u_a ||_2 / || u_a ||_2
  double plug_half_width = 0; // half the number of unyielded (capped) cells
  RheologyStats stats;
  long steps = 0;
};

Result poiseuille(const RheologyParams& rp, int H, double g, const std::function<double(double)>& exact,
                  CollisionModel model = CollisionModel::trt) {
  const rtest::Threads serial(1);
  FluidParams p;
  p.model = model;
  p.tau = 0.8;  // initial relaxation time only; the provider sets tau per cell
  p.gravity = {g, 0.0, 0.0};
  p.rheology = rp;
  FluidSolver<double> s(rtest::channel(1, 1, H), p);
  Result r;
  // change per 1000 steps below 1e-11: the residual transient is ~1e-9 of umax, far below the errors measured
  r.steps = rtest::run_to_steady(s, 1e-11, 4000000, 1000);
  const auto u = rtest::profile_x(s);
  double e2 = 0, n2 = 0;
  const double zc = 0.5 * (H + 1);
  for (int z = 1; z <= H; ++z) {
    const double ua = exact(z - zc);
    e2 += (u[z - 1] - ua) * (u[z - 1] - ua);
    n2 += ua * ua;
  }
  r.l2 = std::sqrt(e2 / n2);
  r.stats = s.rheology_stats();
  int unyielded = 0;
  for (int z = 1; z <= H; ++z) unyielded += (s.rheology_state()[s.grid().index(1, 1, z)] & rheology::kCapped) != 0;
  r.plug_half_width = 0.5 * unyielded;
  return r;
}

// Power-law channel with wall relaxation time tau_w and centreline velocity umax, at H cells:
// gd_w = umax (n+1)/(n h), K = sigma_w / gd_w^n with sigma_w = mu_w gd_w, g = sigma_w / h.
Result power_law_channel(double n, int H, double* l2_out = nullptr) {
  const double h = 0.5 * H, umax = 0.02, mu_w = (0.8 - 0.5) / 3.0;
  const double gd_w = umax * (n + 1.0) / (n * h), sigma_w = mu_w * gd_w, g = sigma_w / h;
  const double K = sigma_w / std::pow(gd_w, n);
  RheologyParams rp;
  rp.model = RheologyModel::power_law;
  rp.consistency = K;
  rp.flow_index = n;
  rp.viscosity_cap = 1e3 * mu_w;  // only the centreline of n < 1 reaches it (zero shear there)
  const Result r = poiseuille(rp, H, g, [&](double y) { return u_power(y, h, g, K, n); });
  if (l2_out) *l2_out = r.l2;
  return r;
}

}  // namespace

TEST(Poiseuille, PowerLawShearThinningHalf) {
  const double n = 0.5;
  const Result r16 = power_law_channel(n, 16), r32 = power_law_channel(n, 32), r48 = power_law_channel(n, 48);
  std::printf("power law n = %.1f: L2 = %.3e (16), %.3e (32), %.3e (48); steps at 32: %ld\n", n, r16.l2, r32.l2, r48.l2,
              r32.steps);
  EXPECT_LE(r32.l2, 1e-2);
  EXPECT_LT(r32.l2, r16.l2);
  EXPECT_LT(r48.l2, r32.l2);
  EXPECT_EQ(r32.stats.clamped(), 0u);
}

TEST(Poiseuille, PowerLawShearThickeningThreeHalves) {
  const double n = 1.5;
  const Result r16 = power_law_channel(n, 16), r32 = power_law_channel(n, 32), r48 = power_law_channel(n, 48);
  std::printf("power law n = %.1f: L2 = %.3e (16), %.3e (32), %.3e (48); steps at 32: %ld\n", n, r16.l2, r32.l2, r48.l2,
              r32.steps);
  EXPECT_LE(r32.l2, 1e-2);
  EXPECT_LT(r32.l2, r16.l2);
  EXPECT_LT(r48.l2, r32.l2);
  EXPECT_EQ(r32.stats.clamped(), 0u);
}

TEST(Poiseuille, BinghamAtTwoBinghamNumbers) {
  // Bn = tau_0 h / (mu_p U_N) with U_N = rho g h^2/(2 mu_p) the Newtonian centreline velocity;
  // the plug half-width is y0 = tau_0/(rho g) = (Bn/2) h.
  const int H = 32;
  const double h = 0.5 * H, mp = 0.1;
  for (double y0_over_h : {0.25, 0.5}) {
    // choose g so that the plug moves at 0.02
    const double g = 0.02 * 2.0 * mp / (h * h * (1.0 - y0_over_h) * (1.0 - y0_over_h));
    const double ty = g * y0_over_h * h, Bn = 2.0 * y0_over_h;
    RheologyParams rp;
    rp.model = RheologyModel::bingham;
    rp.yield_stress = ty;
    rp.plastic_viscosity = mp;
    rp.viscosity_cap = kCapRatio * mp;
    const Result r = poiseuille(rp, H, g, [&](double y) { return u_bingham(y, h, g, ty, mp); });
    std::printf("Bingham Bn = %.2f: L2 = %.3e, plug half-width %.1f cells (exact %.2f), steps %ld\n", Bn, r.l2,
                r.plug_half_width, y0_over_h * h, r.steps);
    EXPECT_LE(r.l2, 2e-2) << "Bn = " << Bn;
    EXPECT_NEAR(r.plug_half_width, y0_over_h * h, 1.0) << "Bn = " << Bn;
    EXPECT_EQ(r.stats.clamped(), 0u);
  }
}

TEST(Poiseuille, HerschelBulkleyShearThinningWithYieldStress) {
  const int H = 32;
  const double h = 0.5 * H, n = 0.6, y0_over_h = 0.3;
  // wall stress sigma_w = g h; pick K so that mu at the wall ~ 0.1 and the plug velocity ~ 0.02
  const double umax = 0.02;
  // u_plug = n/(n+1) (g h - ty)^(1+1/n) / (g K^(1/n)) with ty = y0 g h: solve for K at given g
  const double g = 4e-5, ty = y0_over_h * g * h;
  const double K = std::pow(n / (n + 1.0) * std::pow(g * h - ty, 1.0 + 1.0 / n) / (g * umax), n);
  RheologyParams rp;
  rp.model = RheologyModel::herschel_bulkley;
  rp.yield_stress = ty;
  rp.consistency = K;
  rp.flow_index = n;
  const double gd_w = std::pow((g * h - ty) / K, 1.0 / n), mu_w = g * h / gd_w;  // apparent viscosity at the wall
  rp.viscosity_cap = kCapRatio * mu_w;
  const Result r = poiseuille(rp, H, g, [&](double y) { return u_hb(y, h, g, ty, K, n); });
  std::printf("HB n = %.1f: L2 = %.3e, plug half-width %.1f cells (exact %.2f), steps %ld\n", n, r.l2, r.plug_half_width,
              y0_over_h * h, r.steps);
  EXPECT_LE(r.l2, 2e-2);
  EXPECT_NEAR(r.plug_half_width, y0_over_h * h, 1.0);
}
