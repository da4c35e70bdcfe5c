// bench_dem: DEM throughput on the scene of issue 5 (the one LIGGGHTS was measured on here).
// 20 x 20 x 63 = 25,200 spheres, d = 0.02 m, rho = 2500 kg/m^3, a touching simple-cubic column
// against the back wall (x = 0) of a closed box 2.0 x 0.4 x 1.4 m; gravity tilted 35 deg in x-z;
// Hertz-Mindlin with tangential history, mu = 0.7, e = 0.7, nu = 0.3, E = 5e6 Pa, rolling
// friction 0.1 (EPSD2 and CDT); dt = 1e-5 s; 2,000 untimed steps then 5,000 timed.
// Prints particle-steps per second for 1 and 2 threads and each rolling model and, when the
// `liggghts` binary (Debian package liggghts) is on PATH, LIGGGHTS' figure on the same scene
// (in.bench_liggghts beside this file; mpirun -np 1 and -np 2, processor grid 1x1x2) with the
// ratio measured in the same run.
// Usage: bench_dem [--steps 5000] [--warmup 2000] [--skin 0.002] [--rolling both|epsd2|cdt]
//                  [--no-liggghts]
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <string>

#include "dem/dem_system.hpp"

namespace {

dem::System make_scene(dem::RollingModel rolling, double skin) {
  dem::Material m{"glass", 2500.0, 5e6, 0.3, 0.7, 0.7, 0.1, 0.02};
  std::vector<dem::Material> mats{m};
  const double L = 2.0, W = 0.4, H = 1.4;
  std::vector<dem::Wall> walls{
      dem::make_plane("back", {0, 0, 0}, {1, 0, 0}, 0),   dem::make_plane("front", {L, 0, 0}, {-1, 0, 0}, 0),
      dem::make_plane("side0", {0, 0, 0}, {0, 1, 0}, 0),  dem::make_plane("side1", {0, W, 0}, {0, -1, 0}, 0),
      dem::make_plane("bottom", {0, 0, 0}, {0, 0, 1}, 0), dem::make_plane("top", {0, 0, H}, {0, 0, -1}, 0)};
  dem::Parameters prm;
  const double a = 35.0 * std::numbers::pi / 180.0;
  prm.gravity = {9.81 * std::sin(a), 0.0, -9.81 * std::cos(a)};
  prm.rolling = rolling;
  prm.skin = skin;
  prm.time_step.expected_impact_speed = 5.0;
  dem::System sys(mats, walls, prm);
  const double d = 0.02, r = 0.5 * d;
  for (int k = 0; k < 63; ++k)
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 20; ++i) sys.add_particle({{r + i * d, r + j * d, r + k * d}, r, 0, false});
  return sys;
}

// Runs LIGGGHTS on the same scene; returns particle-steps/s of the timed run (0 if unavailable).
double run_liggghts(const char* rolling, int ranks, int warmup, int timed) {
  const std::string input = std::string(DEBRIS_BENCH_DIR) + "/in.bench_liggghts";
  std::string cmd = "mpirun ";
  if (geteuid() == 0) cmd += "--allow-run-as-root ";
  cmd += "-np " + std::to_string(ranks) + " liggghts -log none -in " + input + " -var rolling " + rolling +
         " -var px 1 -var pz " + std::to_string(ranks) + " 2>&1";
  (void)warmup;
  FILE* f = popen(cmd.c_str(), "r");
  if (!f) return 0.0;
  char line[512];
  double last_loop = 0.0;
  int last_steps = 0, atoms = 0;
  while (std::fgets(line, sizeof line, f)) {
    double t;
    int np, st, na;
    if (std::sscanf(line, "Loop time of %lf on %d procs for %d steps with %d atoms", &t, &np, &st, &na) == 4) {
      last_loop = t;
      last_steps = st;
      atoms = na;
    }
  }
  pclose(f);
  if (last_steps != timed || last_loop <= 0.0) return 0.0;
  return static_cast<double>(atoms) * last_steps / last_loop;
}

}  // namespace

int main(int argc, char** argv) {
  int timed = 5000, warmup = 2000;
  double skin = 0.002;
  bool liggghts = std::system("command -v liggghts > /dev/null 2>&1") == 0;
  std::string which = "both";
  for (int a = 1; a < argc; ++a) {
    auto next = [&]() { return a + 1 < argc ? argv[++a] : (std::fprintf(stderr, "missing value\n"), std::exit(2), ""); };
    if (!std::strcmp(argv[a], "--steps")) timed = std::atoi(next());
    else if (!std::strcmp(argv[a], "--warmup")) warmup = std::atoi(next());
    else if (!std::strcmp(argv[a], "--skin")) skin = std::atof(next());
    else if (!std::strcmp(argv[a], "--rolling")) which = next();
    else if (!std::strcmp(argv[a], "--no-liggghts")) liggghts = false;
    else {
      std::fprintf(stderr, "unknown option %s\n", argv[a]);
      return 2;
    }
  }
  if (liggghts && (timed != 5000 || warmup != 2000)) {
    std::printf("(LIGGGHTS comparison needs the default 2000 + 5000 steps of in.bench_liggghts: skipped)\n");
    liggghts = false;
  }
  const double dt = 1e-5;
  std::printf("bench_dem: 25200 spheres, dt = %g s, %d warm-up + %d timed steps, skin %g m\n", dt, warmup, timed, skin);
  for (dem::RollingModel rm : {dem::RollingModel::epsd2, dem::RollingModel::cdt}) {
    const char* name = rm == dem::RollingModel::epsd2 ? "epsd2" : "cdt";
    if (which != "both" && which != name) continue;
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      dem::System sys = make_scene(rm, skin);
      sys.advance(warmup, dt);
      const auto t0 = std::chrono::steady_clock::now();
      sys.advance(timed, dt);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rate = static_cast<double>(sys.particles().size()) * timed / s;
      std::printf("ours     rolling %-5s threads %d: %.3e particle-steps/s  (%.2f s, %d list builds, %zu contacts, KE %.4g J)\n",
                  name, threads, rate, s, sys.stats().neighbor_builds, sys.stats().contacts, sys.kinetic_energy());
      std::fflush(stdout);
      if (liggghts) {
        const double lr = run_liggghts(name, threads, warmup, timed);
        if (lr > 0.0)
          std::printf("LIGGGHTS rolling %-5s ranks   %d: %.3e particle-steps/s  -> ours / LIGGGHTS = %.2f\n", name, threads, lr,
                      rate / lr);
        else
          std::printf("LIGGGHTS rolling %-5s ranks   %d: run failed\n", name, threads);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
