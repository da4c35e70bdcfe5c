// The coverage snap (coupling/psm/psm_coupler.hpp, PsmParams::snap; issue 22): overlaps taken at
// sphere centres rounded to multiples of h cells, and reused while a sphere's rounded centre stays.
//  - The reuse is an optimisation only: after moves (some within their snap cell, some across),
//    new velocities and a reordering of the particle slots, the coverage is bit for bit that of a
//    fresh coupler built on the present state.
//  - The approximation is the rounding: each sphere's solid field is that of a sphere displaced by
//    at most h/2 per axis, with its volume, measured here against the exact path (h = 0).
#include <gtest/gtest.h>

#include <cstring>
#include <numeric>
#include <random>

#include "coupling/psm/psm_coupler.hpp"
#include "psm_fixture.hpp"

using namespace psmtest;

namespace {

template <class S>
void expect_same_coverage(const coupling::psm::PsmCouplerOf<S>& a, const coupling::psm::PsmCouplerOf<S>& b) {
  const auto& ca = a.contributions();
  const auto& cb = b.contributions();
  ASSERT_EQ(ca.size(), cb.size());
  for (std::size_t k = 0; k < ca.size(); ++k) {
    ASSERT_EQ(ca[k].cell, cb[k].cell) << "contribution " << k;
    ASSERT_EQ(ca[k].particle, cb[k].particle) << "contribution " << k;
    ASSERT_EQ(ca[k].slot, cb[k].slot) << "contribution " << k;
    ASSERT_EQ(std::memcmp(&ca[k].eps, &cb[k].eps, sizeof(double)), 0) << "contribution " << k;
    ASSERT_EQ(std::memcmp(ca[k].r, cb[k].r, sizeof ca[k].r), 0) << "contribution " << k;
  }
  const auto& A = a.coverage();
  const auto& B = b.coverage();
  ASSERT_EQ(A.slots, B.slots);
  ASSERT_EQ(A.covered.size(), B.covered.size());
  for (std::size_t s = 0; s < A.covered.size(); ++s) {
    EXPECT_EQ(A.covered[s].start, B.covered[s].start);
    EXPECT_EQ(A.covered[s].length, B.covered[s].length);
    EXPECT_EQ(A.covered[s].slot, B.covered[s].slot);
  }
  ASSERT_EQ(A.uncovered.size(), B.uncovered.size());
  const std::size_t n = A.slots;
  EXPECT_EQ(std::memcmp(A.E.data(), B.E.data(), n * sizeof(S)), 0);
  EXPECT_EQ(std::memcmp(A.mixed.data(), B.mixed.data(), n), 0);
  for (int d = 0; d < 3; ++d) EXPECT_EQ(std::memcmp(A.EU[d].data(), B.EU[d].data(), n * sizeof(S)), 0);
  for (std::size_t s = 0; s < n; ++s) {
    if (!(A.mixed[s] || !lbm::psm::forms_single_second_moments<S>)) continue;
    for (int d = 0; d < 6; ++d) ASSERT_EQ(std::memcmp(&A.EUU[d][s], &B.EUU[d][s], sizeof(S)), 0) << "slot " << s;
  }
}

}  // namespace

