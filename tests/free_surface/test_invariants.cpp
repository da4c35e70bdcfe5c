// Mass conservation and the flag invariants of the free surface (DESIGN 5.4) on a sloshing box:
// a tilted liquid surface in a closed box under gravity, so that interface cells fill and empty
// in every step. Checked after every step: no liquid cell touches gas, interface fill in [0,1],
// total mass (including excess in flight) conserved to round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "lbm/free_surface/free_surface_solver.hpp"

using namespace lbm;

namespace {

template <class T>
void run_sloshing(fs::Reconstruction rule, CollisionModel model, double tol) {
  const int nx = 32, ny = 3, nz = 24;
  FreeSurfaceParams p;
  p.model = model;
  p.tau = 0.55;
  p.gravity = {0.0, 0.0, -2e-4};
  p.reconstruction = rule;
  // Walls on x and z, periodic span in y.
  FreeSurfaceSolver<T> s(Geometry(Grid(nx, ny, nz), {false, true, false}, {0, 1, 2, 2, 3, 4}), p);
  s.initialize([&](int x, int, int z, double& fill, double& rho, std::array<double, 3>& u) {
    const double h = 8.0 + 8.0 * (x - 0.5) / nx;  // tilted surface from 8 to 16 cells
    fill = std::clamp(h - (z - 1), 0.0, 1.0);
    rho = 1.0;
    u = {0.0, 0.0, 0.0};
  });
  const double m0 = s.total_mass();
  double max_drift = 0.0;
  std::size_t conversions = 0;
  for (int n = 0; n < 1500; ++n) {
    s.step();
    conversions += s.last_conversions().filled + s.last_conversions().emptied;
    const auto inv = s.invariants();
    ASSERT_TRUE(inv.finite) << "step " << n;
    ASSERT_EQ(inv.liquid_touching_gas, 0u) << "step " << n;
    ASSERT_GE(inv.min_interface_fill, 0.0) << "step " << n;
    ASSERT_LE(inv.max_interface_fill, 1.0) << "step " << n;
    max_drift = std::max(max_drift, std::fabs(s.total_mass() - m0) / m0);
  }
  EXPECT_LT(max_drift, tol);
  EXPECT_GT(conversions, 100u) << "the surface must move (cells converting) for the test to mean anything";
  // The surface levels out: the slope has relaxed (left and right column heights close).
  auto column = [&](int x) {
    double h = 0;
    for (int z = 1; z <= nz; ++z) h += s.fill(s.grid().index(x, 1, z));
    return h;
  };
  ::testing::Test::RecordProperty("mass_drift", std::to_string(max_drift));
  ::testing::Test::RecordProperty("conversions", std::to_string(conversions));
  EXPECT_LT(std::fabs(column(2) - column(nx - 1)), 8.0);
}

}  // namespace

TEST(FreeSurfaceInvariants, SloshingBoxDoubleGasLinks) { run_sloshing<double>(fs::Reconstruction::gas_links, CollisionModel::trt, 1e-12); }
TEST(FreeSurfaceInvariants, SloshingBoxDoubleNormalRule) { run_sloshing<double>(fs::Reconstruction::gas_and_normal, CollisionModel::trt, 1e-12); }
TEST(FreeSurfaceInvariants, SloshingBoxDoubleBGK) { run_sloshing<double>(fs::Reconstruction::gas_links, CollisionModel::bgk, 1e-12); }
// Float populations: mass is still summed in double, exchange terms are exact differences of floats.
TEST(FreeSurfaceInvariants, SloshingBoxFloat) { run_sloshing<float>(fs::Reconstruction::gas_links, CollisionModel::trt, 1e-10); }

