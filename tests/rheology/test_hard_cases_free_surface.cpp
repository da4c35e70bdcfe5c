// The hard cases of test_hard_cases.cpp on the free surface (issue 21): the same jumps and starts,
// in a layer on an incline with a free surface on top (periodic along and across the slope,
// no-slip bed half-way below cell 1). Each must stay finite, keep its liquid off the gas and
// conserve the fluid's mass to round-off, and match an analytic profile where one exists.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "lbm/free_surface/free_surface_solver.hpp"
#include "lbm/rheology/laws.hpp"
#include "lbm/rheology/rheology_omega.hpp"
#include "lbm/rheology/smagorinsky.hpp"
#include "rheology_test_util.hpp"

using namespace lbm;

namespace {

FreeSurfaceParams incline(double G, double theta) {
  FreeSurfaceParams p;
  p.model = CollisionModel::trt;
  p.tau = 0.8;
  p.gravity = {G, 0.0, -G / std::tan(theta)};
  return p;
}

template <class Solver>
void fill_layer(Solver& s, int H, double u0) {
  s.initialize([&](int, int, int z, double& fill, double& rho, std::array<double, 3>& u) {
    fill = z <= H ? 1.0 : 0.0;
    rho = 1.0;
    u = {z <= H ? u0 : 0.0, 0.0, 0.0};
  });
}

// Depth of the layer from its liquid volume, in the column (1, 1).
template <class Solver>
double depth(const Solver& s) {
  double h = 0.0;
  for (int z = 1; z <= s.grid().nz; ++z) {
    const std::size_t c = s.grid().index(1, 1, z);
    if (s.flag(c) & (fs::kLiquid | fs::kInterface)) h += std::clamp(s.fill(c), 0.0, 1.0);
  }
  return h;
}

}  // namespace

// A fines-laden bottom half (viscosity multiplier 50, the per-cell fields of the fines through the
// Smagorinsky provider with C_s = 0, in its register form with state bytes) under a runny top half,
// flowing down a 30 degree incline. Steady two-layer film: the stress G (h - zeta) is continuous,
// so du/dzeta = G (h - zeta) / mu(zeta) with mu = 50 mu_0 below zeta_j = H/2 and mu_0 above.
TEST(FreeSurfaceHardCases, FiftyTimesViscosityJumpInAFilm) {
  const rtest::Threads serial(1);
  const int H = 12, nz = H + 4;
  const double mu0 = 0.02, ratio = 50.0, theta = M_PI / 6, G = 2e-5;
  const Geometry geo(Grid(2, 2, nz), {true, true, false}, {0, 0, 0, 0, 0, 1});
  const std::size_t n = geo.grid().cells();
  std::vector<double> mult(n, 1.0), dens(n, 1.0);
  std::vector<std::uint8_t> state(n, 0);
  for (int z = 1; z <= H / 2; ++z)
    for (int y = 1; y <= 2; ++y)
      for (int x = 1; x <= 2; ++x) mult[geo.grid().index(x, y, z)] = ratio;
  using Relax = SmagorinskyOmega<double, rheology::PerCellFields<double>, rheology::CellFlags>;
  static_assert(has_register_form<Relax>::value && records_state<Relax>::value);
  FreeSurfaceParams p = incline(G, theta);
  p.tau = 0.5 + 3 * mu0;
  FreeSurfaceSolver<double, Relax> s(geo, p, Relax{mu0, 0.0, 0.5 + 1e-6, 1e3, {mult.data(), dens.data()}, {state.data()}});
  fill_layer(s, H, 0.0);
  const double m0 = s.total_mass();
  for (int k = 0; k < 30000; ++k) s.step();
  const auto inv = s.invariants();
  const double h = depth(s), zj = 0.5 * H;
  auto u_ref = [&](double zeta) {  // integral of G (h - z) / mu(z)
    auto part = [&](double a, double b, double mu) { return G / mu * (h * (b - a) - 0.5 * (b * b - a * a)); };
    return zeta <= zj ? part(0.0, zeta, ratio * mu0) : part(0.0, zj, ratio * mu0) + part(zj, zeta, mu0);
  };
  double e2 = 0.0, umax = 0.0;
  for (int z = 1; z <= H; ++z) {
    const double ur = u_ref(z - 0.5), us = s.velocity(s.grid().index(1, 1, z))[0];
    e2 += (us - ur) * (us - ur);
    umax = std::max(umax, ur);
  }
  const double l2 = std::sqrt(e2 / H) / umax;
  std::size_t clamped = 0;
  for (std::size_t c = 0; c < n; ++c) clamped += (s.flag(c) & (fs::kLiquid | fs::kInterface)) && state[c] != 0;
  std::printf("FS 50x viscosity jump: L2/u_max %.2e vs the two-layer film, surface u %.4f (ref %.4f), depth %.3f, mass drift %.1e\n",
              l2, s.velocity(s.grid().index(1, 1, H))[0], u_ref(H - 0.5), h, std::fabs(s.total_mass() - m0) / m0);
  EXPECT_TRUE(inv.finite);
  EXPECT_EQ(inv.liquid_touching_gas, 0u);
  EXPECT_LT(l2, 5e-3);  // measured 8.7e-4
  EXPECT_LT(std::fabs(s.total_mass() - m0) / m0, 1e-12);
  EXPECT_EQ(clamped, 0u) << "tau of both layers lies inside the bounds";
}

// Impulsive start: a Herschel-Bulkley layer with LES, at rest on the bed, is given u = 0.2 (lattice)
// at t = 0: the bed shears it at once, the free surface sheds the jump.
TEST(FreeSurfaceHardCases, ImpulsiveStartOfAHerschelBulkleyLayerWithLes) {
  const rtest::Threads serial(1);
  const int H = 10, nz = H + 6;
  const double U = 0.2, theta = M_PI / 6, G = 1e-5;
  const Geometry geo(Grid(8, 4, nz), {true, true, false}, {0, 0, 0, 0, 0, 1});
  std::vector<std::uint8_t> state(geo.grid().cells(), 0);
  using Law = rheology::HerschelBulkley<double>;
  using Relax = RheologyOmega<double, Law, true, rheology::UniformCells<double>, rheology::CellFlags>;
  const Relax relax{Law{1e-4, 0.01, 0.6, 1.0}, 0.17 * 0.17, 1e-6, 1e3, {}, {state.data()}};
  FreeSurfaceSolver<double, Relax> s(geo, incline(G, theta), relax);
  fill_layer(s, H, U);
  const double m0 = s.total_mass();
  double umax = 0.0, drift = 0.0;
  bool finite = true;
  std::size_t touching = 0;
  for (int k = 0; k < 1500; ++k) {
    s.step();
    if (k % 100 != 99) continue;
    const auto inv = s.invariants();
    finite = finite && inv.finite;
    touching += inv.liquid_touching_gas;
    drift = std::max(drift, std::fabs(s.total_mass() - m0) / m0);
    for (std::size_t c = 0; c < geo.grid().cells(); ++c)
      if (s.flag(c) & (fs::kLiquid | fs::kInterface)) {
        const auto u = s.velocity(c);
        umax = std::max(umax, std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
      }
    if (!finite) break;
  }
  std::printf("FS impulsive start (HB + LES): finite %d, max|u|/U %.3f, mass drift %.1e\n", int(finite), umax / U, drift);
  EXPECT_TRUE(finite);
  EXPECT_EQ(touching, 0u);
  EXPECT_LT(umax, 1.25 * U);
  EXPECT_LT(drift, 1e-12);
}
