// bench_lbm: MLUPS of the plain stream-collide kernel (BGK, TRT; double, float; 1 and 2 threads)
// on a periodic box, against the ceiling of its own access pattern measured in the same run:
// a copy of 19 arrays into 19 others of the same size with streaming stores. Prints, asserts nothing.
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

#include "lbm/fluid_solver.hpp"
#include "lbm/populations.hpp"
#include "lbm/streaming_store.hpp"

using namespace lbm;
using clk = std::chrono::steady_clock;

namespace {

std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return f ? a + " " + b + " " + c : std::string("unknown");
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Ceiling: each "update" reads 19 values and writes 19 (no read-for-ownership with streaming stores).
template <class T>
double copy_ceiling_mlups(std::size_t n, int steps, int repeats) {
  Populations<T> a(n, 0), b(n, 2048 + 96);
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
  std::printf("%-8s %-6s %-8s %8s %12s %14s %10s\n", "kernel", "prec", "threads", "stores", "MLUPS", "ceiling MLUPS",
              "fraction");
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    for (bool nt : {true, false}) {
      if ((nt && std::strcmp(stores, "normal") == 0) || (!nt && std::strcmp(stores, "stream") == 0)) continue;
      for (CollisionModel m : {CollisionModel::bgk, CollisionModel::trt}) {
        const char* name = m == CollisionModel::bgk ? "BGK" : "TRT";
        // each ceiling is measured next to its kernel, so that both see the same machine load
        const double ceil_d = copy_ceiling_mlups<double>(cells, steps, repeats);
        const double md = kernel_mlups<double>(N, m, steps, repeats, nt);
        const double ceil_f = copy_ceiling_mlups<float>(cells, steps, repeats);
        const double mf = kernel_mlups<float>(N, m, steps, repeats, nt);
        std::printf("%-8s %-6s %-8d %8s %12.1f %14.1f %9.0f%%  (%.1f GB/s)\n", name, "double", threads, nt ? "stream" : "normal",
                    md, ceil_d, 100 * md / ceil_d, md * 1e6 * 304 / 1e9);
        std::printf("%-8s %-6s %-8d %8s %12.1f %14.1f %9.0f%%  (%.1f GB/s)\n", name, "float", threads, nt ? "stream" : "normal",
                    mf, ceil_f, 100 * mf / ceil_f, mf * 1e6 * 152 / 1e9);
      }
    }
  }
  std::printf("load average after: %s\n", load_average().c_str());
  return 0;
}
