// bench_psm: cost of the partially saturated collision per covered cell relative to the plain
// fluid core, and the time breakdown of a coupled step (issue 6). Thin: no physics here.
//   bench_psm [n=64] [steps=40] [particles=200] [d_cells=8] [only=all|trt|bgk|float|coupled] [shared=0.1]
// `shared`: the share of covered cells with two contributions (their EUU is read; the others form it).
// Each case is best run in its own process (`only`): the first solver a process allocates runs up to
// ~25% faster than the later ones (measured: BGK 1.66x when first, 2.15x when third; the plain
// core and the PSM pass of one case share a solver, so their ratio is fair either way only up to
// that).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "apps/bench_lbm/load_average.hpp"
#include "coupling/coupled_step.hpp"

namespace {

void print_load(const char* when) { std::printf("load average %s: %s\n", when, load_average().c_str()); }
using clk = std::chrono::steady_clock;
double secs(clk::time_point a) { return std::chrono::duration<double>(clk::now() - a).count(); }

template <class T>
double median_step(lbm::FluidSolver<T>& f, int steps) {
  std::vector<double> t;
  for (int s = 0; s < steps; ++s) {
    const auto a = clk::now();
    f.step();
    t.push_back(secs(a));
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

template <class T>
void kernel_cost(int n, int steps, lbm::CollisionModel model, const char* name, double shared) {
  lbm::FluidParams fp;
  fp.model = model;
  fp.tau = 0.8;
  fp.gravity = {0, 0, -1e-5};
  lbm::FluidSolver<T> f(lbm::Geometry(lbm::Grid(n, n, n), {true, true, true}, {0, 1, 2, 3, 4, 5}), fp);
  const double cells = double(f.fluid_cells());
  const double t_plain = median_step(f, steps);
  // every cell covered (E = 0.4, a moving solid): the PSM kernel over the whole box; a share
  // `shared` of the cells holds two contributions of 0.2 at different velocities, in runs of 8
  // consecutive cells (as where a row crosses a contact)
  lbm::psm::SolidCoverageOf<T> cov;
  std::uint32_t slot = 0;
  for (const auto& sp : f.fluid_spans()) {
    cov.covered.push_back({sp.start, sp.length, slot});
    slot += sp.length;
  }
  cov.resize(slot);
  std::size_t nshared = 0;
  for (std::size_t s = 0; s < slot; ++s) {
    const bool two = double(nshared) < shared * double(s / 8 * 8 + 8);
    nshared += two;
    const double v[2][3] = {{0.01, -0.02, 0.005}, {two ? -0.01 : 0.01, -0.02, two ? 0.015 : 0.005}};
    cov.E[s] = 0.4;
    cov.mixed[s] = std::uint8_t(two);
    for (int a = 0; a < 3; ++a) cov.EU[a][s] = 0.2 * (v[0][a] + v[1][a]);
    for (int a = 0; a < 6; ++a) cov.EUU[a][s] = 0.0;
    for (const auto& u : v) {
      const double uu[6] = {u[0] * u[0], u[1] * u[1], u[2] * u[2], u[0] * u[1], u[0] * u[2], u[1] * u[2]};
      for (int a = 0; a < 6; ++a) cov.EUU[a][s] += 0.2 * uu[a];
    }
  }
  cov.read_everywhere_if_dense();  // as the coupler does
  // plain and PSM steps in alternating chunks of the same solver: the ratio is the median of the
  // chunk ratios, so that machine noise (and the state of the memory) hits both alike
  std::vector<double> tp{t_plain}, tq, ratio;
  for (int rep = 0; rep < 5; ++rep) {
    f.attach_coverage(&cov);
    tq.push_back(median_step(f, std::max(3, steps / 4)));
    f.attach_coverage(nullptr);
    if (rep > 0) tp.push_back(median_step(f, std::max(3, steps / 4)));
    ratio.push_back(tq.back() / tp.back());
  }
  std::sort(ratio.begin(), ratio.end());
  std::sort(tp.begin(), tp.end());
  std::sort(tq.begin(), tq.end());
  std::printf("%-14s plain %7.1f MLUPS   PSM (all cells covered, %.0f%% shared) %7.1f MLUPS   cost per covered cell %.2fx (median of 5 chunk ratios)\n",
              name, cells / tp[tp.size() / 2] * 1e-6, 100.0 * double(nshared) / double(slot), cells / tq[tq.size() / 2] * 1e-6,
              ratio[ratio.size() / 2]);
}

void coupled(int n, int steps, int np, double d_cells) {
  const double dx = 1e-3;
  const lbm::UnitConverter units(dx, 2e-4, 1000.0);
  lbm::FluidParams fp;
  fp.model = lbm::CollisionModel::trt;
  fp.tau = 0.8;
  fp.gravity = {0, 0, -units.acceleration_to_lattice(9.81)};
  fp.rheology.per_cell_fields = true;
  lbm::FluidSolver<double> f(lbm::Geometry(lbm::Grid(n, n, n), {true, true, false}, {0, 1, 2, 3, 4, 5}), fp);
  dem::Material m{"grain", 2500.0, 1e7, 0.3, 0.5, 0.3, 0.0, 0.0};
  dem::Parameters prm;
  prm.gravity = {0, 0, -9.81};
  prm.check_time_step = false;
  dem::System sys({m}, {dem::make_plane("bed", {0, 0, 0}, {0, 0, 1}, 0)}, prm);
  std::mt19937 rng(3);
  const double r = 0.5 * d_cells * dx, L = n * dx;
  std::uniform_real_distribution<double> U(r + dx, L - r - dx);
  std::vector<dem::Vec3> placed;
  for (int k = 0; k < 100000 && int(placed.size()) < np; ++k) {
    const dem::Vec3 x{U(rng), U(rng), U(rng)};
    bool ok = true;
    for (const auto& y : placed) ok = ok && norm(x - y) > 2.2 * r;
    if (ok) placed.push_back(x);
  }
  for (const auto& x : placed) sys.add_particle({x, r, 0, false});
  coupling::CouplingParams cp;
  cp.dem_substeps = 10;
  cp.fines.mode = coupling::fines::Mode::seed;
  cp.fines.seed_block = 4;
  coupling::CoupledStep<double> cs(f, sys, units, cp);
  cs.fines().add_broken(1e-7, {0.5 * L, 0.5 * L, 0.5 * L});
  cs.step();  // warm-up
  const auto t0 = cs.times();
  const auto a = clk::now();
  for (int s = 0; s < steps; ++s) cs.step();
  const double wall = secs(a);
  const auto& t = cs.times();
  const double tot = t.total() - t0.total();
  auto pct = [&](double x, double x0) { return 100.0 * (x - x0) / tot; };
  const auto& ps = cs.psm().stats();
  std::printf("coupled step: %d^3 cells, %zu particles (d = %.0f cells), %zu covered cells (%.1f%%, %.1f%% of them shared), %d DEM sub-steps\n",
              n, sys.particles().size(), d_cells, ps.covered_cells, 100.0 * ps.covered_cells / double(f.fluid_cells()),
              100.0 * ps.mixed_cells / double(std::max<std::size_t>(ps.covered_cells, 1)), cs.substeps());
  std::printf("  %.2f ms per step: fluid (plain + PSM) %.1f%%, coverage %.1f%%, forces %.1f%%, DEM %.1f%%, fines %.1f%%\n",
              1e3 * wall / steps, pct(t.fluid, t0.fluid), pct(t.coverage, t0.coverage), pct(t.forces, t0.forces),
              pct(t.dem, t0.dem), pct(t.fines, t0.fines));
  // fluid step without coupling, same box, for reference
  f.attach_coverage(nullptr);
  const double t_plain = median_step(f, std::max(5, steps / 2));
  f.attach_coverage(&cs.psm().coverage());
  std::printf("  same fluid step without coupling: %.2f ms\n", 1e3 * t_plain);
}
}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 64;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 40;
  const int np = argc > 3 ? std::atoi(argv[3]) : 200;
  const double d = argc > 4 ? std::atof(argv[4]) : 8.0;
  print_load("before");
  std::printf("bench_psm: %d threads\n", omp_get_max_threads());
  const std::string only = argc > 5 ? argv[5] : "all";
  const double shared = argc > 6 ? std::atof(argv[6]) : 0.1;
  if (only == "all" || only == "trt") kernel_cost<double>(n, steps, lbm::CollisionModel::trt, "double TRT", shared);
  if (only == "all" || only == "bgk") kernel_cost<double>(n, steps, lbm::CollisionModel::bgk, "double BGK", shared);
  if (only == "all" || only == "float") kernel_cost<float>(n, steps, lbm::CollisionModel::trt, "float TRT", shared);
  if (only == "all" || only == "coupled") coupled(n, steps, np, d);
  print_load("after");
  return 0;
}
