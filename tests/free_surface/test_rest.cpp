// Free surfaces at rest: a droplet without gravity stays at rest and keeps its mass and shape; a
// liquid column under gravity settles to hydrostatics and loads the bed with its weight rho g h A;
// layers whose surface lies anywhere inside a cell put the pressure datum at the surface (the bed
// force is rho g h A with h the liquid volume over the area) and load a side wall with
// rho g h^2/2 per unit width, also when only two or three cells deep.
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
    EXPECT_LT(std::fabs(-F[2] / (rho_mean * g * A) - h), 0.05);  // pressure datum at the surface (0.5 with the cell-face datum)
    EXPECT_LT(std::fabs(s.total_mass() - m0) / m0, 1e-12);
    // Side walls balance each other.
    EXPECT_NEAR(s.wall_force(0)[0] + s.wall_force(1)[0], 0.0, 1e-3 * expected);
  }
}

namespace {

// A layer of depth h0 cells at rest between side walls (x), periodic in y, after settling.
struct Layer {
  double h, bed_datum_offset, side_force_ratio;
};
Layer settle_layer(double h0, bool surface_at_fill, bool stress_at_surface = false) {
  const int nx = 8, ny = 4, nz = 30;
  const double g = 2e-5;
  FreeSurfaceParams p;
  p.tau = 0.8;
  p.gravity = {0.0, 0.0, -g};
  p.surface_at_fill = surface_at_fill;
  p.stress_at_surface = stress_at_surface;
  FreeSurfaceSolver<double> s(Geometry(Grid(nx, ny, nz), {false, true, false}, {0, 1, 2, 2, 2, 3}), p);
  s.initialize([&](int, int, int z, double& fill, double& rho, std::array<double, 3>& u) {
    fill = std::clamp(h0 - (z - 1), 0.0, 1.0);
    rho = 1.0;
    u = {0.0, 0.0, 0.0};
  });
  for (int k = 0; k < 8000; ++k) s.step();
  double V = 0.0;
  s.for_each_active([&](std::size_t c, int, int, int) { V += s.fill(c); });
  const double A = nx * ny, h = V / A, rho_mean = s.total_mass() / V;
  return {h, -s.wall_force(2)[2] / (rho_mean * g * A) - h, -s.wall_force(0)[0] / (rho_mean * g * h * h / 2 * ny)};
}

}  // namespace

TEST(FreeSurfaceRest, PressureDatumIsTheSurfaceWhateverTheFill) {
  // Koerner's reconstruction (rho_G at the link) puts the datum at the interface cell's gas face,
  // (1 - eps) above the surface: offsets 0.1 .. 0.9 cells, which this bound rejects.
  for (double h0 : {10.1, 10.3, 10.5, 10.7, 10.9}) {
    const Layer l = settle_layer(h0, true);
    EXPECT_LT(std::fabs(l.bed_datum_offset), 0.01) << "h " << l.h;
  }
  const Layer old = settle_layer(10.3, false);
  EXPECT_NEAR(old.bed_datum_offset, 0.7, 0.05) << "the cell-face datum of the plain reconstruction";
}

TEST(FreeSurfaceRest, SideWallLoadOfThinLayersIsHydrostatic) {
  // rho g h^2 / 2 per unit width within 5% down to 2.2 cells deep (measured: 3.4-4.0% at 2.2-3.5
  // cells, 0.2% at 10); the cell-face datum overloads the wall by 4-86% on the same layers.
  for (double h0 : {2.2, 2.5, 2.8, 3.5, 10.2, 10.5, 10.8}) {
    const Layer l = settle_layer(h0, true);
    EXPECT_NEAR(l.side_force_ratio, 1.0, 0.05) << "h " << l.h;
  }
}

