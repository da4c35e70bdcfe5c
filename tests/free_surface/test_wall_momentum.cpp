// The free surface's wall force (momentum exchange, FreeSurfaceSolver::wall_force) against the
// momentum balance of the liquid: a dam break that runs into the opposite wall, splashes up it and
// falls back. Newton's second law for the liquid over the run,
//   P(t1) - P(t0) = M g (t1 - t0) - sum_steps sum_walls F_wall,
// with P = sum over liquid and interface cells of m u (m the cell's mass), M the total mass and
// F_wall the gauge force of the liquid on each wall (the atmosphere rho_G acts on the whole closed
// surface and cancels). x: no gravity, the impulse the barrier-like wall takes must equal the
// momentum the liquid loses; z: gravity against the bed's reaction.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <utility>

#include "lbm/free_surface/free_surface_solver.hpp"

using namespace lbm;

namespace {

struct Balance {
  double dP[3], impulse[3], gravity_impulse[3], peak_right, right_impulse;
};

Balance run(CollisionModel model, int steps) {
  const int nx = 72, ny = 3, nz = 36;
  const double g = 2e-4;
  FreeSurfaceParams p;
  p.model = model;
  p.tau = 0.53;
  p.gravity = {0.0, 0.0, -g};
  // walls: x_min 0, x_max 1 (the "barrier"), bed 2, lid 3; y periodic
  FreeSurfaceSolver<double> s(Geometry(Grid(nx, ny, nz), {false, true, false}, {0, 1, 2, 2, 2, 3}), p);
  s.initialize([&](int x, int, int z, double& fill, double& rho, std::array<double, 3>& u) {
    fill = (x <= 18 && z <= 24) ? 1.0 : 0.0;
    rho = 1.0 + 3.0 * g * std::max(0.0, 24.0 - (z - 0.5));
    u = {0.0, 0.0, 0.0};
  });
  auto momentum = [&] {
    std::array<double, 3> P{0.0, 0.0, 0.0};
    s.for_each_active([&](std::size_t c, int, int, int) {
      const auto u = s.velocity(c);
      for (int d = 0; d < 3; ++d) P[d] += s.mass(c) * u[d];
    });
    return P;
  };
  const auto P0 = momentum();
  Balance b{};
  b.peak_right = 0.0;
  for (int n = 0; n < steps; ++n) {
    for (int w = 0; w < 4; ++w) {
      const auto F = s.wall_force(w);
      for (int d = 0; d < 3; ++d) b.impulse[d] += F[d];
    }
    b.peak_right = std::max(b.peak_right, s.wall_force(1)[0]);
    b.right_impulse += s.wall_force(1)[0];
    const double M = s.total_mass();
    b.gravity_impulse[2] -= M * g;
    s.step();
  }
  const auto P1 = momentum();
  for (int d = 0; d < 3; ++d) b.dP[d] = P1[d] - P0[d];
  return b;
}

}  // namespace

TEST(FreeSurfaceWallMomentum, ImpulseOnWallsBalancesTheLiquidsMomentum) {
  // x tolerance against the impulse the far wall takes (measured mismatch 3.5% TRT, 14% BGK at
  // tau = 0.53); z against gravity's impulse (measured 0.1-0.6%; 7.7% with the cell-face datum).
  for (auto [model, tol_x] : {std::pair{CollisionModel::trt, 0.06}, std::pair{CollisionModel::bgk, 0.16}}) {
    // 2000 steps: the front hits the far wall near step 950, runs up it and falls back.
    const Balance b = run(model, 2000);
    // x: the liquid's x momentum grows during the collapse and is taken by the walls
    EXPECT_GT(b.right_impulse, 20.0) << "the liquid must hit the far wall for the test to mean anything";
    EXPECT_NEAR(b.dP[0], -b.impulse[0], tol_x * b.right_impulse) << "model " << int(model);
    // z: gravity's impulse is carried by the bed (and the lid, never touched); with the pressure
    // datum at the cell face the bed carries 7-8% more than the weight here
    EXPECT_NEAR(b.dP[2], b.gravity_impulse[2] - b.impulse[2], 0.015 * std::fabs(b.gravity_impulse[2])) << "model " << int(model);
    ::testing::Test::RecordProperty("dPx", std::to_string(b.dP[0]));
    ::testing::Test::RecordProperty("impulse_x", std::to_string(b.impulse[0]));
    std::printf("model %d: far-wall impulse %.3f, peak force %.4f; dP = (%.4f, %.4f, %.4f), wall impulse = (%.4f, %.4f, %.4f), gravity impulse z %.4f\n", int(model),
                b.right_impulse, b.peak_right, b.dP[0], b.dP[1], b.dP[2], b.impulse[0], b.impulse[1], b.impulse[2], b.gravity_impulse[2]);
  }
}