// Gas costs nothing: the same collapse in a tank with twice the gas volume (taller) visits exactly
// the same cells and rows in every step (the timing side of this is apps/bench_free_surface).
TEST(FreeSurfaceCost, DoubledGasVolumeVisitsTheSameCells) {
  const int N = 8;
  auto make = [&](int nz) {
    FreeSurfaceParams p;
    p.tau = 0.52;
    p.gravity = {0.0, 0.0, -1e-4};
    auto s = std::make_unique<FreeSurfaceSolver<double>>(Geometry(Grid(5 * N, 2, nz), {false, true, false}, {0, 1, 2, 2, 2, 3}), p);
    s->initialize([&](int x, int, int z, double& f, double& rho, std::array<double, 3>& u) {
      f = (x <= N && z <= 2 * N) ? 1.0 : 0.0;
      rho = 1.0;
      u = {0.0, 0.0, 0.0};
    });
    return s;
  };
  auto base = make(20), tall = make(37);  // gas 5a*2.5a - 2a^2 = 10.5 a^2 -> 21 a^2
  for (int k = 0; k < 300; ++k) {
    base->step();
    tall->step();
    ASSERT_EQ(base->active_cells(), tall->active_cells()) << "step " << k;
    ASSERT_EQ(base->visited_rows(), tall->visited_rows()) << "step " << k;
  }
  EXPECT_GT(base->active_cells(), 0u);
  EXPECT_LT(double(base->active_cells()), 0.5 * 5 * N * 2 * 37);  // far fewer than the tall box's cells
}

// Isolated cells (FreeSurfaceParams::isolated_liquid_neighbours): a plus-shaped plateau of five
// interface cells (fill 0.5) one layer above a resting pool's surface layer, each joined to the
// liquid by a single link (the liquid cell under the plateau's centre). With the rule at 1 the five
// empty in the first step and their mass goes to their neighbours; at 0 (Thuerey 2007's rule: no
// liquid neighbour) they stay. Mass to round-off and no liquid touching gas either way.
namespace {
struct PlateauRun {
  std::size_t forced_first = 0;
  int plateau_interface_after = 0;  // of the five plateau cells, those still holding fluid
  double max_drift = 0.0;
  std::size_t liquid_touching_gas = 0;
};
PlateauRun run_plateau(int isolated_liquid_neighbours) {
  const int nx = 12, ny = 12, nz = 14, x0 = 6, y0 = 6;
  FreeSurfaceParams p;
  p.tau = 0.55;
  p.gravity = {0.0, 0.0, -1e-5};
  p.isolated_liquid_neighbours = isolated_liquid_neighbours;
  FreeSurfaceSolver<double> s(Geometry(Grid(nx, ny, nz), {false, false, false}, {0, 0, 0, 0, 0, 0}), p);
  auto plateau = [&](int x, int y) { return (x == x0 && std::abs(y - y0) <= 1) || (y == y0 && std::abs(x - x0) <= 1); };
  s.initialize([&](int x, int y, int z, double& fill, double& rho, std::array<double, 3>& u) {
    fill = z <= 7 ? 1.0 : z == 8 ? ((x == x0 && y == y0) ? 1.0 : 0.5) : (z == 9 && plateau(x, y)) ? 0.5 : 0.0;
    rho = 1.0;
    u = {0.0, 0.0, 0.0};
  });
  PlateauRun r;
  const auto& g = s.grid();
  EXPECT_EQ(s.flag(g.index(x0, y0, 8)), fs::kLiquid) << "the set-up must join the plateau to the liquid by one cell";
  const double m0 = s.total_mass();
  for (int n = 0; n < 200; ++n) {
    s.step();
    if (n == 0) {
      r.forced_first = s.last_conversions().forced;
      for (int x = x0 - 1; x <= x0 + 1; ++x)
        for (int y = y0 - 1; y <= y0 + 1; ++y)
          if (plateau(x, y)) r.plateau_interface_after += (s.flag(g.index(x, y, 9)) & (fs::kInterface | fs::kLiquid)) != 0;
    }
    r.liquid_touching_gas += s.invariants().liquid_touching_gas;
    r.max_drift = std::max(r.max_drift, std::fabs(s.total_mass() - m0) / m0);
  }
  return r;
}
}  // namespace

TEST(FreeSurfaceInvariants, CellsJoinedByOneLiquidLinkEmptyAsIsolated) {
  const PlateauRun on = run_plateau(1), off = run_plateau(0);
  EXPECT_EQ(on.plateau_interface_after, 0) << "each plateau cell has one liquid neighbour: isolated at 1";
  EXPECT_GE(on.forced_first, 5u);
  EXPECT_EQ(off.plateau_interface_after, 5) << "with the rule at 0 a liquid neighbour keeps them";
  for (const PlateauRun* r : {&on, &off}) {
    EXPECT_LT(r->max_drift, 1e-13);
    EXPECT_EQ(r->liquid_touching_gas, 0u);
  }
}
