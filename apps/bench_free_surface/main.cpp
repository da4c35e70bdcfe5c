// bench_free_surface: the free-surface dam break (Martin & Moyce set-up, TRT, real water viscosity
// with Smagorinsky, double) against the plain fluid core on the same box, and the cost of gas:
// the same dam break in a box with twice the gas volume (tank made taller); then a sheet of liquid
// on a 35-degree bed (periodic along and across the slope), the geometry of the slope-impact flow:
// long rows of liquid under one interface layer, and per liquid cell at the margin (two depths of
// the sheet; a column at rest in a tank as wide as the dam-break column: short rows). Prints,
// asserts nothing.
//   bench_free_surface [cells_per_a=48] [span=16] [steps=100] [repeats=3]
// MLUPS are quoted over liquid+interface cells (the work done) and over all cells of the box.
// The solvers compared are timed in alternating chunks and each ratio is the median of the chunk
// ratios, so that the noise of a shared machine hits both sides alike.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <type_traits>
#include <vector>

#include "apps/bench_lbm/load_average.hpp"
#include "lbm/fluid_solver.hpp"
#include "lbm/free_surface/free_surface_solver.hpp"
#include "lbm/rheology/smagorinsky.hpp"
#include "lbm/units.hpp"

using namespace lbm;
using clk = std::chrono::steady_clock;

