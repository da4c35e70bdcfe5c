// A closed box of fluid at rest under gravity: the walls carry exactly its weight, and mass is
// conserved to round-off.
#include <gtest/gtest.h>

#include <cmath>

#include "lbm/fluid_solver.hpp"

using namespace lbm;

TEST(Hydrostatic, BedMinusLidForceEqualsWeight) {
  // Walls: x 0/1, y 2/3, bed 4, lid 5. Fluid column H cells, footprint A = nx*ny cells.
  const int nx = 4, ny = 4, H = 32;
  const double g = 1e-5;
  for (CollisionModel m : {CollisionModel::bgk, CollisionModel::trt}) {
    FluidParams p;
    p.model = m;
    p.tau = 1.0;
    p.gravity = {0.0, 0.0, -g};
    FluidSolver<double> s(Geometry(Grid(nx, ny, H), {false, false, false}, {0, 1, 2, 3, 4, 5}), p);
    for (int n = 0; n < 20000; ++n) s.step();
    const double A = nx * ny, rho_mean = s.total_mass() / (A * H);
    const double weight = rho_mean * g * H * A;  // rho g h A
    // Force of the fluid on the bed minus that on the lid: the weight, downward.
    const double net = s.wall_force(4)[2] + s.wall_force(5)[2];
    EXPECT_NEAR(-net / weight, 1.0, 0.005);
    // The bed carries the pressure at the bottom: cs^2 rho at the first cell plus half a cell of weight.
    const double rho_bed = s.density(s.grid().index(2, 2, 1));
    EXPECT_NEAR(-s.wall_force(4)[2] / (A * (rho_bed / 3.0 + 0.5 * rho_bed * g)), 1.0, 0.005);
    // Side walls: no net force along x.
    EXPECT_NEAR(s.wall_force(0)[0] + s.wall_force(1)[0], 0.0, 1e-12);
    // At rest.
    EXPECT_LT(std::fabs(s.velocity(s.grid().index(2, 2, H / 2))[2]), 1e-8);
  }
}

TEST(Hydrostatic, ClosedBoxConservesMassToRoundOff) {
  for (CollisionModel m : {CollisionModel::bgk, CollisionModel::trt}) {
    FluidParams p;
    p.model = m;
    p.tau = 0.7;
    p.gravity = {2e-5, 0.0, -3e-5};
    FluidSolver<double> s(Geometry(Grid(12, 10, 14), {false, false, false}, {0, 0, 0, 0, 0, 0}), p);
    s.initialize([](int x, int, int z, double& rho, std::array<double, 3>& u) {
      rho = 1.0 + 0.01 * std::sin(0.3 * x + 0.2 * z);
      u = {0.01 * std::cos(0.2 * z), 0.0, 0.0};
    });
    const double m0 = s.total_mass();
    for (int n = 0; n < 10000; ++n) s.step();
    EXPECT_LT(std::fabs(s.total_mass() - m0) / m0, 1e-12);
  }
}
