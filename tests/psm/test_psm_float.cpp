// Float populations with float slots (lbm/psm/solid_coverage.hpp, SolidCoverageOf<float>): the PSM
// pass of a float solver gives the double solver's flow and outputs to float precision. A moving
// sphere-shaped solid region in a periodic box, TRT with gravity (both register kernels: forced).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "lbm/fluid_solver.hpp"
#include "lbm/psm/solid_coverage.hpp"

namespace {

template <class T>
struct Box {
  lbm::FluidSolver<T> fluid;
  lbm::psm::SolidCoverageOf<T> cov;
  explicit Box(const lbm::FluidParams& fp)
      : fluid(lbm::Geometry(lbm::Grid(24, 20, 20), {true, true, true}, {0, 1, 2, 3, 4, 5}), fp) {
    // E from the distance to a sphere of radius 5 (a linear ramp over one cell), u_s = v + w x r
    const lbm::Grid& g = fluid.grid();
    std::uint32_t slot = 0;
    std::vector<double> E;
    std::vector<std::array<double, 3>> us;
    for (const auto& sp : fluid.fluid_spans()) {
      std::uint32_t run = 0;
      for (std::uint32_t k = 0; k <= sp.length; ++k) {
        double e = 0.0;
        std::array<double, 3> r{};
        if (k < sp.length) {
          const auto q = g.coords(sp.start + k);
          r = {q[0] - 12.3, q[1] - 10.1, q[2] - 9.8};
          e = std::clamp(5.5 - std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]), 0.0, 1.0);
        }
        if (e > 0.0) {
          ++run;
          E.push_back(e);
          us.push_back({0.02 - 0.003 * r[2], -0.01, 0.005 + 0.003 * r[0]});
        } else if (run > 0) {
          cov.covered.push_back({sp.start + k - run, run, slot});
          slot += run;
          run = 0;
        }
      }
    }
    cov.resize(slot);
    for (std::size_t s = 0; s < slot; ++s) {
      const auto& u = us[s];
      cov.E[s] = T(E[s]);
      for (int a = 0; a < 3; ++a) cov.EU[a][s] = T(E[s] * u[a]);
      const double uu[6] = {u[0] * u[0], u[1] * u[1], u[2] * u[2], u[0] * u[1], u[0] * u[2], u[1] * u[2]};
      for (int a = 0; a < 6; ++a) cov.EUU[a][s] = T(E[s] * uu[a]);
    }
    // the plain kernel's work list: the fluid spans (the covered cells run twice would be wrong, so
    // the uncovered list is the complement, as the coupler builds it)
    std::vector<std::uint8_t> covered(g.cells(), 0);
    for (const auto& sp : cov.covered)
      for (std::uint32_t k = 0; k < sp.length; ++k) covered[sp.start + k] = 1;
    for (const auto& sp : fluid.fluid_spans())
      for (std::uint32_t k = 0; k < sp.length;) {
        std::uint32_t e = k;
        while (e < sp.length && covered[sp.start + e] == covered[sp.start + k]) ++e;
        if (!covered[sp.start + k]) cov.uncovered.push_back({sp.start + k, e - k});
        k = e;
      }
    fluid.attach_coverage(&cov);
  }
};

}  // namespace

TEST(PsmFloat, FloatSlotsGiveTheDoubleFlowToFloatPrecision) {
  lbm::FluidParams fp;
  fp.model = lbm::CollisionModel::trt;
  fp.tau = 0.8;
  fp.gravity = {1e-5, 0, -2e-5};
  Box<double> d(fp);
  Box<float> f(fp);
  ASSERT_GT(d.cov.slots, 400u);
  ASSERT_EQ(d.cov.slots, f.cov.slots);
  for (int s = 0; s < 60; ++s) {
    d.fluid.step();
    f.fluid.step();
  }
  double umax = 0.0, du = 0.0;
  for (const auto& sp : d.fluid.fluid_spans())
    for (std::uint32_t k = 0; k < sp.length; ++k) {
      const auto a = d.fluid.velocity(sp.start + k), b = f.fluid.velocity(sp.start + k);
      for (int c = 0; c < 3; ++c) {
        umax = std::max(umax, std::abs(a[c]));
        du = std::max(du, std::abs(a[c] - b[c]));
      }
    }
  EXPECT_GT(umax, 5e-3);    // the solid drives a real flow
  std::printf("u max %.3e, float-double %.3e\n", umax, du);
  EXPECT_LT(du, 1e-5 * umax);  // float round-off over 60 steps (measured 3e-7 umax)
  // the outputs the coupler turns into forces: sum over slots of m - q u_s
  double Fd[3] = {0, 0, 0}, Ff[3] = {0, 0, 0}, us_ref = 0.0;
  for (std::size_t s = 0; s < d.cov.slots; ++s)
    for (int a = 0; a < 3; ++a) {
      const double usa = d.cov.EU[a][s] / d.cov.E[s];
      Fd[a] += d.cov.E[s] * (d.cov.m[a][s] - d.cov.q[s] * usa);
      Ff[a] += double(f.cov.E[s]) * (double(f.cov.m[a][s]) - double(f.cov.q[s]) * usa);
      us_ref = std::max(us_ref, std::abs(Fd[a]));
    }
  for (int a = 0; a < 3; ++a) {
    std::printf("force %d: double %.6e float %.6e\n", a, Fd[a], Ff[a]);
    EXPECT_NEAR(Ff[a], Fd[a], 1e-4 * us_ref) << "component " << a;  // measured 1e-6
  }
}
