// bench_coupled: the coupled step of a slope scene stage by stage (coverage, fluid, forces, DEM,
// fines), at 1 and 2 threads, beside the free surface alone on the same scene without particles
// and the plain fluid core on as many cells, all in one run, so every figure is a ratio measured
// in the same window (issue 22). Prints, asserts nothing.
//   bench_coupled [scene=data/scenes/slope_impact.toml] [case=6] [grain_scale=2] [warm_s=0.3] [steps=40] [threading]
// (threading: by_size, the default, or always: the scene's [parallel] threading, docs/scene_schema.md)
// The scene is first advanced `warm_s` simulated seconds (the released column starts to flow), then
// each thread count is timed over `steps` fluid steps of the same run, in the order 2, 1, 2 (the
// two 2-thread rounds show the drift of the state and of the machine). Per-cell figures are per
// active (liquid + interface) cell, the work the free surface does.
// DEBRIS_BENCH_WARM_DIR=dir: the warmed states are kept in dir as checkpoints and restored by the
// next run with the same scene, case, grain scale, warm_s and threading (a late window in seconds).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "apps/bench_lbm/load_average.hpp"
#include "coupling/scene.hpp"
#include "coupling/simulation.hpp"
#include "io/checkpoint.hpp"
#include "lbm/fluid_solver.hpp"

using clk = std::chrono::steady_clock;

