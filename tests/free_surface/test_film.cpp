// A laminar film down an incline (Nusselt 1916; e.g. Bird, Stewart & Lightfoot, Transport
// Phenomena, Sec. 2.2), issue 23 item 4: a Newtonian layer of depth h on a bed at angle theta flows
// with the half-parabola u(zeta) = G/nu (h zeta - zeta^2 / 2), G = g sin(theta), so its surface
// velocity is u_s = G h^2 / (2 nu) and its flux q = G h^3 / (3 nu). The engine's film (TRT,
// half-way bounce-back bed, free surface on top, periodic along and across the slope) is run to its
// steady state at 4, 8 and 16 cells across, with the top cell full (fill 1) and half full (0.5),
// and read three ways:
//   - flux depth h_q = (3 nu q / G)^(1/3), q = sum of fill u_x over the column: the depth the
//     film's flux says it has;
//   - profile depth: the stress-free plane, the apex of the parabola a zeta + b zeta^2 fitted to
//     the velocities of the full cells (the bed at zeta = 0, exact with Lambda = 3/16);
//   - surface velocity: the fitted parabola at its apex, against G h^2 / (2 nu).
// Each against the film's own volume depth h = sum of fill (the lattice liquid compresses under its
// weight by 1.5 g_n h^2 cells, which the volume depth includes). The free surface's stress
// condition (Koerner et al. 2005) is first order: it sits at a fixed fraction of a cell from where
// the fill says the surface is (docs/free_surface_front_diagnosis.md), so the relative errors fall
// as 1/h.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "lbm/free_surface/free_surface_solver.hpp"

using namespace lbm;

namespace {

struct FilmResult {
  double h_volume;    // sum of fills [cells]
  double h_flux;      // (3 nu q / G)^(1/3)
  double h_profile;   // apex of the fitted parabola
  double u_surface;   // the fitted parabola at its apex
  double u_nusselt;   // G h_volume^2 / (2 nu)
};

// Top cell at fill `top` over H - 1 full cells (H cells holding liquid); u_s of the Nusselt film
// at 0.02 (lattice), run for 6 viscous times h^2 / nu + 2000 steps.
FilmResult run_film(int H, double top, bool stress_at_surface = false) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const double tau = 0.8, nu = (tau - 0.5) / 3.0, theta = std::atan(0.2);
  const double h0 = H - 1 + top;
  const double G = 0.02 * 2.0 * nu / (h0 * h0);
  FreeSurfaceParams p;
  p.model = CollisionModel::trt;
  p.tau = tau;
  p.stress_at_surface = stress_at_surface;
  p.gravity = {G, 0.0, -G / std::tan(theta)};
  const int nz = H + 4;
  FreeSurfaceSolver<double> s(Geometry(Grid(2, 2, nz), {true, true, false}, {0, 0, 0, 0, 1, 2}), p);
  s.initialize([&](int, int, int z, double& fill, double& rho, std::array<double, 3>& u) {
    fill = z < H ? 1.0 : (z == H ? top : 0.0);
    rho = 1.0;
    u = {0.0, 0.0, 0.0};
  });
  const long steps = long(6.0 * h0 * h0 / nu) + 2000;
  for (long k = 0; k < steps; ++k) s.step();
  omp_set_num_threads(threads);
  const auto inv = s.invariants();
  EXPECT_TRUE(inv.finite);
  EXPECT_EQ(inv.liquid_touching_gas, 0u);

  FilmResult r{};
  double q = 0.0;
  std::vector<double> zs, us;
  for (int z = 1; z <= nz; ++z) {
    const std::size_t c = s.grid().index(1, 1, z);
    if (!(s.flag(c) & (fs::kLiquid | fs::kInterface))) continue;
    const double f = std::clamp(s.fill(c), 0.0, 1.0);
    r.h_volume += f;
    q += f * s.velocity(c)[0];
    if (s.flag(c) & fs::kLiquid) { zs.push_back(z - 0.5); us.push_back(s.velocity(c)[0]); }
  }
  // least squares u = a zeta + b zeta^2 over the full cells
  double s22 = 0, s23 = 0, s33 = 0, r2 = 0, r3 = 0;
  for (std::size_t k = 0; k < zs.size(); ++k) {
    const double z = zs[k], z2 = z * z;
    s22 += z2; s23 += z2 * z; s33 += z2 * z2; r2 += z * us[k]; r3 += z2 * us[k];
  }
  const double det = s22 * s33 - s23 * s23;
  const double a = (r2 * s33 - r3 * s23) / det, b = (s22 * r3 - s23 * r2) / det;
  r.h_profile = -a / (2.0 * b);
  r.u_surface = a * r.h_profile + b * r.h_profile * r.h_profile;
  r.h_flux = std::cbrt(3.0 * nu * q / G);
  r.u_nusselt = G * r.h_volume * r.h_volume / (2.0 * nu);
  return r;
}

}  // namespace

