// bench_lbm: MLUPS of the plain stream-collide kernel (BGK, TRT; double, float; 1 and 2 threads)
// on a periodic box, against the ceiling of its own access pattern measured in the same run:
// a copy of 19 arrays into 19 others of the same size with streaming stores, the 19 advancing
// together row by row as in the kernel (and, for reference, one array after the other). Prints,
// asserts nothing.
//   bench_lbm [N=128] [steps=30] [repeats=3] [stores=both|stream|normal]
// The load average is printed before and after: on a shared machine compare fractions of one run.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "apps/bench_lbm/load_average.hpp"
#include "lbm/fluid_solver.hpp"
#include "lbm/populations.hpp"
#include "lbm/simd.hpp"
#include "lbm/streaming_store.hpp"

using namespace lbm;
using clk = std::chrono::steady_clock;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Ceilings: each "update" reads 19 values and writes 19 (no read-for-ownership with streaming stores).
// The buffers are allocated like the solver's (Populations: staggered arrays, huge pages).
// Sequential: one array after the other over the whole box (2 streams at a time, STREAM-like): a
// reference only, it is not the kernel's access pattern.
template <class T>
double sequential_copy_mlups(std::size_t n, int steps, int repeats) {
  Populations<T> a(n, 0), b(n, 2048 + 128);
  for (int i = 0; i < d3q19::Q; ++i) std::fill(a[i], a[i] + n, T(i));
  std::vector<double> r;
  for (int rep = 0; rep < repeats; ++rep) {
    const auto t0 = clk::now();
    for (int s = 0; s < steps; ++s) {
#pragma omp parallel
      {
        const int nt = omp_get_num_threads(), t = omp_get_thread_num();
        const std::size_t chunk = (n + nt - 1) / nt, lo = std::min(n, t * chunk), hi = std::min(n, lo + chunk);
        for (int i = 0; i < d3q19::Q; ++i) stream_store(b[i] + lo, a[i] + lo, hi - lo);
        stream_fence();
      }
      a.swap(b);
    }
    r.push_back(double(n) * steps / std::chrono::duration<double>(clk::now() - t0).count() / 1e6);
  }
  return median(r);
}

// The kernel's own pattern: the same x-rows of interior cells, all 19 arrays advancing together
// (38 streams per thread), each read at the kernel's pull offset -c_i, register loads and aligned
// streaming register stores; with the kernel's software prefetch (rows 2 ahead) or without.
// The ceiling is the faster of the two, measured in alternation.
template <class T>
double interleaved_copy_mlups(int N, int steps, int repeats) {
  using V = simd::Vec<T>;
  constexpr std::size_t W = std::size_t(V::width);
  const Grid g(N, N, N);
  Populations<T> a(g.cells(), 0), b(g.cells(), 2048 + 128);
  for (int i = 0; i < d3q19::Q; ++i) std::fill(a[i], a[i] + g.cells(), T(i));
  std::vector<std::size_t> rows;
  for (int z = 1; z <= N; ++z)
    for (int y = 1; y <= N; ++y) rows.push_back(g.index(1, y, z));
  std::ptrdiff_t pull[d3q19::Q];
  for (int i = 0; i < d3q19::Q; ++i) pull[i] = -g.offset(d3q19::c[i][0], d3q19::c[i][1], d3q19::c[i][2]);
  const std::size_t n = std::size_t(N) / W * W;  // whole registers (the kernel's scalar tail aside)
  auto sweep = [&](bool prefetch) {
#pragma omp parallel for schedule(static)
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const std::size_t base = rows[r], ahead = rows[std::min(r + 2, rows.size() - 1)];
      for (std::size_t k = 0; k < n; k += W)
        for (int i = 0; i < d3q19::Q; ++i) {
          if (prefetch) __builtin_prefetch(a[i] + std::ptrdiff_t(ahead + k) + pull[i], 0, 3);
          V::load(a[i] + std::ptrdiff_t(base + k) + pull[i]).stream(b[i] + base + k);
        }
    }
    stream_fence();
    a.swap(b);
  };
  std::vector<double> r[2];
  for (int rep = 0; rep < repeats; ++rep)
    for (int pf = 0; pf < 2; ++pf) {
      sweep(pf);  // warm-up
      const auto t0 = clk::now();
      for (int s = 0; s < steps; ++s) sweep(pf);
      r[pf].push_back(double(rows.size() * n) * steps / std::chrono::duration<double>(clk::now() - t0).count() / 1e6);
    }
  return std::max(median(r[0]), median(r[1]));
}

