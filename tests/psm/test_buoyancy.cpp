// Buoyancy from the PSM term: a fixed sphere in a hydrostatic column feels rho_f V g, and the heavier
// value when the column's density is raised through the per-cell density path (DESIGN 5.6).
#include <gtest/gtest.h>

#include "psm_fixture.hpp"

using namespace psmtest;

namespace {

// Mean vertical fluid force on a fixed sphere of diameter d (cells) in a closed column, SI.
struct BuoyancyResult {
  double force, expected, volume_ratio;
};

BuoyancyResult run_column(double d, double rho_cells, bool per_cell) {
  const int nx = 24, ny = 24, nz = 40;
  const lbm::UnitConverter units(1e-3, 2e-4, 1000.0);
  const double g = 9.81;
  const double g_lb = units.acceleration_to_lattice(g);
  lbm::FluidParams fp;
  fp.model = lbm::CollisionModel::trt;
  fp.tau = 0.9;
  fp.gravity = {0.0, 0.0, -g_lb};
  fp.rheology.per_cell_fields = per_cell;
  lbm::FluidSolver<double> fluid(box(nx, ny, nz, {false, false, false}), fp);
  // start near hydrostatic: p = rho c_s^2, dp/dz = -rho g
  fluid.initialize([&](int, int, int z, double& rho, std::array<double, 3>& u) {
    rho = 1.0 + 3.0 * g_lb * (0.5 * nz - (z - 0.5));
    u = {0, 0, 0};
  });
  if (per_cell)
    for (const auto& sp : fluid.fluid_spans())
      for (std::uint32_t k = 0; k < sp.length; ++k) fluid.set_fluid_density(sp.start + k, rho_cells);
  auto dem = dem_system(2500.0, {0, 0, -g});
  dem->add_particle({at(units, 12.3, 12.6, 20.2), units.length_to_si(0.5 * d), 0, false});
  coupling::CouplingParams cp;
  cp.move_particles = false;
  coupling::CoupledStep<double> cs(fluid, *dem, units, cp);
  const int steps = 3000, avg = 1000;
  double fz = 0.0;
  for (int s = 0; s < steps; ++s) {
    cs.step();
    if (s >= steps - avg) fz += cs.hydro_force()[0].z / avg;
  }
  const double V = dem->particles().volume(0);
  const double expected = rho_cells * units.rho_ref() * V * g;
  return {fz, expected, cs.psm().stats().solid_volume * std::pow(units.dx(), 3) / V};
}

}  // namespace

TEST(PsmBuoyancy, FixedSphereFeelsRhoVg) {
  for (double d : {8.0, 12.0}) {
    const auto r = run_column(d, 1.0, false);
    std::printf("[buoyancy] d = %4.1f: F_z = %.6e N, rho V g = %.6e N, error %+.3f%% (sum eps / V = %.5f)\n", d, r.force,
                r.expected, 100.0 * (r.force / r.expected - 1.0), r.volume_ratio);
    EXPECT_NEAR(r.force / r.expected, 1.0, 0.02);
  }
}

TEST(PsmBuoyancy, HeavierColumnThroughPerCellDensity) {
  const auto r = run_column(10.0, 1.6, true);
  std::printf("[buoyancy] rho_f = 1.6 rho_ref, d = 10: F_z = %.6e N, expected %.6e N, error %+.3f%%\n", r.force,
              r.expected, 100.0 * (r.force / r.expected - 1.0));
  EXPECT_NEAR(r.force / r.expected, 1.0, 0.02);
}