namespace {

void print_load(const char* when) { std::printf("load average %s: %s\n", when, load_average().c_str()); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Box {
  int N, nx, ny, nz;
  double g, tau;
};

Box make_box(int N, int span, double height_over_a) {
  const double a = 0.05715, dx = a / N;
  const UnitConverter uc = UnitConverter::from_lattice_velocity(dx, 2.0, 0.1, 1000.0);
  return {N, 5 * N, span, int(height_over_a * N + 0.5), uc.acceleration_to_lattice(9.81), uc.tau_for_viscosity(1e-6)};
}

using Les = SmagorinskyOmega<double>;
using FsSolver = FreeSurfaceSolver<double, Les>;
using FsConstant = FreeSurfaceSolver<double, ConstantOmega<double>>;

// The dam break with the Smagorinsky LES (the scenes' choice), or with the constant tau of the
// plain core's reference run (tau = max(tau_water, 0.51)): the like-for-like cost comparison.
template <class Solver = FsSolver>
std::unique_ptr<Solver> make_dam_break(const Box& b) {
  FreeSurfaceParams p;
  p.gravity = {0.0, 0.0, -b.g};
  std::unique_ptr<Solver> s;
  const Geometry geo(Grid(b.nx, b.ny, b.nz), {false, true, false}, {0, 1, 2, 2, 2, 3});
  if constexpr (std::is_same_v<Solver, FsSolver>) {
    p.tau = b.tau;
    s = std::make_unique<Solver>(geo, p, make_smagorinsky<double>(b.tau, 0.17));
  } else {
    p.tau = std::max(b.tau, 0.51);
    s = std::make_unique<Solver>(geo, p, ConstantOmega<double>{1.0 / p.tau});
  }
  const int N = b.N;
  const double g = b.g;
  s->initialize([&](int x, int, int z, double& f, double& rho, std::array<double, 3>& u) {
    f = (x <= N && z <= 2 * N) ? 1.0 : 0.0;
    rho = 1.0 + 3.0 * g * std::max(0.0, 2.0 * N - (z - 0.5));
    u = {0.0, 0.0, 0.0};
  });
  return s;
}

template <class Solver>
double time_steps(Solver& s, int steps, double& active) {
  const auto t0 = clk::now();
  double act = 0;
  for (int k = 0; k < steps; ++k) {
    s.step();
    if constexpr (requires { s.active_cells(); }) act += double(s.active_cells());
  }
  active = act / steps;
  return std::chrono::duration<double>(clk::now() - t0).count() / steps;
}

// The plain core on the same box, all cells fluid at hydrostatic rest: with a constant tau (its
// specialised kernel), or with the free surface's Smagorinsky LES (the same relaxation provider).
std::unique_ptr<FluidSolver<double>> make_plain(const Box& b, bool les, const std::array<double, 3>& gravity,
                                                const std::array<bool, 3>& periodic) {
  FluidParams p;
  p.tau = les ? b.tau : std::max(b.tau, 0.51);
  p.gravity = gravity;
  if (les) {
    p.rheology.smagorinsky = true;
    p.rheology.smagorinsky_constant = 0.17;
  }
  auto s = std::make_unique<FluidSolver<double>>(Geometry(Grid(b.nx, b.ny, b.nz), periodic, {0, 1, 2, 2, 2, 3}), p);
  const double gz = gravity[2];
  s->initialize([&](int, int, int z, double& rho, std::array<double, 3>& u) {
    rho = 1.0 - 3.0 * gz * (b.nz - (z - 0.5));
    u = {0.0, 0.0, 0.0};
  });
  for (int k = 0; k < 5; ++k) s->step();
  return s;
}

// Per-cell cost ratio of a against b from chunk times: median over chunks of (ta/na)/(tb/nb).
double median_ratio(const std::vector<double>& ta, double na, const std::vector<double>& tb, double nb) {
  std::vector<double> r;
  for (std::size_t k = 0; k < ta.size(); ++k) r.push_back((ta[k] / na) / (tb[k] / nb));
  return median(r);
}

// Marginal cost of liquid cells: the same scene at two liquid depths, the extra time per extra
// active cell against the plain core's time per cell, per chunk (the three timed in turn), median.
// The interface layer and the gas above are the same in both, so this is the cost of a liquid cell.
template <class A, class B, class P>
double marginal_ratio(A& shallow, B& deep, P& plain, double plain_cells, int steps, int repeats, double& a1, double& a2) {
  std::vector<double> r;
  for (int rep = 0; rep < 2 * repeats + 1; ++rep) {
    const double t1 = time_steps(shallow, steps, a1), t2 = time_steps(deep, steps, a2);
    double dummy = 0;
    const double tp = time_steps(plain, steps, dummy);
    r.push_back(((t2 - t1) / (a2 - a1)) / (tp / plain_cells));
  }
  return median(r);
}

// A sheet of depth h cells on a bed inclined at 35 degrees (gravity tilted in x-z), periodic along
// x and y, constant tau.
std::unique_ptr<FsConstant> make_sheet(const Box& b, const std::array<double, 3>& grav, int h) {
  FreeSurfaceParams p;
  p.gravity = grav;
  p.tau = b.tau;
  auto s = std::make_unique<FsConstant>(Geometry(Grid(b.nx, b.ny, b.nz), {true, true, false}, {0, 1, 2, 2, 2, 3}), p,
                                        ConstantOmega<double>{1.0 / p.tau});
  s->initialize([&](int, int, int z, double& f, double& rho, std::array<double, 3>& u) {
    f = z <= h ? 1.0 : 0.0;
    rho = 1.0 - 3.0 * grav[2] * std::max(0.0, h - (z - 0.5));
    u = {0.0, 0.0, 0.0};
  });
  return s;
}

// The sheet (the slope-impact flow's geometry: long rows, one interface layer): the free surface
// against the plain core on the same box, per cell, and per liquid cell at the margin (depth h
// against 2h).
void sheet(int N, int span, int steps, int repeats) {
  const double a = 0.05715, dx = a / N;
  const UnitConverter uc = UnitConverter::from_lattice_velocity(dx, 2.0, 0.1, 1000.0);
  const double g = uc.acceleration_to_lattice(9.81), th = 35.0 * 3.14159265358979 / 180.0;
  const int h = N / 4;
  const Box b{N, 5 * N, span, h + 8, g, 0.51}, b2{N, 5 * N, span, 2 * h + 8, g, 0.51};
  const std::array<double, 3> grav{g * std::sin(th), 0.0, -g * std::cos(th)};
  auto s = make_sheet(b, grav, h), s2 = make_sheet(b2, grav, 2 * h);
  auto plain = make_plain(b, false, grav, {true, true, false});
  for (int k = 0; k < 2 * N; ++k) { s->step(); s2->step(); }
  std::vector<double> tf, tp;
  double act = 0;
  for (int rep = 0; rep < 2 * repeats + 1; ++rep) {
    tf.push_back(time_steps(*s, steps, act));
    double dummy = 0;
    tp.push_back(time_steps(*plain, steps, dummy));
  }
  const double cells = double(b.nx) * b.ny * b.nz;
  std::printf("sheet on a 35-degree bed, %d x %d x %d, depth %d cells (rows of %d liquid cells):\n", b.nx, b.ny, b.nz, h, b.nx);
  std::printf("  free surface %.3f ms/step over %.0f liquid+interface cells, plain core %.3f ms/step over %.0f cells: %.2f x the plain core per cell\n",
              median(tf) * 1e3, act, median(tp) * 1e3, cells, median_ratio(tf, act, tp, cells));
  double a1 = 0, a2 = 0;
  const double m = marginal_ratio(*s, *s2, *plain, cells, steps, repeats, a1, a2);
  std::printf("  per liquid cell at the margin (depth %d -> %d, %.0f -> %.0f active cells): %.2f x the plain core per cell\n", h, 2 * h,
              a1, a2, m);
}

// Short rows: the dam break's column before its release, at rest in a tank as wide as the column
// (a = N cells; walls at both row ends, periodic span), 2a and 3a deep: the extra cells are rows
// of N liquid cells with a wall at each end. Per liquid cell at the margin against the plain core.
void column_at_rest(const Box& base, int steps, int repeats) {
  const int N = base.N;
  auto make = [&](int h) {
    FreeSurfaceParams p;
    p.gravity = {0.0, 0.0, -base.g};
    p.tau = std::max(base.tau, 0.51);
    auto s = std::make_unique<FsConstant>(Geometry(Grid(N, base.ny, h + 8), {false, true, false}, {0, 1, 2, 2, 2, 3}), p,
                                          ConstantOmega<double>{1.0 / p.tau});
    s->initialize([&](int, int, int z, double& f, double& rho, std::array<double, 3>& u) {
      f = z <= h ? 1.0 : 0.0;
      rho = 1.0 + 3.0 * base.g * std::max(0.0, h - (z - 0.5));
      u = {0.0, 0.0, 0.0};
    });
    return s;
  };
  auto s1 = make(2 * N), s2 = make(3 * N);
  auto plain = make_plain(base, false, {0.0, 0.0, -base.g}, {false, true, false});
  for (int k = 0; k < 20; ++k) { s1->step(); s2->step(); }
  double a1 = 0, a2 = 0;
  const double m = marginal_ratio(*s1, *s2, *plain, double(base.nx) * base.ny * base.nz, steps, repeats, a1, a2);
  std::printf("column at rest, rows of %d cells between walls, depth %d -> %d (%.0f -> %.0f active cells): per liquid cell at the margin %.2f x the plain core per cell\n",
              N, 2 * N, 3 * N, a1, a2, m);
}

}  // namespace

int main(int argc, char** argv) {
  const int N = argc > 1 ? std::atoi(argv[1]) : 48;
  const int span = argc > 2 ? std::atoi(argv[2]) : 16;
  const int steps = argc > 3 ? std::atoi(argv[3]) : 100;
  const int repeats = argc > 4 ? std::atoi(argv[4]) : 3;
  const int warm = 4 * N;  // the collapse is under way
  const Box base = make_box(N, span, 2.5);
  // Twice the gas volume: gas = 5a*2.5a - 2a^2 = 10.5 a^2 per unit span -> 21 a^2, height 4.6 a.
  const Box tall = make_box(N, span, 4.6);
  print_load("before");
  std::printf("bench_free_surface: a/dx = %d, span %d, threads %d, tau - 1/2 = %.2e (water) with Smagorinsky C_s = 0.17\n", N,
              span, omp_get_max_threads(), base.tau - 0.5);
  std::printf("box %d x %d x %d = %.2f M cells; tall box %d x %d x %d = %.2f M cells\n", base.nx, base.ny, base.nz,
              double(base.nx) * base.ny * base.nz / 1e6, tall.nx, tall.ny, tall.nz, double(tall.nx) * tall.ny * tall.nz / 1e6);
  // Both boxes evolve identically (the extra gas is above the splash). All solvers are timed in
  // alternating chunks (the LES plain core, ~7x slower, on a tenth of the steps).
  auto sb = make_dam_break(base), st = make_dam_break(tall);
  auto sc = make_dam_break<FsConstant>(base);
  auto si = make_dam_break(base);  // the same with every wall's impulse summed each step (Record::wall_impulses)
  si->track_wall_impulse({0, 1, 2, 3});
  for (int k = 0; k < warm; ++k) { sb->step(); st->step(); sc->step(); si->step(); }
  auto pc = make_plain(base, false, {0.0, 0.0, -base.g}, {false, true, false});
  auto pl = make_plain(base, true, {0.0, 0.0, -base.g}, {false, true, false});
  std::vector<double> r_base, r_tall, r_const, r_plain, r_les, r_imp;
  double ab = 0, at = 0, ac = 0, dummy = 0;
  for (int rep = 0; rep < 2 * repeats + 1; ++rep) {
    r_base.push_back(time_steps(*sb, steps, ab));
    r_tall.push_back(time_steps(*st, steps, at));
    r_const.push_back(time_steps(*sc, steps, ac));
    r_plain.push_back(time_steps(*pc, steps, dummy));
    r_les.push_back(time_steps(*pl, std::max(1, steps / 10), dummy));
    r_imp.push_back(time_steps(*si, steps, dummy));
  }
  const double tb = median(r_base), tt = median(r_tall), tc = median(r_const), tp = median(r_plain), tl = median(r_les);
  const double cells = double(base.nx) * base.ny * base.nz;
  std::printf("free surface (dam break):  %.3f ms/step, %.0f liquid+interface cells: %.1f MLUPS over active cells, %.1f MLUPS over all cells\n",
              tb * 1e3, ab, ab / tb / 1e6, cells / tb / 1e6);
  std::printf("plain fluid core, same box (all cells fluid), constant tau: %.3f ms/step: %.1f MLUPS\n", tp * 1e3, cells / tp / 1e6);
  std::vector<double> r_ratio;
  for (std::size_t k = 0; k < r_imp.size(); ++k) r_ratio.push_back(r_imp[k] / r_base[k]);
  std::printf("free surface with every wall's impulse summed each step: %.3f ms/step, median chunk ratio %.3f to the dam break\n",
              median(r_imp) * 1e3, median(r_ratio));
  std::printf("plain fluid core, same box, same Smagorinsky LES:     %.3f ms/step: %.1f MLUPS\n", tl * 1e3, cells / tl / 1e6);
  std::printf("free surface per active cell vs plain core per cell: %.2f x the cost (constant tau), %.2f x (same LES)\n",
              median_ratio(r_base, ab, r_plain, cells), median_ratio(r_base, ab, r_les, cells));
  std::printf("free surface with the same constant tau: %.3f ms/step, %.0f active cells: %.2f x the plain core per cell\n",
              tc * 1e3, ac, median_ratio(r_const, ac, r_plain, cells));
  std::printf("doubled gas volume: %.3f ms/step (%.0f active cells) vs %.3f ms/step (%.0f): median chunk ratio %.3f (limit 1.15)\n",
              tt * 1e3, at, tb * 1e3, ab, median_ratio(r_tall, 1.0, r_base, 1.0));
  std::printf("  chunk ratios:");
  for (std::size_t k = 0; k < r_tall.size(); ++k) std::printf(" %.3f", r_tall[k] / r_base[k]);
  std::printf("\n");
  sheet(N, span, steps, repeats);
  column_at_rest(base, steps, repeats);
  print_load("after");
}
