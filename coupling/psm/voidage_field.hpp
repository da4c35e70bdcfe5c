#pragma once
// The voidage about a sphere for the drag closure (drag_closure.hpp): solid and liquid volumes
// summed over blocks of 2 x 2 x 2 cells, with a summed-area table over the blocks so that the
// sums over any box of blocks cost 8 reads (Crow 1984's summed-area tables, in 3D). The box about
// a sphere is a few diameters wide (an isolated sphere must see a voidage near 1, a sphere in a bed
// the bed's), which summed cell by cell would cost thousands of reads per sphere per step.
// Only liquid cells count as volume (free surface: liquid and interface cells), so a sphere in a
// sheet a few cells deep is not given the gas above it as voidage.
// The sums and the table are kept only over the blocks [0, limit] per axis (set_limit: the highest
// block any query reaches, e.g. the spheres' boxes): a table entry sums the blocks below it, so the
// entries within the limit, and every box sum, are the bits of the whole-grid table; the blocks
// above it (the gas over a deposit, the channel beyond the front) cost nothing.
#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "coupling/psm/trilinear.hpp"
#include "lbm/grid.hpp"
#include "lbm/span.hpp"

namespace coupling::psm {

class BlockSums {
 public:
  static constexpr int kBlock = 2;  // cells per block edge
  void resize(const lbm::Grid& g) {
    n_[0] = (g.nx + kBlock - 1) / kBlock;
    n_[1] = (g.ny + kBlock - 1) / kBlock;
    n_[2] = (g.nz + kBlock - 1) / kBlock;
    v_.assign(std::size_t(n_[0]) * n_[1] * n_[2], 0.0);
    sat_.assign(std::size_t(n_[0] + 1) * (n_[1] + 1) * (n_[2] + 1), 0.0);
    for (int a = 0; a < 3; ++a) lim_[a] = n_[a] - 1;
  }
  // the highest block per axis that this step's sums and queries reach (clipped to the grid)
  void set_limit(const int hi[3]) {
    for (int a = 0; a < 3; ++a) lim_[a] = std::clamp(hi[a], 0, n_[a] - 1);
  }
  bool empty() const { return v_.empty(); }
  void clear(bool parallel) {
    const std::size_t lx = std::size_t(lim_[0]) + 1;
#pragma omp parallel for schedule(static) if (parallel)
    for (int k = 0; k <= lim_[2]; ++k)
      for (int j = 0; j <= lim_[1]; ++j) std::fill_n(v_.data() + (std::size_t(k) * n_[1] + std::size_t(j)) * n_[0], lx, 0.0);
  }
  // block of interior cell (x, y, z), 1-based
  std::size_t block_of(int x, int y, int z) const {
    return (std::size_t((z - 1) / kBlock) * n_[1] + std::size_t((y - 1) / kBlock)) * n_[0] + std::size_t((x - 1) / kBlock);
  }
  void add(std::size_t block, double v) { v_[block] += v; }
  // Adds v to the 8 blocks about block coordinate b + f (f in [0, 1) per axis: trilinear weights),
  // renormalised over those inside the grid.
  void deposit(const int b[3], const double f[3], double v) {
    double w[8], sum = 0.0;
    for (int k = 0; k < 8; ++k) {
      const int q[3] = {b[0] + (k & 1), b[1] + ((k >> 1) & 1), b[2] + ((k >> 2) & 1)};
      w[k] = trilinear_weight(k, f);
      for (int a = 0; a < 3; ++a)
        if (q[a] < 0 || q[a] >= n_[a]) w[k] = 0.0;
      sum += w[k];
    }
    if (!(sum > 0.0)) return;
    for (int k = 0; k < 8; ++k)
      if (w[k] > 0.0 && b[0] + (k & 1) <= lim_[0] && b[1] + ((k >> 1) & 1) <= lim_[1] && b[2] + ((k >> 2) & 1) <= lim_[2])
        v_[(std::size_t(b[2] + ((k >> 2) & 1)) * n_[1] + std::size_t(b[1] + ((k >> 1) & 1))) * n_[0] +
           std::size_t(b[0] + (k & 1))] += v * w[k] / sum;
  }
  // Counts, per block, the cells of the spans (memory order: sorted by z) whose flags & mask is set
  // (every cell without flags). Threaded by rows of blocks along z, each thread a contiguous run of
  // spans cut at a block row; 8 flags are tested at a time, so gas rows cost little.
  void add_flags(const std::vector<lbm::Span>& spans, const lbm::Grid& g, const std::uint8_t* flags, std::uint8_t mask,
                 bool parallel) {
    const std::size_t ns = spans.size();
    auto row = [&](std::size_t q) { return (g.coords(spans[q].start)[2] - 1) / kBlock; };
    auto align = [&](std::size_t q) {  // the first span at or after q that starts a block row
      if (q == 0 || q >= ns) return std::min(q, ns);
      const int r = row(q - 1);
      while (q < ns && row(q) == r) ++q;
      return q;
    };
    const std::uint64_t m8 = 0x0101010101010101ull * mask;
#pragma omp parallel if (parallel)
    {
      const int t = omp_get_thread_num(), nt = omp_get_num_threads();
      const std::size_t a = align(ns * std::size_t(t) / std::size_t(nt)), b = align(ns * std::size_t(t + 1) / std::size_t(nt));
      const int xmax = (lim_[0] + 1) * kBlock;  // the last cell (1-based) of the limit's blocks
      for (std::size_t q = a; q < b; ++q) {
        const auto c = g.coords(spans[q].start);
        if ((c[2] - 1) / kBlock > lim_[2] || (c[1] - 1) / kBlock > lim_[1] || c[0] > xmax) continue;
        double* line = v_.data() + (std::size_t((c[2] - 1) / kBlock) * n_[1] + std::size_t((c[1] - 1) / kBlock)) * n_[0];
        const std::uint32_t len = std::min<std::uint32_t>(spans[q].length, std::uint32_t(xmax - c[0] + 1));
        if (!flags) {
          for (std::uint32_t k = 0; k < len; ++k) line[(c[0] + int(k) - 1) / kBlock] += 1.0;
          continue;
        }
        const std::uint8_t* fl = flags + spans[q].start;
        std::uint32_t k = 0;
        while (k < len) {
          if (k + 8 <= len) {
            std::uint64_t w;
            std::memcpy(&w, fl + k, 8);
            if ((w & m8) == 0) { k += 8; continue; }
          }
          const std::uint32_t e = std::min(len, k + 8);
          for (; k < e; ++k)
            if (fl[k] & mask) line[(c[0] + int(k) - 1) / kBlock] += 1.0;
        }
      }
    }
  }
  // the table: sat(i, j, k) = sum of the blocks below (i, j, k) on every axis, as three prefix passes
  // (x, y, z), each threaded over its lines
  void integrate(bool parallel) {
    // strides of the whole table; extents of the limit (entries 0 .. lim + 1 per axis)
    const std::size_t X = std::size_t(n_[0]) + 1, Y = std::size_t(n_[1]) + 1;
    const std::size_t LX = std::size_t(lim_[0]) + 2, LY = std::size_t(lim_[1]) + 2, LZ = std::size_t(lim_[2]) + 2;
#pragma omp parallel for schedule(static) if (parallel)
    for (std::size_t k = 0; k < LZ; ++k)
      for (std::size_t j = 0; j < LY; ++j) {
        double* line = sat_.data() + (k * Y + j) * X;
        line[0] = 0.0;
        double run = 0.0;
        for (std::size_t i = 1; i < LX; ++i) {
          if (j > 0 && k > 0) run += v_[((k - 1) * n_[1] + (j - 1)) * n_[0] + (i - 1)];
          line[i] = run;
        }
      }
#pragma omp parallel for schedule(static) if (parallel)
    for (std::size_t k = 0; k < LZ; ++k)
      for (std::size_t j = 1; j < LY; ++j)
        for (std::size_t i = 0; i < LX; ++i) sat_[(k * Y + j) * X + i] += sat_[(k * Y + j - 1) * X + i];
#pragma omp parallel for schedule(static) if (parallel)
    for (std::size_t j = 0; j < LY; ++j)
      for (std::size_t k = 1; k < LZ; ++k)
        for (std::size_t i = 0; i < LX; ++i) sat_[(k * Y + j) * X + i] += sat_[((k - 1) * Y + j) * X + i];
  }
  // sum over blocks [lo, hi] (inclusive, clipped to the grid; hi within the limit) by their block coordinates
  double box(const int lo[3], const int hi[3]) const {
    int a[3], b[3];
    for (int d = 0; d < 3; ++d) {
      a[d] = std::max(lo[d], 0);
      b[d] = std::min(hi[d], lim_[d]) + 1;
      if (b[d] <= a[d]) return 0.0;
    }
    const std::size_t X = std::size_t(n_[0]) + 1, Y = std::size_t(n_[1]) + 1;
    auto at = [&](int i, int j, int k) { return sat_[(std::size_t(k) * Y + std::size_t(j)) * X + std::size_t(i)]; };
    return at(b[0], b[1], b[2]) - at(a[0], b[1], b[2]) - at(b[0], a[1], b[2]) - at(b[0], b[1], a[2]) +
           at(a[0], a[1], b[2]) + at(a[0], b[1], a[2]) + at(b[0], a[1], a[2]) - at(a[0], a[1], a[2]);
  }

 private:
  int n_[3] = {0, 0, 0}, lim_[3] = {-1, -1, -1};
  std::vector<double> v_, sat_;
};

}  // namespace coupling::psm
