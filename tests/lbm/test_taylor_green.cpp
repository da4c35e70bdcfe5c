// Taylor-Green vortex decay in a periodic box (2D, one cell thick):
//   u = -U cos(kx) sin(ky), v = U sin(kx) cos(ky), kinetic energy E(t) = E0 exp(-4 nu k^2 t).
// The measured decay rate must give the set viscosity within 1%.
#include <gtest/gtest.h>

#include <cmath>

#include "lbm/fluid_solver.hpp"

using namespace lbm;

namespace {

template <class T>
double kinetic_energy(const FluidSolver<T>& s) {
  const Grid& g = s.grid();
  double e = 0;
  for (int y = 1; y <= g.ny; ++y)
    for (int x = 1; x <= g.nx; ++x) {
      const auto u = s.velocity(g.index(x, y, 1));
      e += 0.5 * (u[0] * u[0] + u[1] * u[1]);
    }
  return e;
}

template <class T>
double measured_viscosity(CollisionModel model, double tau, int N) {
  FluidParams p;
  p.model = model;
  p.tau = tau;
  FluidSolver<T> s(Geometry(Grid(N, N, 1), {true, true, true}, {}), p);
  const double k = 2.0 * M_PI / N, U = 0.01;
  s.initialize([&](int x, int y, int, double& rho, std::array<double, 3>& u) {
    const double X = x - 0.5, Y = y - 0.5;
    u = {-U * std::cos(k * X) * std::sin(k * Y), U * std::sin(k * X) * std::cos(k * Y), 0.0};
    rho = 1.0 - 3.0 * U * U / 4.0 * (std::cos(2 * k * X) + std::cos(2 * k * Y));  // p = cs^2 rho
  });
  const double nu = (tau - 0.5) / 3.0;
  const long t0 = long(0.1 / (4 * nu * k * k)), t1 = t0 + long(1.0 / (4 * nu * k * k));
  for (long n = 0; n < t0; ++n) s.step();
  const double e0 = kinetic_energy(s);
  for (long n = t0; n < t1; ++n) s.step();
  const double e1 = kinetic_energy(s);
  return std::log(e0 / e1) / (4.0 * k * k * double(t1 - t0));
}

}  // namespace

TEST(TaylorGreen, DecayRateGivesViscosityWithinOnePercent) {
  for (CollisionModel m : {CollisionModel::bgk, CollisionModel::trt})
    for (double tau : {0.6, 0.9}) {
      const double nu = (tau - 0.5) / 3.0;
      EXPECT_NEAR(measured_viscosity<double>(m, tau, 64) / nu, 1.0, 0.01) << "tau " << tau;
      EXPECT_NEAR(measured_viscosity<float>(m, tau, 64) / nu, 1.0, 0.01) << "float, tau " << tau;
    }
}
