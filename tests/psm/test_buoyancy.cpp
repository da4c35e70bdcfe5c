// Buoyancy from the PSM term: a fixed sphere in a hydrostatic column feels rho_f V g, and the heavier
// value when the column's density is raised through the per-cell density path (DESIGN 5.6).
#include <gtest/gtest.h>

#include "psm_fixture.hpp"

using namespace psmtest;

namespace {

// Mean vertical fluid force on a fixed sphere of diameter d (cells) in a closed column, SI.
struct BuoyancyResult {
  double force, expected, volume_ratio;
  double discrete;  // g sum_cells eps rho_f rho (lattice density of the cell), SI, averaged like force
  double motion;    // sum_cells eps rho_f rho u_z, u the kernel's velocity, SI force units, averaged like force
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
  double fz = 0.0, fd = 0.0, fm = 0.0;
  for (int s = 0; s < steps; ++s) {
    cs.step();
    if (s >= steps - avg) {
      fz += cs.hydro_force()[0].z / avg;
      double w = 0.0, mv = 0.0;
      for (const auto& c : cs.psm().contributions()) {
        const double e = c.eps * fluid.fluid_density(c.cell) * fluid.density(c.cell);
        w += e;
        // the kernel's u_z: pre-collision moments of the pulled populations (no wall link near the
        // sphere), u = (j + F/2)/rho; fluid.velocity() reads post-collision populations, which the
        // PSM term has changed in covered cells. These are the next step's: one step of lag.
        double rp = 0.0, jz = 0.0;
        for (int i = 0; i < lbm::d3q19::Q; ++i) {
          const std::size_t src = c.cell - fluid.grid().offset(lbm::d3q19::c[i][0], lbm::d3q19::c[i][1], lbm::d3q19::c[i][2]);
          const double f = fluid.population(i, src);
          rp += f;
          jz += f * lbm::d3q19::c[i][2];
        }
        const double uz = (jz + 0.5 * rp * (-g_lb)) / rp;
        mv += e * uz;
      }
      fd += units.force_to_si(w * g_lb) / avg;
      fm += units.force_to_si(mv) / avg;
    }
  }
  const double V = dem->particles().volume(0);
  const double expected = rho_cells * units.rho_ref() * V * g;
  return {fz, expected, cs.psm().stats().solid_volume * std::pow(units.dx(), 3) / V, fd, fm};
}

}  // namespace

// Tolerances. The force on a fixed sphere in a fluid at rest is, by construction of the PSM body
// force (docs/psm.md, "Body force in covered cells"), g sum_cells eps rho_f rho: the discrete volume
// sum eps times the lattice density at the sphere. So
//   F / (rho_f V g) - 1 = (sum eps / V - 1) + (density-weighted mean of rho - 1) + motion,
// (1) the sub-cell sampling error of the volume: |sum eps / V - 1| measured 2.6e-3, 6.4e-4, 3.2e-4
//     at d = 4, 8, 12 (5^3 sub-cells, docs/psm.md): second order, 0.041-0.046 / d^2; bound 0.05 / d^2;
// (2) the hydrostatic density at the sphere: rho - 1 ~ 3 g_lb (z_mean - z_c) = 3.5e-4 here (the column's
//     mean density 1 sits at mid-height, the sphere 0.3 cells below; 2.8e-4 measured, the profile being
//     exponential), taken from the lattice itself;
// (3) what is left is the motion of the fluid inside the sphere: with B = E and u_s = 0 the coupler's
//     force is sum eps rho_f (rho u_z + rho g) (u the kernel's velocity). That identity is checked to
//     1e-8 of F (the kernel's u is read one step late: measured 1e-10), so any other term in the
//     force fails it; the motion itself, a slow steady flow through the sphere (the same at every d:
//     -1.9e-5, -2.3e-5, -2.2e-5 of the force, u_z ~ -8e-9 lattice), is bounded by kResidual = 1e-4.
// A force off by 1e-4 of rho V g beyond the discrete volume and density fails (the (1 - E) F body
// force tried first, docs/psm.md, gave -7.0%), and so does a volume off by 0.05/d^2 (7.8e-4 at d = 8).
constexpr double kResidual = 1e-4;
double volume_bound(double d) { return 0.05 / (d * d); }

TEST(PsmBuoyancy, FixedSphereFeelsRhoVg) {
  for (double d : {8.0, 12.0}) {
    const auto r = run_column(d, 1.0, false);
    std::printf("[buoyancy] d = %4.1f: F_z = %.6e N, rho V g = %.6e N, error %+.4f%% (sum eps / V - 1 = %+.2e; F / (g sum eps rho) - 1 = %+.2e, motion %+.2e)\n",
                d, r.force, r.expected, 100.0 * (r.force / r.expected - 1.0), r.volume_ratio - 1.0, r.force / r.discrete - 1.0,
                r.motion / r.discrete);
    EXPECT_NEAR(r.force, r.discrete + r.motion, 1e-8 * r.force) << "d " << d;
    EXPECT_LE(std::fabs(r.motion), kResidual * r.discrete) << "d " << d;
    EXPECT_NEAR(r.force / r.discrete, 1.0, kResidual) << "d " << d;
    EXPECT_NEAR(r.volume_ratio, 1.0, volume_bound(d)) << "d " << d;
    EXPECT_NEAR(r.force / r.expected, 1.0, volume_bound(d) + std::fabs(r.discrete / (r.expected * r.volume_ratio) - 1.0) + kResidual) << "d " << d;
  }
}

TEST(PsmBuoyancy, HeavierColumnThroughPerCellDensity) {
  const auto r = run_column(10.0, 1.6, true);
  std::printf("[buoyancy] rho_f = 1.6 rho_ref, d = 10: F_z = %.6e N, expected %.6e N, error %+.4f%% (sum eps / V - 1 = %+.2e; F / (g sum eps rho_f rho) - 1 = %+.2e, motion %+.2e)\n",
              r.force, r.expected, 100.0 * (r.force / r.expected - 1.0), r.volume_ratio - 1.0, r.force / r.discrete - 1.0,
              r.motion / r.discrete);
  EXPECT_NEAR(r.force, r.discrete + r.motion, 1e-8 * r.force);
  EXPECT_LE(std::fabs(r.motion), kResidual * r.discrete);
  EXPECT_NEAR(r.force / r.discrete, 1.0, kResidual);
  EXPECT_NEAR(r.volume_ratio, 1.0, volume_bound(10.0));
  EXPECT_NEAR(r.force / r.expected, 1.0, volume_bound(10.0) + std::fabs(r.discrete / (r.expected * r.volume_ratio) - 1.0) + kResidual);
}
