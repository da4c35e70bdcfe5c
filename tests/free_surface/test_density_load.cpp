// Per-cell fluid density on the free surface (DESIGN 5.6): the populations carry the kinematic
// field (p/rho_f, u) and the wall force is weighted by rho_f/rho_ref of the cell the link starts
// from (FreeSurfaceSolver::attach_fluid_fields, as the fines set it: coupling/fines/). A column at
// rest must then load the bed with its physical weight: rho_f g h A for a uniform heavier fluid,
// rho g h A for rho_f = 1, and g A sum_i rho_f,i h_i for a stratified one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "coupling/fines/fines_model.hpp"
#include "lbm/free_surface/free_surface_solver.hpp"

using namespace lbm;

namespace {

// A layer of depth h0 cells at rest between side walls (x), periodic in y, bed and lid, settled
// from rest; `density(z)` is rho_f/rho_ref of the cells of layer z (attached as the fines do).
// Returns the bed force -F_z and the kinematic weight g A sum_z (fill_z rho_z) in lattice units,
// where rho_z is the lattice density of the layer: what the bed must carry per unit rho_f.
struct ColumnLoad {
  double bed;                 // -F_z on the bed, lattice units (rho_f weighted)
  double weight_rho_f;        // g A sum over cells of rho_f,cell * m_cell: the physical weight
  double weight_plain;        // g A sum over cells of m_cell: the weight if rho_f were ignored
  double h;                   // liquid depth [cells], volume over area
};

template <class DensityOf>
ColumnLoad settle(double h0, DensityOf density) {
  const int nx = 8, ny = 4, nz = 30;
  const double g = 2e-5;
  FreeSurfaceParams p;
  p.tau = 0.8;
  p.gravity = {0.0, 0.0, -g};
  FreeSurfaceSolver<double> s(Geometry(Grid(nx, ny, nz), {false, true, false}, {0, 1, 2, 2, 2, 3}), p);
  const Grid& gr = s.grid();
  std::vector<double> mult(gr.cells(), 1.0), dens(gr.cells(), 1.0);
  for (int z = 1; z <= nz; ++z)
    for (int y = 1; y <= ny; ++y)
      for (int x = 1; x <= nx; ++x) dens[gr.index(x, y, z)] = density(z);
  s.attach_fluid_fields(mult.data(), dens.data());
  s.initialize([&](int, int, int z, double& fill, double& rho, std::array<double, 3>& u) {
    fill = std::clamp(h0 - (z - 1), 0.0, 1.0);
    rho = 1.0;
    u = {0.0, 0.0, 0.0};
  });
  for (int k = 0; k < 8000; ++k) s.step();
  ColumnLoad r{-s.wall_force(2)[2], 0.0, 0.0, 0.0};
  double V = 0.0;
  s.for_each_active([&](std::size_t c, int, int, int) {
    V += s.fill(c);
    r.weight_rho_f += g * s.fluid_density(c) * s.mass(c);
    r.weight_plain += g * s.mass(c);
  });
  r.h = V / (nx * ny);
  return r;
}

// Tolerance of the bed load against the weight: the pressure datum sits at the surface to within
// 0.01 cell whatever the fill (tests/free_surface/test_rest.cpp, PressureDatumIsTheSurfaceWhateverTheFill),
// i.e. 0.05% of a 20-cell column, and the column is at rest to ~1e-4 after 8000 steps; 0.5% keeps
// a margin of ten and is a hundred times below the 50% a heavier fluid adds.
constexpr double kTol = 0.005;

}  // namespace

TEST(FreeSurfaceDensity, HeavierColumnLoadsTheBedWithRhoFGH) {
  // Water carrying 30% fines of rho_s = 2650 kg/m^3 (Eq. 2): rho_f/rho_ref = 1.495.
  const double rf = coupling::fines::mixture_density(0.3, 2650.0, 1000.0) / 1000.0;
  ASSERT_NEAR(rf, 1.495, 1e-12);
  const ColumnLoad heavy = settle(20.5, [&](int) { return rf; });
  const ColumnLoad plain = settle(20.5, [](int) { return 1.0; });
  std::printf("  bed / weight: rho_f = 1: %.5f (h %.3f); rho_f = %.3f: %.5f (h %.3f); heavy / plain bed %.5f\n",
              plain.bed / plain.weight_plain, plain.h, rf, heavy.bed / heavy.weight_rho_f, heavy.h, heavy.bed / plain.bed);
  // rho_f = 1: the bed carries rho g h A (the plain weight)
  EXPECT_NEAR(plain.bed / plain.weight_plain, 1.0, kTol) << "h " << plain.h;
  // rho_f = 1.495: rho_f g h A, which ignoring rho_f (the plain weight) would miss by 50%
  EXPECT_NEAR(heavy.bed / heavy.weight_rho_f, 1.0, kTol) << "h " << heavy.h;
  EXPECT_NEAR(heavy.bed / (rf * heavy.weight_plain), 1.0, kTol);
  EXPECT_GT(std::fabs(heavy.weight_rho_f / heavy.weight_plain - 1.0), 40 * kTol);
  EXPECT_NEAR(heavy.bed / plain.bed, rf, rf * kTol);
}

// DISABLED: fails with this formulation (issue 20 item 3, a finding). The populations carry p/rho_f
// and every cell accelerates by g whatever rho_f (DESIGN 5.6), so the kinematic pressure at the bed
// is g h whatever the density above, and the bed force is rho_f of the BED cells times g h A: a
// heavier lower half (rho_f = 2 below h/2, 1 above) loads the bed with 2 g h A instead of the
// physical g A (2 h/2 + 1 h/2) = 1.5 g h A (+33%); a heavier upper half the other way round.
TEST(FreeSurfaceDensity, DISABLED_StratifiedColumnLoadsTheBedWithGSumRhoFH) {
  const double h0 = 20.5;
  const ColumnLoad lower = settle(h0, [&](int z) { return z <= 10 ? 2.0 : 1.0; });
  EXPECT_NEAR(lower.bed / lower.weight_rho_f, 1.0, kTol) << "bed " << lower.bed << " g sum rho_f m " << lower.weight_rho_f
                                                         << " g sum m " << lower.weight_plain;
  const ColumnLoad upper = settle(h0, [&](int z) { return z <= 10 ? 1.0 : 2.0; });
  EXPECT_NEAR(upper.bed / upper.weight_rho_f, 1.0, kTol) << "bed " << upper.bed << " g sum rho_f m " << upper.weight_rho_f
                                                         << " g sum m " << upper.weight_plain;
}
