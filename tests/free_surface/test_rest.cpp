// Free surfaces at rest: a droplet without gravity stays at rest and keeps its mass and shape; a
// liquid column under gravity settles to hydrostatics and loads the bed with its weight rho g h A.
#include <gtest/gtest.h>

#include <cmath>

#include "lbm/free_surface/free_surface_solver.hpp"

using namespace lbm;

TEST(FreeSurfaceRest, DropletAtRestStaysAtRest) {
  const int n = 24;
  const double R = 7.0, c0 = 12.5;
  FreeSurfaceParams p;
  p.tau = 0.8;
  FreeSurfaceSolver<double> s(Geometry(Grid(n, n, n), {true, true, true}, {0, 0, 0, 0, 0, 0}), p);
  s.initialize([&](int x, int y, int z, double& fill, double& rho, std::array<double, 3>& u) {
    // fill = volume fraction of the cell inside the sphere, by 4^3 sub-samples
    int in = 0;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        for (int c = 0; c < 4; ++c) {
          const double px = x - 0.5 + (a + 0.5) / 4 - c0, py = y - 0.5 + (b + 0.5) / 4 - c0, pz = z - 0.5 + (c + 0.5) / 4 - c0;
          in += px * px + py * py + pz * pz < R * R;
        }
    fill = in / 64.0;
    rho = 1.0;
    u = {0.0, 0.0, 0.0};
  });
  const double m0 = s.total_mass();
  const auto inv0 = s.invariants();
  EXPECT_NEAR(m0, 4.0 / 3.0 * M_PI * R * R * R, 0.01 * m0);  // the initial volume is the sphere's
  for (int k = 0; k < 2000; ++k) s.step();
  const auto inv = s.invariants();
  double umax = 0.0;
  s.for_each_active([&](std::size_t c, int, int, int) {
    const auto u = s.velocity(c);
    umax = std::max(umax, std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
  });
  // Bound: no spurious currents at all beyond round-off (no surface tension, atmosphere at rho_G = 1:
  // the reconstruction at rest returns exactly the equilibrium), so 1e-12 in lattice units.
  EXPECT_LT(umax, 1e-12);
  EXPECT_LT(std::fabs(s.total_mass() - m0) / m0, 1e-12);
  EXPECT_EQ(inv.liquid, inv0.liquid);
  EXPECT_EQ(inv.interface, inv0.interface);
  EXPECT_EQ(inv.liquid_touching_gas, 0u);
}

TEST(FreeSurfaceRest, HydrostaticColumnBedForceIsWeight) {
  // 6 x 4 footprint (walls in x, periodic in y), bed and lid; liquid to h0 = 80.5 cells.
  // The model sets the atmospheric pressure in the interface cell whatever its fill, so the
  // pressure datum sits within one cell of the fill-based surface: a first-order error of at
  // most one cell in h, hence a column of 80 cells for 1% (measured: 0.6 cell) (checked separately below).
  const int nx = 6, ny = 4, nz = 90;
  const double g = 2e-5, h0 = 80.5;
  for (auto model : {CollisionModel::bgk, CollisionModel::trt}) {
    FreeSurfaceParams p;
    p.model = model;
    p.tau = 0.8;
    p.gravity = {0.0, 0.0, -g};
    // walls: x_min 0, x_max 1, bed 2, lid 3
    FreeSurfaceSolver<double> s(Geometry(Grid(nx, ny, nz), {false, true, false}, {0, 1, 2, 2, 2, 3}), p);
    s.initialize([&](int, int, int z, double& fill, double& rho, std::array<double, 3>& u) {
      fill = std::clamp(h0 - (z - 1), 0.0, 1.0);
      rho = 1.0;  // start off-equilibrium: the column must find its hydrostatic state itself
      u = {0.0, 0.0, 0.0};
    });
    const double m0 = s.total_mass();
    for (int k = 0; k < 6000; ++k) s.step();
    double V = 0.0;
    s.for_each_active([&](std::size_t c, int, int, int) { V += s.fill(c); });
    const double A = nx * ny, h = V / A, rho_mean = s.total_mass() / V;
    const auto F = s.wall_force(2);
    const double expected = rho_mean * g * h * A;  // rho g h A
    EXPECT_NEAR(-F[2] / expected, 1.0, 0.01) << "model " << int(model) << " F " << F[2] << " expected " << expected;
    EXPECT_NEAR(h, h0, 0.2);  // the column compresses by ~3 g h / 2
    EXPECT_LT(std::fabs(-F[2] / (rho_mean * g * A) - h), 1.0);  // pressure datum within one cell
    EXPECT_LT(std::fabs(s.total_mass() - m0) / m0, 1e-12);
    // Side walls balance each other.
    EXPECT_NEAR(s.wall_force(0)[0] + s.wall_force(1)[0], 0.0, 1e-3 * expected);
  }
}