// Moves, new velocities and a reordering between two builds of one coupler: the same bits as a
// fresh coupler on the present state, with some spheres reusing their overlaps and some not.
TEST(CoverageSnap, ReuseGivesTheBitsOfAFreshBuild) {
  const lbm::UnitConverter units{1e-3, 1e-4, 1000.0};
  const int nx = 30, ny = 14, nz = 16;
  const lbm::Geometry geo = box(nx, ny, nz, {false, true, false});
  lbm::FluidParams fp;
  const std::vector<lbm::Span> spans = lbm::FluidSolver<double>(geo, fp).fluid_spans();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto dem = dem_system(2500.0, {0, 0, 0});
  for (int i = 0; i < 60; ++i) {  // overlapping spheres 0.8-7 cells across (shared and capped cells), some sub-cell (CIC)
    const double r = i % 10 == 0 ? 0.4 : 0.4 + 3.1 * U(rng);
    dem->add_particle({at(units, 2 + (nx - 3) * U(rng), ny * U(rng), 2 + (nz - 3) * U(rng)), units.length_to_si(r), 0, false,
                       {U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5}, {10 * U(rng), -10 * U(rng), 5 * U(rng)}});
  }
  // with the drag closure (since session 24 its kernel cubes are snapped and reused too): the
  // spheres below 4 cells across take it, the rest the sampled overlap
  for (const bool closure : {false, true})
  for (const double h : {0.0625, 0.25}) {
    coupling::psm::PsmParams pp;
    pp.subcells = 3;
    pp.snap = h;
    pp.parallel = lbm::ParallelThresholds::always();  // the threaded passes on this small box too
    if (closure) {
      pp.drag.model = coupling::psm::DragModel::di_felice;
      pp.drag.resolved_diameter = 4.0;
      pp.viscosity = 1e-3;
    }
    std::vector<coupling::psm::ClosureSample> samples;
    auto sample = [&] {  // the fluid at each particle, as the coupled step gives it
      samples.resize(dem->particles().size());
      for (auto& c : samples) c = {{0.01 * U(rng), 0.0, -0.01 * U(rng)}, 1.0 + 0.2 * U(rng), 1.0 + U(rng)};
      return closure ? &samples : nullptr;
    };
    coupling::psm::PsmCouplerOf<double> reusing(geo, spans, units, pp);
    reusing.build(dem->particles(), sample());
    EXPECT_EQ(reusing.stats().reused, 0u);
    auto& P = dem->particles();
    for (int round = 0; round < 3; ++round) {
      for (std::size_t i = 0; i < P.size(); ++i) {
        // a third stays within a hundredth of a cell, a third moves a fraction of h, a third a cell
        const double step = (i % 3 == 0 ? 0.01 : i % 3 == 1 ? 0.3 * h : 1.0) * (U(rng) - 0.5);
        P.x[i] = P.x[i] + dem::Vec3{units.length_to_si(step), units.length_to_si(-step), units.length_to_si(0.5 * step)};
        P.v[i] = dem::Vec3{U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5};
        P.omega[i] = dem::Vec3{10 * U(rng), 0.0, -10 * U(rng)};
      }
      if (round == 2) {  // the DEM's spatial sort: slots hold other particles
        std::vector<std::int64_t> order(P.size());
        std::iota(order.begin(), order.end(), 0);
        std::shuffle(order.begin(), order.end(), rng);
        P.permute(order);
      }
      const auto* cs = sample();
      reusing.build(P, cs);
      coupling::psm::PsmCouplerOf<double> fresh(geo, spans, units, pp);
      fresh.build(P, cs);
      SCOPED_TRACE("h = " + std::to_string(h) + ", round " + std::to_string(round) + (closure ? ", closure" : ""));
      expect_same_coverage(reusing, fresh);
      if (closure) {
        ASSERT_EQ(reusing.closure_weights().size(), P.size());
        EXPECT_EQ(std::memcmp(reusing.closure_weights().data(), fresh.closure_weights().data(), P.size() * sizeof(double)), 0);
        EXPECT_GT(reusing.stats().closure_spheres, P.size() / 3);
        const auto& A = reusing.coverage();
        EXPECT_EQ(std::memcmp(A.B.data(), fresh.coverage().B.data(), A.slots * sizeof(double)), 0);
      }
      EXPECT_EQ(fresh.stats().reused, 0u);
      if (round < 2) {  // the spheres that stayed reuse; those that moved a cell do not
        EXPECT_GT(reusing.stats().reused, P.size() / 4);
        EXPECT_LT(reusing.stats().reused, P.size() * 5 / 6);
      }
    }
  }
}