template <class T>
double kernel_mlups(int N, CollisionModel m, int steps, int repeats, bool nt) {
  FluidParams p;
  p.model = m;
  p.tau = 0.8;
  p.streaming_stores = nt;
  FluidSolver<T> s(Geometry(Grid(N, N, N), {true, true, true}, {}), p);
  s.initialize([&](int x, int y, int z, double& rho, std::array<double, 3>& u) {
    rho = 1.0 + 1e-3 * ((x + y + z) % 7);
    u = {0.01 * ((x * 3 + y) % 5) / 5.0, 0.005, -0.002};
  });
  for (int k = 0; k < 3; ++k) s.step();  // warm-up
  std::vector<double> r;
  for (int rep = 0; rep < repeats; ++rep) {
    const auto t0 = clk::now();
    for (int k = 0; k < steps; ++k) s.step();
    r.push_back(double(s.fluid_cells()) * steps / std::chrono::duration<double>(clk::now() - t0).count() / 1e6);
  }
  return median(r);
}

}  // namespace

int main(int argc, char** argv) {
  const int N = argc > 1 ? std::atoi(argv[1]) : 128;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 30;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 3;
  const char* stores = argc > 4 ? argv[4] : "both";
  if (N < 1 || steps < 1 || repeats < 1 ||
      (std::strcmp(stores, "both") != 0 && std::strcmp(stores, "stream") != 0 && std::strcmp(stores, "normal") != 0)) {
    std::fprintf(stderr, "usage: bench_lbm [N=128] [steps=30] [repeats=3] [stores=both|stream|normal]\n");
    return 2;
  }
  const std::size_t cells = Grid(N, N, N).cells();
  std::printf("bench_lbm: periodic %d^3 box, pull stream-collide, %d steps x %d repeats (median), %d threads max\n", N, steps,
              repeats, omp_get_max_threads());
  std::printf("bytes per cell update: 19 loads + 19 streaming stores = %zu B (double), %zu B (float)\n",
              2 * 19 * sizeof(double), 2 * 19 * sizeof(float));
  std::printf("load average (1, 5, 15 min): %s\n", load_average().c_str());
  std::printf("ceiling: the kernel's pattern (19 rows in step, pull offsets, streaming stores); seq: the arrays one after\n"
              "the other (STREAM-like copy, a reference only)\n");
  std::printf("%-6s %-6s %-7s %-6s %8s %9s %8s %9s %8s %8s\n", "kernel", "prec", "threads", "stores", "MLUPS", "ceiling",
              "fraction", "seq copy", "fraction", "GB/s");
  auto row = [](const char* name, const char* prec, int threads, bool nt, double m, double ceil, double seq, int bytes) {
    std::printf("%-6s %-6s %-7d %-6s %8.1f %9.1f %7.0f%% %9.1f %7.0f%% %8.1f\n", name, prec, threads, nt ? "stream" : "normal",
                m, ceil, 100 * m / ceil, seq, 100 * m / seq, m * 1e6 * bytes / 1e9);
  };
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    for (bool nt : {true, false}) {
      if ((nt && std::strcmp(stores, "normal") == 0) || (!nt && std::strcmp(stores, "stream") == 0)) continue;
      for (CollisionModel m : {CollisionModel::bgk, CollisionModel::trt}) {
        const char* name = m == CollisionModel::bgk ? "BGK" : "TRT";
        // each ceiling is measured next to its kernel, so that both see the same machine load
        const double seq_d = sequential_copy_mlups<double>(cells, steps, repeats);
        const double ceil_d = interleaved_copy_mlups<double>(N, steps, repeats);
        const double md = kernel_mlups<double>(N, m, steps, repeats, nt);
        row(name, "double", threads, nt, md, ceil_d, seq_d, 304);
        const double seq_f = sequential_copy_mlups<float>(cells, steps, repeats);
        const double ceil_f = interleaved_copy_mlups<float>(N, steps, repeats);
        const double mf = kernel_mlups<float>(N, m, steps, repeats, nt);
        row(name, "float", threads, nt, mf, ceil_f, seq_f, 152);
      }
    }
  }
  std::printf("load average after: %s\n", load_average().c_str());
  return 0;
}
