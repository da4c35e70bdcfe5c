// bench_rheology: MLUPS of each relaxation provider (lbm/rheology/) relative to the Newtonian
// constant-tau kernel on the same periodic box (TRT, Guo forcing on), in double and float.
// The box holds a decaying shear wave so that strain rates are non-zero and a Bingham/HB fluid is
// partly yielded. Prints a table, asserts nothing.   bench_rheology [N=64] [steps=20] [repeats=3]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "lbm/fluid_solver.hpp"

using namespace lbm;
using clk = std::chrono::steady_clock;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Case {
  std::string name;
  RheologyParams r;
};

template <class T>
double mlups(int N, const RheologyParams& r, int steps, int repeats, RheologyStats* st) {
  FluidParams p;
  p.tau = 0.5 + 3 * 0.05;
  p.gravity = {1e-6, 0.0, 0.0};
  p.rheology = r;
  FluidSolver<T> s(Geometry(Grid(N, N, N), {true, true, true}, {}), p);
  s.initialize([&](int, int, int z, double& rho, std::array<double, 3>& u) {
    rho = 1.0;
    u = {0.05 * std::sin(2 * M_PI * z / N), 0.0, 0.0};
  });
  for (int k = 0; k < 3; ++k) s.step();
  std::vector<double> t;
  for (int rep = 0; rep < repeats; ++rep) {
    const auto t0 = clk::now();
    for (int k = 0; k < steps; ++k) s.step();
    t.push_back(double(s.fluid_cells()) * steps / std::chrono::duration<double>(clk::now() - t0).count() / 1e6);
  }
  *st = s.rheology_stats();
  return median(t);
}

}  // namespace

int main(int argc, char** argv) {
  const int N = argc > 1 ? std::atoi(argv[1]) : 64;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 20;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 3;
  const double mu = 0.05, gd = 0.05 * 2 * M_PI / N;  // peak strain rate of the wave
  std::vector<Case> cases;
  auto add = [&](std::string name, auto f) {
    RheologyParams r;
    f(r);
    cases.push_back({std::move(name), r});
  };
  add("newtonian (constant tau)", [](RheologyParams&) {});
  add("newtonian + smagorinsky", [](RheologyParams& r) { r.smagorinsky = true; r.smagorinsky_constant = 0.17; });
  add("newtonian x cells", [](RheologyParams& r) { r.per_cell_fields = true; });
  auto bingham = [&](RheologyParams& r) {
    r.model = RheologyModel::bingham;
    r.plastic_viscosity = mu;
    r.yield_stress = 0.5 * mu * gd;
    r.viscosity_cap = 100 * mu;
  };
  auto hb = [&](RheologyParams& r) {
    r.model = RheologyModel::herschel_bulkley;
    r.consistency = mu * std::pow(gd, 0.4);
    r.flow_index = 0.6;
    r.yield_stress = 0.5 * mu * gd;
    r.viscosity_cap = 100 * mu;
  };
  add("bingham (closed form)", bingham);
  add("bingham + smagorinsky", [&](RheologyParams& r) { bingham(r); r.smagorinsky = true; });
  add("power law n=0.6", [&](RheologyParams& r) { hb(r); r.model = RheologyModel::power_law; r.yield_stress = 0; });
  add("herschel-bulkley n=0.6", hb);
  add("herschel-bulkley + smagorinsky", [&](RheologyParams& r) { hb(r); r.smagorinsky = true; });
  add("HB papanastasiou", [&](RheologyParams& r) {
    hb(r);
    r.regularisation = Regularisation::papanastasiou;
    r.papanastasiou_m = 100.0 / gd;
  });
  add("HB x cells + smagorinsky", [&](RheologyParams& r) { hb(r); r.per_cell_fields = true; r.smagorinsky = true; });

  std::printf("bench_rheology: periodic %d^3 box, TRT + Guo, %d steps x %d repeats (median), %d threads\n", N, steps, repeats,
              omp_get_max_threads());
  std::printf("%-32s %10s %8s %10s %8s %12s\n", "provider", "MLUPS(d)", "rel(d)", "MLUPS(f)", "rel(f)", "capped(d)");
  double base_d = 0, base_f = 0;
  for (const auto& c : cases) {
    RheologyStats sd, sf;
    const double md = mlups<double>(N, c.r, steps, repeats, &sd);
    const double mf = mlups<float>(N, c.r, steps, repeats, &sf);
    if (base_d == 0) { base_d = md; base_f = mf; }
    std::printf("%-32s %10.1f %8.2f %10.1f %8.2f %11.0f%%\n", c.name.c_str(), md, md / base_d, mf, mf / base_f,
                sd.cells ? 100.0 * sd.capped / sd.cells : 0.0);
  }
  return 0;
}