// A deposit at rest: between builds every sphere stays at its snapped centre (moves of a small
// fraction of h) while its velocity changes. The kept geometry (PsmParams::keep_geometry: cells,
// slots, capped fractions of the last build; only the moments formed anew) gives the bits of the
// full build, with and without the drag closure, capped cells included; a sphere that crosses to
// another snapped centre sends the next build down the full path.
TEST(CoverageSnap, KeptGeometryGivesTheBitsOfAFullBuild) {
  const lbm::UnitConverter units{1e-3, 1e-4, 1000.0};
  const int nx = 30, ny = 14, nz = 16;
  const lbm::Geometry geo = box(nx, ny, nz, {false, true, false});
  lbm::FluidParams fp;
  const std::vector<lbm::Span> spans = lbm::FluidSolver<double>(geo, fp).fluid_spans();
  const double h = 0.0625;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto dem = dem_system(2500.0, {0, 0, 0});
  for (int i = 0; i < 60; ++i) {  // overlapping spheres 1.2-7 cells across, centres h/8 from a snapped one
    const double r = 0.6 + 2.9 * U(rng);
    auto snapped = [&](double x) { return h * std::nearbyint(x / h) + h / 8; };
    dem->add_particle({at(units, snapped(2 + (nx - 3) * U(rng)), snapped(ny * U(rng)), snapped(2 + (nz - 3) * U(rng))),
                       units.length_to_si(r), 0, false, {U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5}, {10 * U(rng), -10 * U(rng), 5 * U(rng)}});
  }
  const dem::Particles start = dem->particles();
  for (const bool closure : {false, true}) {
    dem->particles() = start;
    auto& P = dem->particles();
    coupling::psm::PsmParams pp;
    pp.subcells = 3;
    pp.snap = h;
    pp.parallel = lbm::ParallelThresholds::always();
    if (closure) {
      pp.drag.model = coupling::psm::DragModel::di_felice;
      pp.drag.resolved_diameter = 4.0;
      pp.viscosity = 1e-3;
    }
    coupling::psm::PsmParams full_p = pp;
    full_p.keep_geometry = false;
    coupling::psm::PsmCouplerOf<double> keeping(geo, spans, units, pp), full(geo, spans, units, full_p);
    std::vector<coupling::psm::ClosureSample> samples(P.size());
    std::size_t kept = 0;
    for (int round = 0; round < 6; ++round) {
      for (auto& c : samples) c = {{0.01 * U(rng), 0.0, -0.01 * U(rng)}, 1.0 + 0.2 * U(rng), 1.0 + U(rng)};
      for (std::size_t i = 0; i < P.size(); ++i) {  // at rest: a thousandth of h; round 3: one sphere crosses
        const double step = units.length_to_si((round == 3 && i == 7 ? 0.6 : 1e-3 * (U(rng) - 0.5)) * h);
        P.x[i] = P.x[i] + dem::Vec3{step, -step, step};
        P.v[i] = dem::Vec3{U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5};
        P.omega[i] = dem::Vec3{10 * U(rng), 0.0, -10 * U(rng)};
      }
      const auto* cs = closure ? &samples : nullptr;
      keeping.build(P, cs);
      full.build(P, cs);
      SCOPED_TRACE("round " + std::to_string(round) + (closure ? ", closure" : ""));
      expect_same_coverage(keeping, full);
      EXPECT_EQ(keeping.stats().capped_cells, full.stats().capped_cells);
      EXPECT_EQ(std::memcmp(&keeping.stats().solid_volume, &full.stats().solid_volume, sizeof(double)), 0);
      if (closure) {
        EXPECT_EQ(std::memcmp(keeping.closure_weights().data(), full.closure_weights().data(), P.size() * sizeof(double)), 0);
        EXPECT_EQ(std::memcmp(keeping.coverage().B.data(), full.coverage().B.data(), keeping.coverage().slots * sizeof(double)), 0);
      }
      // kept from the second build on, except the build after the crossing
      EXPECT_EQ(keeping.stats().geometry_kept, round > 0 && round != 3);
      EXPECT_FALSE(full.stats().geometry_kept);
      kept += keeping.stats().geometry_kept;
    }
    EXPECT_EQ(kept, 4u);
    EXPECT_GT(keeping.stats().capped_cells, 0u) << "the caps are kept too";
    EXPECT_GT(keeping.stats().mixed_cells, 0u);
  }
}