// Free-slip bed (lbm::FreeSurfaceParams::free_slip_bed): a layer on a frictionless 30 degree incline
// has no shear at all, so every cell accelerates as a rigid plug, u_x = g sin(theta) t, and the
// bed carries only the layer's normal weight; with the no-slip bed the bed row lags. This also
// checks the pressure datum at the surface (surface_at_fill): the atmosphere's pressure is uniform
// along the surface, so the hydrostatic extrapolation to the gas links follows the normal part of
// gravity only; with the whole (tilted) g the plug lagged by 2.5-3.5% after 400 steps.
TEST(FreeSurfaceRest, FreeSlipBedLetsALayerSlideAsAPlug) {
  const int nx = 6, ny = 3, nz = 10, H = 6;
  const double g = 2e-5, th = M_PI / 6, gx = g * std::sin(th), gz = -g * std::cos(th);
  for (bool slip : {true, false}) {
    FreeSurfaceParams p;
    p.tau = 0.8;
    p.gravity = {gx, 0.0, gz};
    p.free_slip_bed = slip;
    FreeSurfaceSolver<double> s(Geometry(Grid(nx, ny, nz), {true, true, false}, {0, 0, 0, 0, 1, 2}), p);
    s.initialize([&](int, int, int z, double& fill, double& rho, std::array<double, 3>& u) {
      fill = z <= H ? 1.0 : 0.0;
      rho = 1.0 + 3.0 * (-gz) * (H - (z - 0.5));  // hydrostatic under the normal gravity
      u = {0.0, 0.0, 0.0};
    });
    const double m0 = s.total_mass();
    const int steps = 400;
    for (int k = 0; k < steps; ++k) s.step();
    const double plug = gx * (steps - 0.5);  // the Guo velocity (j + F/2)/rho after `steps` steps of a uniform force
    double worst = 0.0, bed_row = 0.0;
    s.for_each_active([&](std::size_t c, int, int, int z) {
      const auto u = s.velocity(c);
      worst = std::max(worst, std::fabs(u[0] - plug) / plug);
      if (z == 1) bed_row = u[0];
    });
    EXPECT_LT(std::fabs(s.total_mass() - m0) / m0, 1e-13);
    std::printf("[slide] %s bed: worst |u - plug|/plug %.2e, bed row %.4f plug, bed normal force / weight %.5f\n",
                slip ? "free-slip" : "no-slip", worst, bed_row / plug, -s.wall_force(1)[2] / (s.total_mass() * -gz));
    if (slip) {
      EXPECT_LT(worst, 1e-5) << "every cell slides with the plug";  // measured 3e-6: compressibility transients
      const auto F = s.wall_force(1);
      EXPECT_EQ(F[0], 0.0);  // no tangential force on a free-slip bed
      EXPECT_NEAR(-F[2] / (s.total_mass() * -gz), 1.0, 0.02);  // the layer's normal weight
    } else {
      EXPECT_LT(bed_row, 0.8 * plug) << "the no-slip bed holds its row back";
    }
  }
}

// The stress condition at the surface (FreeSurfaceParams::stress_at_surface) keeps a resting layer
// hydrostatic with the datum at its surface: its gas density is taken where the condition acts, on
// the surface, instead of at the link midpoint. Measured (session 25): datum offsets -0.049 ..
// 0.000 cell (the largest on the layers 2.2 and 2.5 cells deep; the midpoint rule with the datum:
// under 0.01; the cell-face datum: 0.1-0.9), side-wall loads 0.980-1.001 of rho g h^2 / 2.
TEST(FreeSurfaceRest, StressAtTheSurfaceKeepsTheLayerHydrostatic) {
  for (double h0 : {2.2, 2.5, 2.8, 10.1, 10.3, 10.5, 10.7, 10.9}) {
    const Layer l = settle_layer(h0, true, true);
    std::printf("[rest, stress at the surface] h %.3f datum offset %+.4f side ratio %.4f\n", l.h, l.bed_datum_offset, l.side_force_ratio);
    EXPECT_LT(std::fabs(l.bed_datum_offset), 0.06) << "h " << l.h;
    EXPECT_NEAR(l.side_force_ratio, 1.0, 0.05) << "h " << l.h;
  }
}