namespace {

double seconds_since(clk::time_point t0) { return std::chrono::duration<double>(clk::now() - t0).count(); }

struct Round {
  int threads = 0;
  coupling::StageTimes stages;  // per fluid step [s]
  double wall = 0;              // per fluid step [s]
  double active = 0;            // mean active cells
  double particles = 0;
  int substeps = 0;             // DEM sub-steps per fluid step
};

coupling::StageTimes per_step(const coupling::StageTimes& a, const coupling::StageTimes& b, int n) {
  coupling::StageTimes d;
  d.coverage = (b.coverage - a.coverage) / n;
  d.fluid = (b.fluid - a.fluid) / n;
  d.forces = (b.forces - a.forces) / n;
  d.dem = (b.dem - a.dem) / n;
  d.fines = (b.fines - a.fines) / n;
  return d;
}

Round time_round(coupling::Simulation& sim, int threads, int steps) {
  omp_set_num_threads(threads);
  Round r;
  r.threads = threads;
  const auto s0 = sim.stage_times();
  double active = 0;
  const auto t0 = clk::now();
  for (int k = 0; k < steps; ++k) {
    sim.step();
    active += double(sim.cells());
  }
  r.wall = seconds_since(t0) / steps;
  r.stages = per_step(s0, sim.stage_times(), steps);
  r.active = active / steps;
  r.particles = sim.dem_system() ? double(sim.dem_system()->particles().size()) : 0.0;
  if (sim.has_particles()) r.substeps = coupling::dem_substeps(sim.units().dt(), sim.dem_dt(), 0);
  return r;
}

// Advances the scene to t_end; with DEBRIS_BENCH_WARM_DIR set, the warmed state is kept there as a
// checkpoint named by `key` and restored by the next run (a late window, e.g. warm_s = 2.5, then
// costs seconds instead of minutes; the checkpoint continues bit for bit: coupling/checkpoint.hpp).
void warm(coupling::Simulation& sim, double t_end, const std::string& key) {
  const auto t0 = clk::now();
  const char* dir = std::getenv("DEBRIS_BENCH_WARM_DIR");
  const std::string file = dir ? std::string(dir) + "/" + key + ".h5" : std::string();
  if (dir && std::filesystem::exists(file)) {
    sim.restore_state(io::CheckpointReader(file));
    // a few untimed steps: the work arrays that a restored run allocates on its first steps (the
    // fines' link scratch, the coverage snap's overlaps) would otherwise be timed in the first round
    for (int k = 0; k < 8; ++k) sim.step();
    std::printf("  restored t = %.3f s from %s (and 8 untimed steps)\n", sim.time(), file.c_str());
    return;
  }
  while (sim.time() < t_end) sim.step();
  std::printf("  warmed to t = %.3f s in %.1f s (%ld steps)\n", sim.time(), seconds_since(t0), sim.steps_done());
  if (dir) {
    std::filesystem::create_directories(dir);
    io::CheckpointWriter w(file);
    sim.save_state(w);
    w.commit();
  }
}

// The walls whose impulse the fluid sums every step, as slope_impact chooses them: the barrier alone
// when the scene has one (apps/slope_impact/case_run.cpp), else every wall (simulate). Set after the
// warm-up, so that the kept checkpoints stay those of every wall.
void track_as_slope_impact(coupling::Simulation& sim) {
  const auto& names = sim.wall_names();
  if (std::find(names.begin(), names.end(), "barrier") != names.end()) sim.track_wall_impulse({"barrier"});
}

// The active cells by the path the free-surface kernel gives them (lbm/free_surface/
// free_surface_solver.hpp, kernel): liquid or interface (fill < 1), covered by particles (E > 0)
// or not, and the interface cells in runs along x shorter than the kernel's register run (4 cells),
// which take its scalar general path. Session 17: the coupled run at t = 6 s has 2.7x the interface
// cells of the free surface alone, and the interface cells cost most of either's fluid step.
void print_census(const coupling::Simulation& sim) {
  const coupling::FluidFrame f = sim.fluid_frame();
  std::size_t count[4] = {0, 0, 0, 0}, short_runs[4] = {0, 0, 0, 0};  // by kind: 2 interface + covered
  const std::size_t n = f.ijk.size();
  auto kind = [&](std::size_t q) { return (f.fill[q] < 1.0f ? 2 : 0) + (!f.solid.empty() && f.solid[q] > 0.0f ? 1 : 0); };
  for (std::size_t k = 0; k < n;) {  // the frame lists the cells in memory order, x fastest
    std::size_t e = k + 1;
    while (e < n && f.ijk[e][1] == f.ijk[k][1] && f.ijk[e][2] == f.ijk[k][2] && f.ijk[e][0] == f.ijk[e - 1][0] + 1 && kind(e) == kind(k)) ++e;
    count[kind(k)] += e - k;
    if (e - k < 4) short_runs[kind(k)] += e - k;
    k = e;
  }
  std::printf("  cells at t = %.3f s: liquid %zu (covered %zu), interface %zu (covered %zu); interface in runs < 4 "
              "(general path): %zu uncovered, %zu covered\n",
              sim.time(), count[0] + count[1], count[1], count[2] + count[3], count[3], short_runs[2], short_runs[3]);
}

// The plain core (TRT, constant tau, double, periodic cube) over about `cells` cells: s per cell-update.
double plain_core_per_cell(double cells, int threads, int steps) {
  omp_set_num_threads(threads);
  const int n = std::max(16, int(std::cbrt(cells) + 0.5));
  lbm::FluidParams p;
  p.tau = 0.6;
  lbm::FluidSolver<double> f(lbm::Geometry(lbm::Grid(n, n, n), {true, true, true}, {0, 0, 0, 0, 0, 0}), p);
  for (int k = 0; k < 3; ++k) f.step();
  const auto t0 = clk::now();
  for (int k = 0; k < steps; ++k) f.step();
  return seconds_since(t0) / steps / (double(n) * n * n);
}

void bench_scene(const std::string& path, int case_id, double grain_scale, double warm_s, int steps, bool always) {
  scene::Scene s = scene::load_scene(path);
  if (always) s.parallel.always = true;
  if (s.effects.particles && s.particles.packing == "table2") {
    s.particles.table2_case = case_id;
    s.particles.grain_scale = grain_scale;
  }
  std::printf("\n== %s (%s)%s, threading %s\n", s.name.c_str(), path.c_str(),
              s.particles.packing == "table2" ? (", Table 2 case " + std::to_string(case_id) + " x" + std::to_string(grain_scale)).c_str() : "",
              s.parallel.always ? "always" : "by_size");
  const int max_threads = omp_get_max_threads();
  const std::string key = std::filesystem::path(path).stem().string() + "_case" + std::to_string(case_id) + "_x" +
                          std::to_string(grain_scale) + "_t" + std::to_string(warm_s) + (always ? "_always" : "");
  std::vector<Round> coupled;
  {
    coupling::Simulation sim(s);
    std::printf("  coupled: %s; dx = %g m, dt = %g s, DEM dt %g s\n", sim.packing_report().c_str(), sim.units().dx(), sim.units().dt(),
                sim.dem_dt());
    warm(sim, warm_s, key);
    track_as_slope_impact(sim);
    for (int t : {max_threads, 1, max_threads}) coupled.push_back(time_round(sim, t, steps));
    print_census(sim);  // (after a step: the coverage is that of the last step)
  }
  // The free surface alone: the same scene, liquid boxes and walls, without particles or fines.
  scene::Scene w = s;
  w.effects.particles = w.effects.breakage = w.effects.rolling_friction = false;
  w.effects.fines = "off";
  w.coupling.fines = "off";
  std::vector<Round> alone;
  {
    coupling::Simulation sim(w);
    warm(sim, warm_s, key + "_alone");
    track_as_slope_impact(sim);
    for (int t : {max_threads, 1, max_threads}) alone.push_back(time_round(sim, t, steps));
    print_census(sim);
  }
  std::printf("\n  stage [ms per fluid step]   ");
  for (const auto& r : coupled) std::printf("  %d thr ", r.threads);
  std::printf("  speed-up 1 -> %d\n", max_threads);
  auto row = [&](const char* name, double coupling::StageTimes::*m) {
    std::printf("  %-27s", name);
    for (const auto& r : coupled) std::printf(" %8.2f", 1e3 * (r.stages.*m));
    const double best = std::min(coupled[0].stages.*m, coupled[2].stages.*m);
    std::printf("   %.2fx\n", best > 0 ? coupled[1].stages.*m / best : 0.0);
  };
  row("coverage", &coupling::StageTimes::coverage);
  row("fluid (free surface + PSM)", &coupling::StageTimes::fluid);
  row("forces", &coupling::StageTimes::forces);
  row("DEM (sub-steps)", &coupling::StageTimes::dem);
  row("fines", &coupling::StageTimes::fines);
  std::printf("  %-27s", "whole step (wall)");
  for (const auto& r : coupled) std::printf(" %8.2f", 1e3 * r.wall);
  std::printf("   %.2fx\n", coupled[1].wall / std::min(coupled[0].wall, coupled[2].wall));
  std::printf("  %-27s", "free surface alone (wall)");
  for (const auto& r : alone) std::printf(" %8.2f", 1e3 * r.wall);
  std::printf("   %.2fx\n", alone[1].wall / std::min(alone[0].wall, alone[2].wall));

  std::printf("\n  per active cell [ns]            coupled  FS alone  plain core   coupled/FS  FS/plain  fines/fluid  coverage/fluid\n");
  for (int k : {1, 0, 2}) {
    const Round& c = coupled[std::size_t(k)];
    const Round& a = alone[std::size_t(k)];
    const double pc = plain_core_per_cell(c.active, c.threads, std::max(10, steps / 2));
    const double cc = c.wall / c.active, ac = a.wall / a.active;
    std::printf("  %d thread(s), %7.0f / %7.0f cells  %7.1f  %8.1f  %10.2f   %9.2fx  %7.2fx  %10.0f%%  %13.0f%%\n", c.threads, c.active,
                a.active, 1e9 * cc, 1e9 * ac, 1e9 * pc, cc / ac, ac / pc, 100.0 * c.stages.fines / c.stages.fluid,
                100.0 * c.stages.coverage / c.stages.fluid);
  }
  for (const Round& c : {coupled[1], coupled[2]}) {
    if (!(c.particles > 0 && c.stages.dem > 0)) continue;
    std::printf("  DEM on %d thread(s): %.0f particles x %d sub-steps per fluid step: %.3g M particle-steps/s (compare bench_dem)\n",
                c.threads, c.particles, c.substeps, 1e-6 * c.particles * c.substeps / c.stages.dem);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int case_id = argc > 2 ? std::atoi(argv[2]) : 6;
  const double grain = argc > 3 ? std::atof(argv[3]) : 2.0;
  const double warm_s = argc > 4 ? std::atof(argv[4]) : 0.3;
  const int steps = argc > 5 ? std::atoi(argv[5]) : 40;
  const bool always = argc > 6 && std::string(argv[6]) == "always";
  // no scene given: the main job's scene, then its CI miniature (the smaller one)
  std::vector<std::string> scenes;
  if (argc > 1) scenes = {argv[1]};
  else scenes = {DEBRIS_SOURCE_DIR "/data/scenes/slope_impact.toml", DEBRIS_SOURCE_DIR "/data/scenes/slope_impact_mini.toml"};
  std::printf("bench_coupled: %d threads available; load average at start: %s\n", omp_get_max_threads(), load_average().c_str());
  try {
    for (const auto& sc : scenes) bench_scene(sc, case_id, grain, warm_s, steps, always);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_coupled: error: %s\n", e.what());
    return 2;
  }
  std::printf("\nload average at end: %s\n", load_average().c_str());
  return 0;
}