// Against the exact path: a snapped sphere's solid field is the exact field of the sphere at the
// rounded centre (cell by cell), so it is the exact one displaced by at most h/2 per axis: the
// centroids differ by the rounding, and the cell-by-cell difference is that of a displacement
// (L1 at most the surface times the shift).
TEST(CoverageSnap, SnappedFieldIsTheExactOneShiftedByAtMostHalfTheSnap) {
  const lbm::UnitConverter units{1e-3, 1e-4, 1000.0};
  const int nx = 16, ny = 16, nz = 16;
  const lbm::Geometry geo = box(nx, ny, nz, {false, false, false});
  lbm::FluidParams fp;
  const std::vector<lbm::Span> spans = lbm::FluidSolver<double>(geo, fp).fluid_spans();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  struct Field {
    double volume = 0, centroid[3] = {0, 0, 0};
    std::vector<double> E;
  };
  auto field = [&](const coupling::psm::PsmCouplerOf<double>& c) {
    Field f;
    f.E.assign(geo.grid().cells(), 0.0);
    for (const auto& k : c.contributions()) f.E[k.cell] += k.eps;
    for (int z = 1; z <= nz; ++z)
      for (int y = 1; y <= ny; ++y)
        for (int x = 1; x <= nx; ++x) {
          const double e = f.E[geo.grid().index(x, y, z)];
          f.volume += e;
          f.centroid[0] += e * x; f.centroid[1] += e * y; f.centroid[2] += e * z;
        }
    for (double& v : f.centroid) v /= f.volume;
    return f;
  };
  for (const double r : {1.2, 2.0, 3.5}) {  // the main job's spheres are 1.2 and 2 cells in radius
    for (const double h : {0.0625, 0.25, 0.5}) {
      double worst_volume = 0, worst_shift = 0, worst_l1 = 0, moved = 0;
      for (int trial = 0; trial < 20; ++trial) {
        const double c[3] = {8.5 + U(rng), 8.5 + U(rng), 8.5 + U(rng)};
        auto dem = dem_system(2500.0, {0, 0, 0});
        dem->add_particle({at(units, c[0], c[1], c[2]), units.length_to_si(r), 0, false, {0, 0, 0}, {0, 0, 0}});
        coupling::psm::PsmParams exact_p, snap_p;
        exact_p.subcells = snap_p.subcells = 3;
        snap_p.snap = h;
        coupling::psm::PsmCouplerOf<double> exact(geo, spans, units, exact_p), snapped(geo, spans, units, snap_p);
        exact.build(dem->particles());
        snapped.build(dem->particles());
        const Field fe = field(exact), fs = field(snapped);
        {  // the exact path at the rounded centre
          auto dem_r = dem_system(2500.0, {0, 0, 0});
          dem_r->add_particle({at(units, h * std::nearbyint(c[0] / h), h * std::nearbyint(c[1] / h), h * std::nearbyint(c[2] / h)),
                               units.length_to_si(r), 0, false, {0, 0, 0}, {0, 0, 0}});
          coupling::psm::PsmCouplerOf<double> at_rounded(geo, spans, units, exact_p);
          at_rounded.build(dem_r->particles());
          const Field fr = field(at_rounded);
          for (std::size_t k = 0; k < fr.E.size(); ++k) ASSERT_NEAR(fs.E[k], fr.E[k], 1e-12) << "cell " << k << ", r = " << r << ", h = " << h;
          worst_volume = std::max(worst_volume, std::abs(fs.volume / (4.0 / 3.0 * pi * r * r * r) - 1.0));
        }
        // the shift of the centroid against the rounding of the centre (h/2 per axis at most)
        double shift2 = 0, snap2 = 0;
        for (int a = 0; a < 3; ++a) {
          const double rounded = h * std::nearbyint(c[a] / h);
          shift2 += (fs.centroid[a] - fe.centroid[a]) * (fs.centroid[a] - fe.centroid[a]);
          snap2 += (rounded - c[a]) * (rounded - c[a]);
          EXPECT_LE(std::abs(rounded - c[a]), 0.5 * h + 1e-12);
        }
        worst_shift = std::max(worst_shift, std::sqrt(shift2));
        moved = std::max(moved, std::sqrt(snap2));
        double l1 = 0;
        for (std::size_t k = 0; k < fe.E.size(); ++k) l1 += std::abs(fs.E[k] - fe.E[k]);
        worst_l1 = std::max(worst_l1, l1 / (4.0 * pi * r * r * std::max(std::sqrt(snap2), 1e-12)));
        // the field follows the rounded centre: the centroids differ by the rounding, to the
        // sampling's error (a few hundredths of a cell at n = 3)
        EXPECT_NEAR(std::sqrt(shift2), std::sqrt(snap2), 0.03 + 0.1 * std::sqrt(snap2)) << "r = " << r << ", h = " << h;
      }
      std::printf("[snap] r = %.1f cells, h = %.4f: |volume / (4/3 pi r^3) - 1| %.1e, centroid shift %.3f (rounding up to %.3f), L1 / (area x shift) %.2f\n",
                  r, h, worst_volume, worst_shift, moved, worst_l1);
      EXPECT_LT(worst_volume, r < 1.5 ? 2e-2 : 6e-3) << "r = " << r << ", h = " << h;  // the n = 3 sampling's own volume error
      EXPECT_LE(worst_shift, 0.5 * std::sqrt(3.0) * h + 0.03);
      EXPECT_GT(moved, 0.25 * h);                 // the rounding did move the centres
      EXPECT_LT(worst_l1, 0.6);  // a displacement: the mean of |n . shift| over a sphere is |shift| / 2
    }
  }
}

