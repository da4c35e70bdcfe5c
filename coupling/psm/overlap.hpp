#pragma once
// Volume fraction of a cubic lattice cell covered by a sphere (DESIGN 7.1), in lattice units
// (cell side 1). Cells wholly inside get 1 and wholly outside 0 without sampling; a boundary cell
// is split into n^3 sub-cells, each contributing the linearised fraction
//   clamp(1/2 + (r - d)/h, 0, 1),   d = distance of the sub-cell centre to the sphere centre, h = 1/n
// (evaluated as (r^2 - d^2)/(2 r h), no square root),
// i.e. the fraction of a sub-cell cut by a plane at the local distance (exact for a face-aligned
// plane through the sub-cell). For n = 5 the total volume of a sphere of diameter 8 (12) cells is
// within 6e-4 (3e-4) of 4/3 pi r^3 over random centres (tests/psm, overlap test) -- about as the
// plain 0/1 sub-sampling of the same sub-cells, but each cell's fraction varies continuously with
// the particle position (no jumps of 1/n^3 in the force as a particle moves).
#include <algorithm>
#include <cmath>

namespace coupling::psm {

namespace detail {
// The sampled sum over the n^3 sub-cells for a run-time n.
inline double sampled_fraction(double dx, double dy, double dz, double r, int n) {
  auto sq = [](double v) { return v * v; };
  const double h = 1.0 / n;
  double px2[16], py2[16], pz2[16];
  for (int a = 0; a < n; ++a) {
    const double o = -0.5 + (a + 0.5) * h;
    px2[a] = sq(dx + o); py2[a] = sq(dy + o); pz2[a] = sq(dz + o);
  }
  // (r - d)/h ~ (r^2 - d^2)/(2 r h): no square root per sample (same order of accuracy)
  const double k2 = 1.0 / (2.0 * r * h), r2 = r * r;
  double sum = 0.0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const double base = r2 - px2[a] - py2[b];
      for (int k = 0; k < n; ++k) sum += std::clamp(0.5 + (base - pz2[k]) * k2, 0.0, 1.0);
    }
  return sum / double(n * n * n);
}

// Sub-cell centre offsets for a compile-time n, flat and padded to a multiple of 8 lanes (padding
// weighs 0), so that the sum over the n^3 samples runs a SIMD register of sub-cells at a time.
template <int N>
struct SubcellOffsets {
  static constexpr int count = N * N * N, padded = (count + 7) / 8 * 8;
  double x[padded], y[padded], z[padded], weight[padded];
  constexpr SubcellOffsets() : x(), y(), z(), weight() {
    for (int l = 0; l < padded; ++l) {
      const int a = l / (N * N) % N, b = l / N % N, k = l % N;
      x[l] = -0.5 + (a + 0.5) / N;
      y[l] = -0.5 + (b + 0.5) / N;
      z[l] = -0.5 + (k + 0.5) / N;
      weight[l] = l < count ? 1.0 : 0.0;
    }
  }
};

// The same sum for a compile-time n (3 to 5; the scenes use 3 and 5): 4-8x faster than the nested
// loops (n = 2 is not: one register), equal to them to round-off (1e-15; another summation order).
template <int N>
double sampled_fraction(double dx, double dy, double dz, double r) {
  static constexpr SubcellOffsets<N> o{};
  const double k2 = double(N) / (2.0 * r), c0 = 0.5 + r * r * k2;  // clamp(1/2 + (r^2 - d^2) k2, 0, 1)
  double sum = 0.0;
#pragma omp simd reduction(+ : sum)
  for (int l = 0; l < SubcellOffsets<N>::padded; ++l) {
    const double x = dx + o.x[l], y = dy + o.y[l], z = dz + o.z[l];
    sum += o.weight[l] * std::min(std::max(c0 - (x * x + y * y + z * z) * k2, 0.0), 1.0);  // clamp, as vmax/vmin
  }
  return sum / double(SubcellOffsets<N>::count);
}
}  // namespace detail

// (dx, dy, dz): cell centre minus sphere centre; r: sphere radius (both in cells); n in [1, 16].
inline double sphere_cell_fraction(double dx, double dy, double dz, double r, int n) {
  const double ax = std::abs(dx), ay = std::abs(dy), az = std::abs(dz);
  auto sq = [](double v) { return v * v; };
  const double near2 = sq(std::max(0.0, ax - 0.5)) + sq(std::max(0.0, ay - 0.5)) + sq(std::max(0.0, az - 0.5));
  const double far2 = sq(ax + 0.5) + sq(ay + 0.5) + sq(az + 0.5);
  const double h = 1.0 / n;
  // linearised sub-cells reach ~h sqrt(3)/2 beyond the surface
  const double rin = r - 0.5 * h * std::sqrt(3.0), rout = r + 0.5 * h * std::sqrt(3.0);
  if (far2 <= rin * rin) return 1.0;
  if (near2 >= rout * rout) return 0.0;
  switch (n) {
    case 3: return detail::sampled_fraction<3>(dx, dy, dz, r);
    case 4: return detail::sampled_fraction<4>(dx, dy, dz, r);
    case 5: return detail::sampled_fraction<5>(dx, dy, dz, r);
    default: return detail::sampled_fraction(dx, dy, dz, r, n);
  }
}

}  // namespace coupling::psm