// The film's depth (by its flux and by its stress-free plane) and its surface velocity against the
// Nusselt film of its volume depth, at 4, 8 and 16 cells, the top cell full and half full.
// Measured (session 24): a full top cell flows at its volume depth, to +0.01 cell (flux) and
// +0.04 cell (profile), surface velocity +1.2 / +0.54 / +0.26%. A half-full top cell flows as if the
// film reached that cell's gas face: +0.25 cell (flux), +0.54 cell (profile), surface velocity
// +32 / +14 / +6.8%. Koerner's stress-free condition sits at the link midpoint, where the fill says
// nothing about the surface (Bogner, Ammer & Ruede 2015, J. Comput. Phys. 297, call it first order
// for that reason). So the bounds are first-order ones with the surface off by at most
// delta = (1 - fill) + 0.1 cell: each depth within delta, and the surface velocity, which goes as
// h^2, within 2 delta / h. The errors must fall with each doubling by at least 1.6 (first order: 2;
// measured 2.05-2.83). The fix, the stress condition at the surface, is tested by
// StressAtTheSurfaceFlowsAtTheVolumeDepthWhateverTheTopFill.
TEST(NusseltFilm, DepthAndSurfaceVelocityErrorsFallWithTheFilmsResolution) {
  for (double top : {1.0, 0.5}) {
    const double delta = (1.0 - top) + 0.1;
    std::vector<double> eq, ep, eu;
    for (int H : {4, 8, 16}) {
      const FilmResult r = run_film(H, top);
      eq.push_back(std::fabs(r.h_flux / r.h_volume - 1.0));
      ep.push_back(std::fabs(r.h_profile / r.h_volume - 1.0));
      eu.push_back(std::fabs(r.u_surface / r.u_nusselt - 1.0));
      std::printf("[film H=%d top fill %.1f] volume depth %.4f, flux depth %.4f (%+.4f cell), profile depth %.4f (%+.4f cell), "
                  "surface u %+.3f%% of Nusselt\n",
                  H, top, r.h_volume, r.h_flux, r.h_flux - r.h_volume, r.h_profile, r.h_profile - r.h_volume,
                  100.0 * (r.u_surface / r.u_nusselt - 1.0));
      EXPECT_NEAR(r.h_flux, r.h_volume, delta) << "H " << H << " top " << top;
      EXPECT_NEAR(r.h_profile, r.h_volume, delta) << "H " << H << " top " << top;
      EXPECT_LT(eu.back(), 2.0 * delta / r.h_volume) << "H " << H << " top " << top;
    }
    for (std::size_t k = 0; k + 1 < eq.size(); ++k) {
      std::printf("[film top fill %.1f] error ratio at this doubling: flux depth %.2f, profile depth %.2f, surface u %.2f\n", top,
                  eq[k] / eq[k + 1], ep[k] / ep[k + 1], eu[k] / eu[k + 1]);
      EXPECT_GT(eq[k], 1.6 * eq[k + 1]) << "flux depth, top " << top;
      EXPECT_GT(ep[k], 1.6 * ep[k + 1]) << "profile depth, top " << top;
      EXPECT_GT(eu[k], 1.6 * eu[k + 1]) << "surface velocity, top " << top;
    }
  }
}

// With the stress condition at the surface (FreeSurfaceParams::stress_at_surface, interpolated
// anti-bounce-back, lbm/free_surface/surface_stress.hpp) a film whose top cell is 1, 3/4 or 1/2 full
// flows at its volume depth, to 0.1 cell by its flux and by its profile, and its surface velocity
// error falls with each doubling. Measured (session 25), flux / profile depth error in cells and
// surface velocity at 4 / 8 / 16 cells:
//   fill 1:    -0.017..-0.025 / -0.023..-0.031, u_s -2.3 / -1.2 / -0.61%
//   fill 3/4:  -0.043..-0.051 / -0.078..-0.084, u_s -5.3 / -2.6 / -1.3%
//   fill 1/2:  +0.028..+0.020 / +0.064..+0.057, u_s +2.3 / +1.1 / +0.51% (Koerner: +0.25 / +0.54, +32 / +14 / +6.8%)
// Below half full the node lies in the gas above the surface, where the interpolation cannot reach
// (q is clamped to 0: the condition at the node); fill 1/4 measured +0.14 / +0.31 cell, u_s +19 /
// +8.2 / +3.8% (Koerner: +0.28 / +0.57 at 8 cells, session 23), the bound there is 0.4 cell.
TEST(NusseltFilm, StressAtTheSurfaceFlowsAtTheVolumeDepthWhateverTheTopFill) {
  for (double top : {1.0, 0.75, 0.5, 0.25}) {
    const double bound = top >= 0.5 ? 0.1 : 0.4;
    std::vector<double> eu;
    for (int H : {4, 8, 16}) {
      const FilmResult r = run_film(H, top, true);
      std::printf("[film, stress at the surface, H=%d top fill %.2f] volume depth %.4f, flux depth %+.4f cell, profile depth %+.4f cell, "
                  "surface u %+.3f%% of Nusselt\n",
                  H, top, r.h_volume, r.h_flux - r.h_volume, r.h_profile - r.h_volume, 100.0 * (r.u_surface / r.u_nusselt - 1.0));
      EXPECT_NEAR(r.h_flux, r.h_volume, bound) << "H " << H << " top " << top;
      EXPECT_NEAR(r.h_profile, r.h_volume, bound) << "H " << H << " top " << top;
      eu.push_back(std::fabs(r.u_surface / r.u_nusselt - 1.0));
    }
    for (std::size_t k = 0; k + 1 < eu.size(); ++k) EXPECT_GT(eu[k], 1.6 * eu[k + 1]) << "surface velocity, top " << top;
  }
}

