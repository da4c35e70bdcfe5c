// Sphere-cube overlap accuracy, and exact momentum exchange between fluid and particles.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "coupling/psm/overlap.hpp"
#include "psm_fixture.hpp"

using namespace psmtest;

// Sum of cell fractions = sphere volume (the discrete volume that buoyancy is made of).
TEST(PsmOverlap, SphereVolumeFromCellFractions) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  for (double d : {4.0, 8.0, 12.0}) {
    const double r = 0.5 * d;
    double worst = 0.0, worst01 = 0.0;
    for (int trial = 0; trial < 5; ++trial) {
      const double c[3] = {U(rng), U(rng), U(rng)};
      double v = 0.0, v01 = 0.0;
      const int R = int(r) + 2;
      for (int z = -R; z <= R; ++z)
        for (int y = -R; y <= R; ++y)
          for (int x = -R; x <= R; ++x) {
            const double f = coupling::psm::sphere_cell_fraction(x - c[0], y - c[1], z - c[2], r, 5);
            EXPECT_GE(f, 0.0);
            EXPECT_LE(f, 1.0);
            v += f;
            // plain 0/1 sampling of the same sub-cells, for comparison
            int in = 0;
            for (int a = 0; a < 5; ++a)
              for (int b = 0; b < 5; ++b)
                for (int k = 0; k < 5; ++k) {
                  const double px = x - c[0] - 0.5 + (a + 0.5) / 5, py = y - c[1] - 0.5 + (b + 0.5) / 5,
                               pz = z - c[2] - 0.5 + (k + 0.5) / 5;
                  in += px * px + py * py + pz * pz < r * r;
                }
            v01 += in / 125.0;
          }
      const double V = 4.0 / 3.0 * pi * r * r * r;
      worst = std::max(worst, std::abs(v / V - 1.0));
      worst01 = std::max(worst01, std::abs(v01 / V - 1.0));
    }
    std::printf("[overlap] d = %4.1f cells: max |sum eps / V - 1| = %.2e (linearised 5^3), %.2e (0/1 5^3)\n", d, worst,
                worst01);
    EXPECT_LT(worst, d >= 8 ? 2e-3 : 5e-3);
  }
}

// The register-wide sub-cell sums (n = 3, 4, 5) and the run-time loop (other n) against the
// definition written out here: the mean over the n^3 sub-cell centres p of
// clamp(1/2 + (r^2 - |p|^2) n / (2 r), 0, 1), for boundary cells of spheres 2.4-12 cells across (the scenes: 2.4-4).
TEST(PsmOverlap, SubcellSumsEqualTheirDefinition) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0), R(1.2, 6.0);
  for (int n = 1; n <= 7; ++n) {
    double worst = 0.0;
    int boundary = 0;
    for (int trial = 0; trial < 4000; ++trial) {
      const double r = R(rng);
      // a cell near the surface: centre at distance r + U from the sphere centre, random direction
      double d[3] = {U(rng), U(rng), U(rng)};
      const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) + 1e-12, at = r + 0.9 * U(rng);
      for (double& v : d) v *= at / len;
      double sum = 0.0;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
          for (int k = 0; k < n; ++k) {
            const double p[3] = {d[0] - 0.5 + (a + 0.5) / n, d[1] - 0.5 + (b + 0.5) / n, d[2] - 0.5 + (k + 0.5) / n};
            const double p2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
            sum += std::clamp(0.5 + (r * r - p2) * n / (2.0 * r), 0.0, 1.0);
          }
      const double want = sum / (n * n * n), got = coupling::psm::sphere_cell_fraction(d[0], d[1], d[2], r, n);
      boundary += want > 0.0 && want < 1.0;
      worst = std::max(worst, std::abs(got - want));
    }
    EXPECT_GT(boundary, 1000) << "n = " << n;
    EXPECT_LT(worst, 1e-13) << "n = " << n;
  }
}

