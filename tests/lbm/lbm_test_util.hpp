#pragma once
// Small scene builders shared by the lbm tests.
#include <cmath>
#include <vector>

#include "lbm/fluid_solver.hpp"

namespace lbm::test {

// Periodic in x and y, walls at z (bed id 0, lid id 1): walls sit half-way, at z = 0.5 and z = nz + 0.5.
inline Geometry channel(int nx, int ny, int nz) {
  return Geometry(Grid(nx, ny, nz), {true, true, false}, {0, 0, 0, 0, 0, 1});
}

// Velocity profile u_x(z) along the centre column.
template <class T>
std::vector<double> profile_x(const FluidSolver<T>& s) {
  std::vector<double> u(s.grid().nz);
  for (int z = 1; z <= s.grid().nz; ++z) u[z - 1] = s.velocity(s.grid().index(1, 1, z))[0];
  return u;
}

// Runs until the profile stops changing (max change over `chunk` steps below tol) or max_steps.
template <class T>
long run_to_steady(FluidSolver<T>& s, double tol, long max_steps, long chunk = 200) {
  auto prev = profile_x(s);
  long n = 0;
  while (n < max_steps) {
    for (long k = 0; k < chunk; ++k) s.step();
    n += chunk;
    auto cur = profile_x(s);
    double d = 0;
    for (std::size_t i = 0; i < cur.size(); ++i) d = std::fmax(d, std::fabs(cur[i] - prev[i]));
    prev = cur;
    if (d < tol) break;
  }
  return n;
}

}  // namespace lbm::test
