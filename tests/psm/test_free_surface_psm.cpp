// Partially saturated cells inside the free-surface solver (issue 6): buoyancy of a submerged and
// of a half-emerged fixed sphere under a free surface, the per-cell density path, and the fines
// carried by the free surface's own mass exchange (conserved, never left in the gas).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "lbm/free_surface/free_surface_solver.hpp"
#include "lbm/rheology/smagorinsky.hpp"
#include "psm_fixture.hpp"

using namespace psmtest;

namespace {

using FsSolver = lbm::FreeSurfaceSolver<double>;

struct Column {
  static constexpr int nx = 24, ny = 24, nz = 44, level = 30;  // liquid in z = 1..30: surface at 30.5
  lbm::UnitConverter units{1e-3, 2e-4, 1000.0};
  double g = 9.81, g_lb = units.acceleration_to_lattice(9.81);
  std::vector<double> mult, dens;
  std::unique_ptr<FsSolver> fs;

  explicit Column(double rho_cells) {
    lbm::FreeSurfaceParams p;
    p.tau = 0.9;
    p.gravity = {0.0, 0.0, -g_lb};
    fs = std::make_unique<FsSolver>(box(nx, ny, nz, {false, false, false}), p);
    fs->initialize([&](int, int, int z, double& fill, double& rho, std::array<double, 3>& u) {
      fill = z <= level ? 1.0 : 0.0;
      rho = 1.0 + 3.0 * g_lb * (level + 0.5 - (z - 0.5) - 0.5);  // hydrostatic from the surface down
      u = {0, 0, 0};
    });
    if (rho_cells != 1.0) {
      mult.assign(fs->grid().cells(), 1.0);
      dens.assign(fs->grid().cells(), rho_cells);
      fs->attach_fluid_fields(mult.data(), dens.data());
    }
  }
};

// Mean vertical fluid force on a fixed sphere (centre at lattice height zc, diameter d cells), SI.
double vertical_force(Column& col, double zc, double d) {
  auto dem = dem_system(2500.0, {0, 0, -col.g});
  dem->add_particle({at(col.units, 12.3, 12.6, zc), col.units.length_to_si(0.5 * d), 0, false});
  coupling::CouplingParams cp;
  cp.move_particles = false;
  coupling::CoupledStepT<FsSolver> cs(*col.fs, *dem, col.units, cp);
  const int steps = 3000, avg = 1000;
  double fz = 0.0;
  for (int s = 0; s < steps; ++s) {
    cs.step();
    if (s >= steps - avg) fz += cs.hydro_force()[0].z / avg;
  }
  return fz;
}

}  // namespace

TEST(FreeSurfacePsm, SubmergedSphereFeelsRhoVg) {
  const double d = 10.0;
  const double V = 4.0 / 3.0 * pi * std::pow(0.5 * d * 1e-3, 3);
  for (double rho_cells : {1.0, 1.6}) {
    Column col(rho_cells);
    const double f = vertical_force(col, 15.0, d);
    // The weakly compressible lattice holds the hydrostatic pressure as a density excess (1.8% at
    // this depth) and its body force is rho g: the buoyancy is rho_f V g times the lattice density
    // at the sphere (lbm/free_surface/free_surface_solver.hpp; docs/psm.md).
    const double rho_lb = col.fs->density(col.fs->grid().index(12, 13, 15));
    const double expected = rho_cells * 1000.0 * V * col.g * rho_lb;
    std::printf("[fs-psm] submerged d = %.0f, rho_f = %.1f rho_ref: F_z = %.5e N, rho_f V g rho_lb = %.5e N (rho_lb %.4f), "
                "error %+.2f%%\n", d, rho_cells, f, expected, rho_lb, 100.0 * (f / expected - 1.0));
    EXPECT_NEAR(f / expected, 1.0, 0.02);
  }
}

// A sphere cut in half by the free surface: the liquid pushes only on its submerged half (the gas
// cells give nothing). The surface position is known to about half a cell (docs/free_surface.md),
// i.e. +-0.75/r of the half volume: 12.5% at r = 6; a sphere fully buoyed would be off by 100%.
TEST(FreeSurfacePsm, HalfEmergedSphereFeelsItsSubmergedHalf) {
  const double d = 12.0;
  Column col(1.0);
  const double f = vertical_force(col, Column::level + 0.5, d);
  const double half = 0.5 * 4.0 / 3.0 * pi * std::pow(0.5 * d * 1e-3, 3) * 1000.0 * col.g;
  std::printf("[fs-psm] half emerged d = %.0f: F_z = %.5e N, rho g V/2 = %.5e N, ratio %.3f\n", d, f, half, f / half);
  EXPECT_NEAR(f / half, 1.0, 0.15);
}