// The coupler visits only the cells a sample of a sphere can reach (psm_coupler.cpp, step 1): its
// contributions must be exactly the cells of the grid where the fraction is positive, found here by
// testing every cell of the box against every sphere (periodic images along y included), with the
// same fractions. Spheres 1.2-7 cells across at random positions, apart (no cap), walls at x and z.
TEST(PsmOverlap, CouplerCoversEveryCellASampleReaches) {
  const lbm::UnitConverter units{1e-3, 1e-4, 1000.0};
  const int nx = 30, ny = 14, nz = 16;
  const lbm::Geometry geo = box(nx, ny, nz, {false, true, false});
  lbm::FluidParams fp;
  const std::vector<lbm::Span> spans = lbm::FluidSolver<double>(geo, fp).fluid_spans();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int n : {3, 5}) {
    auto dem = dem_system(2500.0, {0, 0, 0});
    std::vector<std::array<double, 4>> spheres;  // lattice centre, radius
    while (spheres.size() < 12) {
      const double r = 0.6 + 2.9 * U(rng);
      const std::array<double, 4> s{0.5 + nx * U(rng), 0.5 + ny * U(rng), 0.5 + nz * U(rng), r};
      bool apart = true;
      for (const auto& o : spheres) {
        const double dy = std::remainder(s[1] - o[1], double(ny));
        apart = apart && std::hypot(s[0] - o[0], dy, s[2] - o[2]) > s[3] + o[3] + 2.0;
      }
      if (!apart) continue;
      spheres.push_back(s);
      dem->add_particle({at(units, s[0], s[1], s[2]), units.length_to_si(r), 0, false, {0, 0, 0}, {0, 0, 0}});
    }
    coupling::psm::PsmParams pp;
    pp.subcells = n;
    coupling::psm::PsmCouplerOf<double> cp(geo, spans, units, pp);
    cp.build(dem->particles());
    std::size_t expected = 0;
    for (std::size_t i = 0; i < spheres.size(); ++i) {
      const auto& s = spheres[i];
      std::map<std::size_t, double> want;  // cell -> fraction, every cell of the box
      for (int z = 1; z <= nz; ++z)
        for (int yu = -ny; yu <= 2 * ny; ++yu)  // unwrapped y: the sphere's periodic images
          for (int x = 1; x <= nx; ++x) {
            const double f = coupling::psm::sphere_cell_fraction(x - s[0], yu - s[1], z - s[2], s[3], n);
            if (f > 0.0) want[geo.grid().index(x, (yu - 1 + 2 * ny) % ny + 1, z)] += f;
          }
      std::map<std::size_t, double> got;
      for (const auto& c : cp.contributions())
        if (c.particle == i) got[c.cell] += c.eps;
      EXPECT_EQ(got.size(), want.size()) << "sphere " << i << ", r = " << s[3] << ", n = " << n;
      for (const auto& [cell, f] : want) {
        ASSERT_TRUE(got.count(cell)) << "cell " << cell << " of sphere " << i << " (fraction " << f << ") not covered";
        EXPECT_NEAR(got[cell], f, 1e-12) << "cell " << cell << " of sphere " << i;
      }
      expected += want.size();
    }
    EXPECT_EQ(cp.contributions().size(), expected);
    EXPECT_GT(expected, 500u);
  }
}

// Closed periodic box, no gravity: fluid momentum (sum of post-collision j) + particle momentum is
// conserved to round-off over a coupled run with moving, spinning particles, several per cell
// at their contact.
TEST(PsmMomentum, FluidPlusParticlesConservedToRoundOff) {
  const int n = 32;
  lbm::FluidParams fp;
  fp.model = lbm::CollisionModel::trt;
  fp.tau = 0.8;
  lbm::FluidSolver<double> fluid(box(n, n, n, {true, true, true}), fp);
  fluid.initialize([](int x, int, int z, double& rho, std::array<double, 3>& u) {
    rho = 1.0;
    u = {0.01 * std::sin(2 * pi * z / 32.0), 0.0, 0.005 * std::cos(2 * pi * x / 32.0)};
  });
  const lbm::UnitConverter units(1e-3, 1e-4, 1000.0);
  auto dem = dem_system(1500.0, {0, 0, 0});
  // two spheres close enough that cells between them are shared (several contributions per cell)
  dem->add_particle({at(units, 10.3, 16.1, 15.7), units.length_to_si(4.5), 0, false, {0.2, -0.1, 0.05}, {50.0, -20.0, 30.0}});
  dem->add_particle({at(units, 19.6, 16.4, 16.2), units.length_to_si(4.2), 0, false, {-0.1, 0.15, 0.0}, {0.0, 40.0, -10.0}});
  coupling::CouplingParams cp;
  cp.dem_substeps = 3;
  coupling::CoupledStep<double> cs(fluid, *dem, units, cp);

  auto total = [&] {
    const auto pf = fluid.total_momentum();  // no force: sum of post-collision j
    std::array<double, 3> p = pf;
    const auto& P = dem->particles();
    for (std::size_t i = 0; i < P.size(); ++i) {
      // particle momentum in lattice units: (m v / dt) is a force, F_lb x 1 step
      p[0] += units.force_to_lattice(P.mass[i] * P.v[i].x / units.dt());
      p[1] += units.force_to_lattice(P.mass[i] * P.v[i].y / units.dt());
      p[2] += units.force_to_lattice(P.mass[i] * P.v[i].z / units.dt());
    }
    return p;
  };
  const auto p0 = total();
  double scale = 0.0;
  {
    const auto& P = dem->particles();
    for (std::size_t i = 0; i < P.size(); ++i) scale += std::abs(units.force_to_lattice(P.mass[i] * norm(P.v[i]) / units.dt()));
  }
  std::size_t shared = 0;
  for (int s = 0; s < 300; ++s) {
    cs.step();
    if (s == 0) shared = cs.psm().stats().contributions - cs.psm().stats().covered_cells;
  }
  const auto p1 = total();
  double err = 0.0;
  for (int a = 0; a < 3; ++a) err = std::max(err, std::abs(p1[a] - p0[a]));
  const auto pf = fluid.total_momentum();
  std::printf("[momentum] shared cells %zu, particle momentum scale %.3e, fluid |P| change %.3e, drift %.3e\n", shared,
              scale, std::abs(pf[0] - 0.0), err);
  EXPECT_GT(shared, 0u);                 // the test does exercise several particles per cell
  EXPECT_LT(err, 1e-12 * scale);         // round-off
  // and the exchange was not trivial: the particles lost a good part of their momentum
  const auto& P = dem->particles();
  EXPECT_LT(norm(P.v[0]), 0.9 * norm(dem::Vec3{0.2, -0.1, 0.05}));
}
