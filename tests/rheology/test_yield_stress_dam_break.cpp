// Hard case: Bingham and Herschel-Bulkley dam breaks on the free surface stop where the yield stress balances gravity.
// Thin-span 2D column (width a, height 2a) against the back wall of a tank, on a horizontal bed.
// Shallow-layer yield-stress statics (Liu & Mei 1989; Coussot 1997): a deposit at rest with a free
// end at x = L has rho g h dh/dx = -tau0, h(x) = sqrt(2 tau0 (L - x) / (rho g)); its area
// A = (2/3) sqrt(2 tau0 / (rho g)) L^(3/2) equals the column's, so L = (3 A / (2 sqrt(2 tau0/(rho g))))^(2/3).
// The deposit here is not shallow (h(0)/L ~ 0.3) and the bed is no-slip, so the tolerance on L is
// 20%; a Newtonian fluid in the same tank runs to the far wall (the yield stress is what stops it).
#include <gtest/gtest.h>

#include <cmath>

#include "lbm/free_surface/free_surface_solver.hpp"
#include "lbm/rheology/laws.hpp"
#include "lbm/rheology/rheology_omega.hpp"

using namespace lbm;

namespace {

template <class Solver>
double front(const Solver& s) {  // farthest bed-row cell with fill >= 1/2 (cell units from the back wall)
  const Grid& g = s.grid();
  double f = 0;
  for (int x = 1; x <= g.nx; ++x) {
    const std::size_t c = g.index(x, 1, 1);
    if (s.flag(c) == fs::kLiquid || (s.flag(c) == fs::kInterface && s.fill(c) >= 0.5)) f = x;
  }
  return f;
}

template <class Solver>
double run_until_stopped(Solver& s, int a, long max_steps, long* steps) {
  s.initialize([&](int x, int, int z, double& fill, double& rho, std::array<double, 3>& u) {
    fill = (x <= a && z <= 2 * a) ? 1.0 : 0.0;
    rho = 1.0;
    u = {0.0, 0.0, 0.0};
  });
  double last = front(s);
  long n = 0, still = 0;
  while (n < max_steps && still < 3) {
    for (int k = 0; k < 1000; ++k) s.step();
    n += 1000;
    const double f = front(s);
    still = (f == last) ? still + 1 : 0;
    last = f;
  }
  *steps = n;
  return last;
}

// Runs the slump with a yield-stress law and with the same law without yield stress; returns
// nothing, asserts the runout against the statics (which depend on tau0 only, not on n or K).
template <class Law>
void slump(const char* name, const Law& law, const Law& no_yield, double tau0, double tau_p) {
  const int a = 16, nx = 120, nz = 40;
  const double g = 1e-4;
  FreeSurfaceParams p;
  p.model = CollisionModel::trt;
  p.tau = tau_p;
  p.gravity = {0.0, 0.0, -g};
  const Geometry geo(Grid(nx, 2, nz), {false, true, false}, {0, 1, 2, 2, 3, 4});
  using Relax = RheologyOmega<double, Law, false>;
  FreeSurfaceSolver<double, Relax> s(geo, p, Relax{law, 0.0, 1e-3, 1e3, {}, {}});
  long steps = 0;
  const double L = run_until_stopped(s, a, 60000, &steps);
  const double A = double(a) * 2 * a;
  const double L_theory = std::pow(3.0 * A / (2.0 * std::sqrt(2.0 * tau0 / g)), 2.0 / 3.0);
  std::printf("[%s slump] runout %.1f cells after %ld steps, shallow-layer statics %.1f cells (%+.1f%%)\n", name, L, steps,
              L_theory, 100.0 * (L / L_theory - 1.0));
  EXPECT_LT(steps, 60000) << "the front never stopped";
  EXPECT_NEAR(L / L_theory, 1.0, 0.20);
  const auto inv = s.invariants();
  EXPECT_TRUE(inv.finite);
  EXPECT_EQ(inv.liquid_touching_gas, 0u);
  // The same column without a yield stress runs to the far wall.
  FreeSurfaceSolver<double, Relax> w(geo, p, Relax{no_yield, 0.0, 1e-3, 1e3, {}, {}});
  long wsteps = 0;
  const double Lw = run_until_stopped(w, a, 12000, &wsteps);
  EXPECT_GT(Lw, 1.5 * L_theory) << "runout without yield stress " << Lw;
}

}  // namespace

TEST(HardCases, BinghamDamBreakStopsWhereYieldStressBalancesGravity) {
  const double tau0 = 2.4e-4, tau_p = 0.6, mu_p = (tau_p - 0.5) / 3.0;
  using Law = rheology::Bingham<double>;
  slump("Bingham", Law{tau0, mu_p, 100.0 * mu_p}, Law{0.0, mu_p, 100.0 * mu_p}, tau0, tau_p);
}

TEST(HardCases, HerschelBulkleyDamBreakStopsWhereYieldStressBalancesGravity) {
  // n = 0.6; K gives the plastic viscosity of the Bingham case at a shear rate of 3e-3 per step.
  const double tau0 = 2.4e-4, tau_p = 0.6, mu_p = (tau_p - 0.5) / 3.0, n = 0.6;
  const double K = mu_p * std::pow(3e-3, 1.0 - n);
  using Law = rheology::HerschelBulkley<double>;
  slump("Herschel-Bulkley", Law{tau0, K, n, 100.0 * mu_p}, Law{0.0, K, n, 100.0 * mu_p}, tau0, tau_p);
}
