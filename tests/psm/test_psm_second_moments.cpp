// The second solid moments EUU (lbm/psm/psm_kernel.hpp, second_moments): for a cell with one
// contribution the kernel forms EUU = EU EU / E (exact: eps u u = (eps u)(eps u)/eps), for a cell
// shared by several it reads what the coupler stored. Checked on the coupler's own coverage of two
// overlapping spinning spheres and an isolated one:
//  - the coupler flags exactly the slots with two or more contributions (all slots where more
//    than half of the groups of W slots hold one) and stores their sum eps u u at every slot
//    within W - 1 of a flagged one (the slots a register may read);
//  - with the slots it does not write set to NaN, the flow is the one of a coverage that stores the
//    exact EUU everywhere and reads it everywhere, to round-off (register kernel: TRT, gravity;
//    generic kernel: LES), and stays finite;
//  - forming EUU also for the shared cells (flags cleared) changes the flow well beyond round-off,
//    so the test sees whether the shared cells' moments are read.
// Float slots are read everywhere (lbm/psm/solid_coverage.hpp, forms_single_second_moments): the
// coupler writes every slot, and clearing the flags changes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "coupling/psm/psm_coupler.hpp"
#include "lbm/simd.hpp"
#include "psm_fixture.hpp"

using namespace psmtest;

namespace {

template <class T>
struct SharedCells {
  lbm::UnitConverter units{1e-3, 1e-4, 1000.0};
  lbm::Geometry geo = box(28, 20, 20, {true, true, true});
  std::unique_ptr<dem::System> dem = dem_system(1500.0, {0, 0, 0});
  std::vector<lbm::Span> spans;
  std::unique_ptr<coupling::psm::PsmCouplerOf<T>> coupler;

  SharedCells(const lbm::FluidParams& fp, bool dense) {
    // overlapping pair (a lens of cells with two contributions) and one sphere on its own; dense:
    // the pair and the third nearly on top of each other (most cells shared)
    const double x2 = dense ? 10.1 : 15.6, x3 = dense ? 9.0 : 23.0;
    dem->add_particle({at(units, 8.3, 10.1, 9.7), units.length_to_si(4.5), 0, false, {0.3, -0.1, 0.05}, {50.0, -20.0, 30.0}});
    dem->add_particle({at(units, x2, 10.4, 10.2), units.length_to_si(4.2), 0, false, {-0.2, 0.25, 0.0}, {0.0, 40.0, -10.0}});
    dem->add_particle({at(units, x3, 9.5, 10.5), units.length_to_si(3.0), 0, false, {0.1, 0.0, -0.2}, {30.0, 0.0, 0.0}});
    lbm::FluidSolver<T> probe(geo, fp);
    spans = probe.fluid_spans();
    coupler = std::make_unique<coupling::psm::PsmCouplerOf<T>>(geo, spans, units);
    coupler->build(dem->particles());
    // poison every EUU slot, then build again (same slots, capacity kept): what the coupler does
    // not write stays NaN
    auto& cov = coupler->coverage();
    for (auto& a : cov.EUU) std::fill(a.begin(), a.end(), std::numeric_limits<T>::quiet_NaN());
    coupler->build(dem->particles());
  }