// The same for the drag closure's kernel cubes (since session 24 snapped and reused too): a sphere
// under the closure puts its volume on the cube of side max(d, 2) cells about its centre; snapped,
// it is the exact cube at the rounded centre, cell by cell, with the sphere's whole volume, and its
// centroid moves with the rounding.
TEST(CoverageSnap, SnappedKernelCubeIsTheExactOneAtTheRoundedCentre) {
  const lbm::UnitConverter units{1e-3, 1e-4, 1000.0};
  const int n = 16;
  const lbm::Geometry geo = box(n, n, n, {false, false, false});
  lbm::FluidParams fp;
  const std::vector<lbm::Span> spans = lbm::FluidSolver<double>(geo, fp).fluid_spans();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  auto field = [&](const coupling::psm::PsmCouplerOf<double>& c, double centroid[3]) {
    std::vector<double> E(geo.grid().cells(), 0.0);
    double vol = 0;
    for (int a = 0; a < 3; ++a) centroid[a] = 0;
    for (const auto& k : c.contributions()) {
      E[k.cell] += k.eps;
      const auto q = geo.grid().coords(k.cell);
      vol += k.eps;
      for (int a = 0; a < 3; ++a) centroid[a] += k.eps * q[a];
    }
    for (int a = 0; a < 3; ++a) centroid[a] /= vol;
    return std::pair{E, vol};
  };
  const std::vector<coupling::psm::ClosureSample> sample{{{0.0, 0.0, 0.0}, 1.0, 1.0}};
  for (const double r : {1.2, 2.0}) {  // the main job's spheres, both under the closure
    for (const double h : {0.0625, 0.25}) {
      for (int trial = 0; trial < 10; ++trial) {
        const double c[3] = {8.5 + U(rng), 8.5 + U(rng), 8.5 + U(rng)}, cr[3] = {h * std::nearbyint(c[0] / h), h * std::nearbyint(c[1] / h), h * std::nearbyint(c[2] / h)};
        coupling::psm::PsmParams exact_p;
        exact_p.drag.model = coupling::psm::DragModel::di_felice;
        coupling::psm::PsmParams snap_p = exact_p;
        snap_p.snap = h;
        auto one = [&](const double* x) {
          auto d = dem_system(2500.0, {0, 0, 0});
          d->add_particle({at(units, x[0], x[1], x[2]), units.length_to_si(r), 0, false, {0, 0, 0}, {0, 0, 0}});
          return d;
        };
        auto dem = one(c), dem_r = one(cr);
        coupling::psm::PsmCouplerOf<double> snapped(geo, spans, units, snap_p), at_rounded(geo, spans, units, exact_p),
            exact(geo, spans, units, exact_p);
        snapped.build(dem->particles(), &sample);
        at_rounded.build(dem_r->particles(), &sample);
        exact.build(dem->particles(), &sample);
        ASSERT_EQ(snapped.stats().closure_spheres, 1u);
        double gs[3], gr[3], ge[3];
        const auto [Es, vs] = field(snapped, gs);
        const auto [Er, vr] = field(at_rounded, gr);
        const auto [Ee, ve] = field(exact, ge);
        for (std::size_t k = 0; k < Es.size(); ++k) ASSERT_NEAR(Es[k], Er[k], 1e-12) << "cell " << k << ", r = " << r << ", h = " << h;
        EXPECT_NEAR(vs, 4.0 / 3.0 * pi * r * r * r, 1e-9) << "the sphere's volume, whole";
        // the cube's discrete centroid (cell centres weighted by the overlaps) moves with its centre
        // at a rate between floor(L)/L and ceil(L)/L (the cells the cube's two faces lie in): exactly
        // at an integer side, 0.83-1.25 for the 2.4-cell cube
        const double L = std::max(2.0 * r, 2.0);
        for (int a = 0; a < 3; ++a) {
          const double moved = cr[a] - c[a], got = gs[a] - ge[a];
          EXPECT_GE(got * (moved >= 0 ? 1 : -1), std::floor(L) / L * std::abs(moved) - 1e-9) << "axis " << a << ", r = " << r << ", h = " << h;
          EXPECT_LE(got * (moved >= 0 ? 1 : -1), std::ceil(L) / L * std::abs(moved) + 1e-9) << "axis " << a << ", r = " << r << ", h = " << h;
          EXPECT_LE(std::abs(cr[a] - c[a]), 0.5 * h + 1e-12);
        }
      }
    }
  }
}
