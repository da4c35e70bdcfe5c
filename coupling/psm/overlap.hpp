#pragma once
// Volume fraction of a cubic lattice cell covered by a sphere (DESIGN 7.1), in lattice units
// (cell side 1). Cells wholly inside get 1 and wholly outside 0 without sampling; a boundary cell
// is split into n^3 sub-cells, each contributing the linearised fraction
//   clamp(1/2 + (r - d)/h, 0, 1),   d = distance of the sub-cell centre to the sphere centre, h = 1/n,
// i.e. the fraction of a sub-cell cut by a plane at the local distance (exact for a face-aligned
// plane through the sub-cell; second order in h otherwise). For n = 5 the total volume of a sphere
// of diameter 8 cells is within ~1e-4 of 4/3 pi r^3 over random centres (tests/psm, overlap test),
// against ~1e-2 for the plain 0/1 sub-sampling.
#include <algorithm>
#include <cmath>

namespace coupling::psm {

// (dx, dy, dz): cell centre minus sphere centre; r: sphere radius (both in cells).
inline double sphere_cell_fraction(double dx, double dy, double dz, double r, int n) {
  const double ax = std::abs(dx), ay = std::abs(dy), az = std::abs(dz);
  auto sq = [](double v) { return v * v; };
  const double near2 = sq(std::max(0.0, ax - 0.5)) + sq(std::max(0.0, ay - 0.5)) + sq(std::max(0.0, az - 0.5));
  const double far2 = sq(ax + 0.5) + sq(ay + 0.5) + sq(az + 0.5);
  const double h = 1.0 / n;
  // linearised sub-cells reach 1/2 h beyond the surface
  const double rin = r - 0.5 * h * std::sqrt(3.0), rout = r + 0.5 * h * std::sqrt(3.0);
  if (far2 <= rin * rin) return 1.0;
  if (near2 >= rout * rout) return 0.0;
  double sum = 0.0;
  for (int a = 0; a < n; ++a) {
    const double px = dx - 0.5 + (a + 0.5) * h;
    for (int b = 0; b < n; ++b) {
      const double py = dy - 0.5 + (b + 0.5) * h;
      const double pxy = px * px + py * py;
      for (int k = 0; k < n; ++k) {
        const double pz = dz - 0.5 + (k + 0.5) * h;
        const double d = std::sqrt(pxy + pz * pz);
        sum += std::clamp(0.5 + (r - d) / h, 0.0, 1.0);
      }
    }
  }
  return sum / double(n * n * n);
}

}  // namespace coupling::psm
