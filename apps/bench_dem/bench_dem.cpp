// bench_dem: DEM throughput on the scene of issue 5 (the one LIGGGHTS was measured on here).
// 20 x 20 x 63 = 25,200 spheres, d = 0.02 m, rho = 2500 kg/m^3, a touching simple-cubic column
// against the back wall (x = 0) of a closed box 2.0 x 0.4 x 1.4 m; gravity tilted 35 deg in x-z;
// Hertz-Mindlin with tangential history, mu = 0.7, e = 0.7, nu = 0.3, E = 5e6 Pa, rolling
// friction 0.1 (EPSD2 and CDT); dt = 1e-5 s; 2,000 untimed steps then 5,000 timed.
// Prints particle-steps per second for 1 and 2 threads (and each rolling model).
// Usage: bench_dem [timed_steps=5000] [warmup_steps=2000] [skin=0.002]
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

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

}  // namespace

int main(int argc, char** argv) {
  const int timed = argc > 1 ? std::atoi(argv[1]) : 5000;
  const int warmup = argc > 2 ? std::atoi(argv[2]) : 2000;
  const double skin = argc > 3 ? std::atof(argv[3]) : 0.002;
  const double dt = 1e-5;
  std::printf("bench_dem: 25200 spheres, dt = %g s, %d warm-up + %d timed steps, skin %g m\n", dt, warmup, timed, skin);
  for (dem::RollingModel rm : {dem::RollingModel::epsd2, dem::RollingModel::cdt}) {
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      dem::System sys = make_scene(rm, skin);
      sys.advance(warmup, dt);
      const auto t0 = std::chrono::steady_clock::now();
      sys.advance(timed, dt);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rate = static_cast<double>(sys.particles().size()) * timed / s;
      std::printf("rolling %-5s threads %d: %.3e particle-steps/s  (%.2f s, %d list builds, %zu contacts, KE %.4g J)\n",
                  rm == dem::RollingModel::epsd2 ? "epsd2" : "cdt", threads, rate, s, sys.stats().neighbor_builds,
                  sys.stats().contacts, sys.kinetic_energy());
      std::fflush(stdout);
    }
  }
  return 0;
}