// Fines in transport mode on a small dam break: total fines volume constant to round-off, fines
// only in cells that hold liquid, and the fines move downstream with the liquid.
TEST(FreeSurfacePsm, FinesGoWhereTheLiquidGoes) {
  const int nx = 48, ny = 6, nz = 24;
  const lbm::UnitConverter units(1e-2, 1e-3, 1000.0);
  lbm::FreeSurfaceParams p;
  p.tau = 0.8;
  p.gravity = {0.0, 0.0, -units.acceleration_to_lattice(9.81)};
  FsSolver fs(box(nx, ny, nz, {false, true, false}), p);
  fs.initialize([&](int x, int, int z, double& fill, double& rho, std::array<double, 3>& u) {
    fill = (x <= 12 && z <= 16) ? 1.0 : 0.0;
    rho = 1.0;
    u = {0, 0, 0};
  });
  std::vector<double> mult(fs.grid().cells(), 1.0), dens(fs.grid().cells(), 1.0);
  fs.attach_fluid_fields(mult.data(), dens.data());
  coupling::fines::FinesParams fp;
  fp.mode = coupling::fines::Mode::transport;
  coupling::fines::FinesModel fm(fs.geometry(), fs.fluid_spans(), units, fp);
  lbm::psm::SolidCoverage cov;  // no particles: E = 0 everywhere
  const double vol = 2e-4;      // m^3 (200 cells): a sphere of radius 3.6 cells inside the column
  fm.add_broken(vol, {0.06, 0.03, 0.06});
  double worst = 0.0, x0 = -1.0, xl0 = -1.0, xf = 0.0, xl = 0.0;
  std::size_t in_gas = 0;
  for (int s = 0; s < 600; ++s) {
    fs.step();
    fm.update(cov, fs);
    worst = std::max(worst, std::fabs(fm.fines_volume() - vol) / vol);
    // centroids of fines and of liquid mass along x
    double sf = 0, sfx = 0, sm = 0, smx = 0;
    in_gas = 0;
    for (const auto& sp : fs.fluid_spans())
      for (std::uint32_t k = 0; k < sp.length; ++k) {
        const std::size_t c = sp.start + k;
        const double x = fs.grid().coords(c)[0];
        const double v = fm.fines_in_cell(c);
        if (v > 0 && !fs.holds_fluid(c)) ++in_gas;
        sf += v; sfx += v * x;
        sm += fs.mass(c); smx += fs.mass(c) * x;
      }
    xf = sfx / sf;
    xl = smx / sm;
    if (s == 0) { x0 = xf; xl0 = xl; }
  }
  std::printf("[fs-fines] 600 steps: fines drift %.2e (relative), fines centroid x %.2f -> %.2f, liquid %.2f -> %.2f, "
              "cells with fines in the gas %zu\n", worst, x0, xf, xl0, xl, in_gas);
  EXPECT_LT(worst, 1e-12);
  EXPECT_EQ(in_gas, 0u);
  EXPECT_GT(xf - x0, 2.0);   // the fines moved downstream with the collapsing column
  EXPECT_GT(xl - xl0, 2.0);
}

