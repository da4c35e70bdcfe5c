// The free surface's threaded code (issue 20): the main job has ~80 k active cells, above the
// 32,768 from which the kernel, the conversions and the fill pass enter their OpenMP regions, so
// a small box with the default thresholds never runs it. Here the thresholds are forced to 0
// (lbm::ParallelThresholds::always) on a dam break with a periodic axis (the ghost exchange is
// threaded too), run on 1 and on 2 threads. Both must keep the model's invariants at every step
// (mass to round-off, no liquid cell touching gas, fills in [0, 1]), and the two runs must agree
// bit for bit: every cell's update reads only the previous step, each conversion list is merged in
// a fixed order, and the only reduction (the interface count) is an integer.
#include <gtest/gtest.h>
#include <omp.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "lbm/free_surface/free_surface_solver.hpp"

using namespace lbm;

namespace {

struct State {
  std::vector<double> f, mass, fill;
  std::vector<std::uint8_t> flags;
  double total_mass = 0;
  std::size_t active = 0;
  long conversions = 0;
};

// A column 24 x 8 x 30 of a 72 x 8 x 40 box (y periodic), released at rest, `steps` steps.
State run(int threads, bool threaded, int steps, double* worst_mass, std::size_t* worst_touching) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  const int nx = 72, ny = 8, nz = 40;
  const double g = 2e-4;
  FreeSurfaceParams p;
  p.tau = 0.52;
  p.gravity = {0.0, 0.0, -g};
  if (threaded) p.parallel = ParallelThresholds::always();
  FreeSurfaceSolver<double> s(Geometry(Grid(nx, ny, nz), {false, true, false}, {0, 1, 2, 2, 2, 3}), p);
  s.initialize([&](int x, int, int z, double& fill, double& rho, std::array<double, 3>& u) {
    fill = (x <= 24 && z <= 30) ? 1.0 : 0.0;
    rho = 1.0 + 3.0 * g * std::max(0.0, 30.0 - (z - 0.5));
    u = {0.0, 0.0, 0.0};
  });
  const double m0 = s.total_mass();
  State st;
  for (int n = 0; n < steps; ++n) {
    s.step();
    const auto inv = s.invariants();
    *worst_mass = std::max(*worst_mass, std::fabs(s.total_mass() - m0) / m0);
    *worst_touching = std::max(*worst_touching, inv.liquid_touching_gas);
    EXPECT_TRUE(inv.finite) << "step " << n;
    EXPECT_GE(inv.min_interface_fill, 0.0) << "step " << n;
    EXPECT_LE(inv.max_interface_fill, 1.0) << "step " << n;
    const auto& c = s.last_conversions();
    st.conversions += long(c.filled + c.emptied);
  }
  const std::size_t cells = s.grid().cells();
  for (int i = 0; i < d3q19::Q; ++i)
    for (std::size_t c = 0; c < cells; ++c) st.f.push_back(s.populations()[i][c]);
  for (std::size_t c = 0; c < cells; ++c) {
    st.mass.push_back(s.mass(c));
    st.fill.push_back(s.fill(c));
    st.flags.push_back(s.flag(c));
  }
  st.total_mass = s.total_mass();
  st.active = s.active_cells();
  omp_set_num_threads(saved);
  return st;
}

template <class V>
std::size_t first_difference(const V& a, const V& b) {
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::memcmp(&a[k], &b[k], sizeof(a[k])) != 0) return k;
  return a.size();
}

}  // namespace

TEST(ThreadedFreeSurface, DamBreakOnOneAndTwoThreadsKeepsInvariantsAndAgreesBitForBit) {
  if (omp_get_num_procs() < 2) GTEST_SKIP() << "needs 2 cores to run a team of 2";
  const int steps = 700;  // the front crosses the box (~step 500) and hits the far wall
  double worst_mass[3] = {0, 0, 0};
  std::size_t touching[3] = {0, 0, 0};
  const State serial = run(1, false, steps, &worst_mass[0], &touching[0]);
  const State one = run(1, true, steps, &worst_mass[1], &touching[1]);
  const State two = run(2, true, steps, &worst_mass[2], &touching[2]);
  std::printf("[threads] active cells %zu, conversions %ld; worst mass drift serial / 1 / 2 threads %.2e / %.2e / %.2e\n",
              two.active, two.conversions, worst_mass[0], worst_mass[1], worst_mass[2]);
  ASSERT_GT(two.conversions, 1000) << "the surface must move for the test to mean anything";
  for (int k = 0; k < 3; ++k) {
    // mass: every exchange is antisymmetric and conversions move mass, never make it (round-off of
    // ~1e5 cells' sums: 1e-12)
    EXPECT_LT(worst_mass[k], 1e-12) << "run " << k;
    EXPECT_EQ(touching[k], 0u) << "run " << k;
  }
  EXPECT_EQ(first_difference(serial.f, one.f), serial.f.size()) << "the serial and the threaded code differ on 1 thread";
  EXPECT_EQ(first_difference(one.flags, two.flags), one.flags.size()) << "cell types differ between 1 and 2 threads";
  EXPECT_EQ(first_difference(one.f, two.f), one.f.size()) << "populations differ between 1 and 2 threads";
  EXPECT_EQ(first_difference(one.mass, two.mass), one.mass.size()) << "masses differ between 1 and 2 threads";
  EXPECT_EQ(first_difference(one.fill, two.fill), one.fill.size()) << "fills differ between 1 and 2 threads";
  EXPECT_EQ(one.total_mass, two.total_mass);
}