  // sum eps u u per slot and the number of contributions per slot, from the contribution list
  void exact(std::vector<std::array<double, 6>>& euu, std::vector<int>& count) const {
    const std::size_t slots = coupler->coverage().slots;
    euu.assign(slots, {0, 0, 0, 0, 0, 0});
    count.assign(slots, 0);
    for (const auto& c : coupler->contributions()) {
      const auto us = coupler->solid_velocity(dem->particles(), c);
      const double* u = us.data();
      const double uu[6] = {u[0] * u[0], u[1] * u[1], u[2] * u[2], u[0] * u[1], u[0] * u[2], u[1] * u[2]};
      for (int a = 0; a < 6; ++a) euu[c.slot][a] += c.eps * uu[a];
      ++count[c.slot];
    }
  }
};

// Max |f_A - f_B| over all populations and fluid cells, after `steps` steps of three solvers on the
// coupler's coverage (A), the exact-everywhere one (B), and B with its flags cleared (C).
template <class T>
void expect_formed_equals_stored(const lbm::FluidParams& fp, double round_off, double visible, bool dense = false) {
  SharedCells<T> sc(fp, dense);
  const auto& cov = sc.coupler->coverage();
  std::vector<std::array<double, 6>> euu;
  std::vector<int> count;
  sc.exact(euu, count);
  constexpr std::size_t W = std::size_t(lbm::simd::Vec<T>::width);
  const std::size_t slots = cov.slots;
  constexpr bool forms = lbm::psm::forms_single_second_moments<T>;
  // flags: the shared cells, or all cells where more than half of the groups of W slots
  // hold one (double)
  std::size_t mixed = 0, checked = 0, groups = 0, shared_groups = 0;
  for (std::size_t s = 0; s < slots; s += W) {
    bool any = false;
    for (std::size_t t = s; t < std::min(s + W, slots); ++t) any = any || count[t] > 1;
    ++groups;
    shared_groups += any;
  }
  const bool all_read = forms && 2 * shared_groups > groups;
  EXPECT_EQ(all_read, dense && forms);
  for (std::size_t s = 0; s < slots; ++s) {
    ASSERT_EQ(int(cov.mixed[s]), all_read ? 1 : int(count[s] > 1)) << "slot " << s;
    mixed += count[s] > 1;
  }
  EXPECT_EQ(sc.coupler->stats().mixed_cells, mixed);
  ASSERT_GT(mixed, 20u);  // the pair does share a lens of cells
  if (!dense) {
    ASSERT_LT(mixed, slots / 4);  // and most cells have one contribution
  }
  for (std::size_t s = 0; s < slots; ++s) {
    bool near = !forms;
    for (std::size_t t = s >= W - 1 ? s - (W - 1) : 0; t < std::min(s + W, slots); ++t) near = near || cov.mixed[t];
    if (all_read) {
      EXPECT_TRUE(near);
    }
    if (!near) continue;
    ++checked;
    for (int a = 0; a < 6; ++a) EXPECT_NEAR(double(cov.EUU[a][s]), euu[s][a], 4 * std::numeric_limits<T>::epsilon() * 1e-2) << s;
  }
  EXPECT_GT(checked, mixed);
  if (!forms) {
    EXPECT_EQ(checked, slots);
  }

  lbm::psm::SolidCoverageOf<T> exact = cov, formed;
  for (std::size_t s = 0; s < slots; ++s) {
    for (int a = 0; a < 6; ++a) exact.EUU[a][s] = T(euu[s][a]);
    exact.mixed[s] = 1;
  }
  formed = exact;
  std::fill(formed.mixed.begin(), formed.mixed.end(), std::uint8_t(0));

  auto run = [&](lbm::psm::SolidCoverageOf<T>& c) {
    auto f = std::make_unique<lbm::FluidSolver<T>>(sc.geo, fp);
    f->initialize([](int x, int y, int z, double& rho, std::array<double, 3>& u) {
      rho = 1.0 + 0.001 * std::sin(2 * pi * y / 20.0);
      u = {0.02 * std::sin(2 * pi * z / 20.0), 0.01 * std::cos(2 * pi * x / 28.0), 0.0};
    });
    f->attach_coverage(&c);
    for (int s = 0; s < 20; ++s) f->step();
    return f;
  };
  lbm::psm::SolidCoverageOf<T> as_built = cov;
  const auto A = run(as_built), B = run(exact), C = run(formed);
  double dAB = 0.0, dCB = 0.0;
  for (const auto& sp : A->fluid_spans())
    for (std::uint32_t k = 0; k < sp.length; ++k)
      for (int i = 0; i < lbm::d3q19::Q; ++i) {
        const double a = A->population(i, sp.start + k), b = B->population(i, sp.start + k), c = C->population(i, sp.start + k);
        ASSERT_TRUE(std::isfinite(a)) << "cell " << sp.start + k;
        dAB = std::max(dAB, std::abs(a - b));
        dCB = std::max(dCB, std::abs(c - b));
      }
  std::printf("[second moments] %zu slots, %zu shared, %zu read: as built vs exact %.2e, all formed vs exact %.2e\n", slots,
              mixed, checked, dAB, dCB);
  EXPECT_LT(dAB, round_off);
  if (forms) {
    EXPECT_GT(dCB, visible);
  } else {
    EXPECT_LT(dCB, round_off);
  }
}

}  // namespace

TEST(PsmSecondMoments, RegisterKernelFormsSingleAndReadsSharedDouble) {
  lbm::FluidParams fp;
  fp.tau = 0.8;
  fp.gravity = {0, 0, -1e-5};
  expect_formed_equals_stored<double>(fp, 1e-15, 1e-7);
}

TEST(PsmSecondMoments, GenericKernelFormsSingleAndReadsSharedDouble) {
  lbm::FluidParams fp;
  fp.tau = 0.8;
  fp.rheology.smagorinsky = true;  // a relaxation provider: the generic PSM kernel
  expect_formed_equals_stored<double>(fp, 1e-15, 1e-7);
}

TEST(PsmSecondMoments, DenseSharingReadsEverywhere) {
  lbm::FluidParams fp;
  fp.tau = 0.8;
  fp.gravity = {0, 0, -1e-5};
  expect_formed_equals_stored<double>(fp, 1e-15, 1e-7, true);
}

TEST(PsmSecondMoments, FloatSlotsAreReadEverywhere) {
  lbm::FluidParams fp;
  fp.tau = 0.8;
  fp.gravity = {0, 0, -1e-5};
  expect_formed_equals_stored<float>(fp, 1e-9, 0.0);
}