// Where the fines fill the liquid, the transport's work list is the free surface's active cells
// (no marks; fines_model_impl.hpp). The cells it adds to the marked list hold no fines and have none
// next to them, so both lists give the same fines, cell for cell and bit for bit, while the column
// collapses (cells fill and empty with fines in them). The fines act back on the flow through the
// per-cell density and viscosity, so the two runs stay identical only if every update is.
TEST(FreeSurfacePsm, FinesDenseWorkListGivesTheMarkedListsBits) {
  const int nx = 40, ny = 6, nz = 20;
  const lbm::UnitConverter units(1e-2, 1e-3, 1000.0);
  lbm::FreeSurfaceParams p;
  p.tau = 0.8;
  p.gravity = {0.0, 0.0, -units.acceleration_to_lattice(9.81)};
  struct Run {
    std::unique_ptr<FsSolver> fs;
    std::vector<double> mult, dens;
    std::unique_ptr<coupling::fines::FinesModel> fm;
  };
  lbm::psm::SolidCoverage cov;  // no particles: E = 0 everywhere
  auto make = [&](bool dense) {
    Run r;
    r.fs = std::make_unique<FsSolver>(box(nx, ny, nz, {false, true, false}), p);
    r.fs->initialize([&](int x, int, int z, double& fill, double& rho, std::array<double, 3>& u) {
      fill = (x <= 10 && z <= 14) ? 1.0 : 0.0;
      rho = 1.0;
      u = {0, 0, 0};
    });
    r.mult.assign(r.fs->grid().cells(), 1.0);
    r.dens.assign(r.fs->grid().cells(), 1.0);
    r.fs->attach_fluid_fields(r.mult.data(), r.dens.data());
    coupling::fines::FinesParams fp;
    fp.mode = coupling::fines::Mode::transport;
    fp.dense_work_list = dense;
    r.fm = std::make_unique<coupling::fines::FinesModel>(r.fs->geometry(), r.fs->fluid_spans(), units, fp);
    for (int x = 1; x <= 10; ++x)  // a little fines in every cell of the column
      for (int y = 1; y <= ny; ++y)
        for (int z = 1; z <= 14; ++z) r.fm->add_broken(2e-8 * (1 + (x + 3 * y + 7 * z) % 5), {(x - 0.5) * 0.01, (y - 0.5) * 0.01, (z - 0.5) * 0.01});
    return r;
  };
  Run a = make(true), b = make(false);
  std::size_t differ = 0, steps_differ = 0;
  double max_diff = 0.0;
  for (int s = 0; s < 400; ++s) {
    a.fs->step();
    b.fs->step();
    a.fm->update(cov, *a.fs);
    b.fm->update(cov, *b.fs);
    std::size_t d = 0;
    for (std::size_t c = 0; c < a.fs->grid().cells(); ++c)
      if (a.fm->fines_in_cell(c) != b.fm->fines_in_cell(c)) {
        ++d;
        max_diff = std::max(max_diff, std::fabs(a.fm->fines_in_cell(c) - b.fm->fines_in_cell(c)));
      }
    differ += d;
    steps_differ += d > 0;
  }
  const auto st = a.fm->stats();
  std::printf("[fs-fines] dense against marked work list, 400 steps: %zu dense transports, %zu cells of %zu steps differ "
              "(max %.3e), %zu cells holding fines, %zu active\n",
              st.dense_transports, differ, steps_differ, max_diff, st.cells, a.fs->active_cells());
  EXPECT_GT(st.dense_transports, 300u);  // the dense list was taken (most steps)
  EXPECT_EQ(b.fm->stats().dense_transports, 0u);
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(a.fs->total_mass(), b.fs->total_mass());
}

// Hard case: a hundred spheres one cell across (the coarse slope-impact resolution) fall through
// a liquid pool with a free surface at real water viscosity (tau - 1/2 ~ 4e-6, Smagorinsky):
// the run stays finite, below the lattice speed limit, and conserves the liquid mass.
TEST(FreeSurfacePsm, SubCellSpheresInWaterStayStable) {
  const int nx = 20, ny = 10, nz = 20;
  const lbm::UnitConverter units(0.02, 5e-4, 1000.0);
  lbm::FreeSurfaceParams p;
  p.tau = 0.5 + 3.0 * units.viscosity_to_lattice(1e-6);
  p.gravity = {0.0, 0.0, -units.acceleration_to_lattice(9.81)};
  using Les = decltype(lbm::make_smagorinsky<double>(0.6, 0.17));
  lbm::FreeSurfaceSolver<double, Les> fs(box(nx, ny, nz, {false, false, false}), p, lbm::make_smagorinsky<double>(p.tau, 0.17));
  fs.initialize([&](int, int, int z, double& fill, double& rho, std::array<double, 3>& u) {
    fill = z <= 14 ? 1.0 : 0.0;
    rho = 1.0;
    u = {0, 0, 0};
  });
  auto dem = dem_system(2500.0, {0, 0, -9.81});
  for (int k = 0; k < 100; ++k)
    dem->add_particle({at(units, 2.0 + (k % 10) * 1.7, 2.0 + ((k / 10) % 4) * 1.9, 4.0 + (k / 40) * 3.0 + 0.3 * (k % 3)),
                       k % 2 ? 0.01 : 0.006, 0, false});
  coupling::CouplingParams cp;
  cp.psm.subcells = 3;
  coupling::CoupledStepT<decltype(fs)> cs(fs, *dem, units, cp);
  const double m0 = fs.total_mass();
  double umax = 0.0;
  for (int s = 0; s < 400; ++s) {
    cs.step();
    fs.for_each_active([&](std::size_t c, int, int, int) {
      const auto u = fs.velocity(c);
      const double sp = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
      umax = std::isfinite(sp) ? std::max(umax, sp) : 1e9;
    });
    if (umax > 0.3) { ADD_FAILURE() << "lattice speed " << umax << " at step " << s; break; }
  }
  const auto inv = fs.invariants();
  std::printf("[fs-psm] 100 sub-cell spheres, 400 steps: max lattice speed %.4f, mass drift %.2e, finite %d, sub-steps %d\n",
              umax, fs.total_mass() / m0 - 1.0, int(inv.finite), cs.substeps());
  EXPECT_TRUE(inv.finite);
  EXPECT_LT(std::fabs(fs.total_mass() / m0 - 1.0), 1e-12);
}
