// Whole runs on the threaded code (issue 20). The scenes of the other tests are small, so with
// the default thresholds they run every loop on one thread, while the main job (case 6 x2 at 1 cm:
// ~80 k active cells, 3,407 spheres) runs the threaded ones. Here `[parallel] threading =
// "always"` makes every loop threaded on small scenes, run with OMP_NUM_THREADS = 1 and 2:
//  - a DEM collapse, a free-surface dam break and the coupled miniature (free surface + PSM +
//    DEM + breakage + fines transport) resumed half-way on 2 threads give the same series bit for
//    bit (the checkpoint holds every state array; the design promises determinism for a fixed
//    thread count);
//  - the coupled miniature on 1 and 2 threads keeps its invariants on both (fluid mass, solid +
//    broken volume, fines volume = broken volume), and the two series hold the same bits: every
//    stage sums in an order that does not depend on the team (the DEM's contacts in the serial
//    loop's order, dem/dem_system.cpp), and a chaotic granular flow with breakage would amplify
//    any round-off difference into a visible one;
//  - the main job's own scene at its real size, a few steps on 2 threads, keeps the invariants.
#include <gtest/gtest.h>
#include <omp.h>
#include <stdlib.h>

#include <cmath>
#include <cstdio>

#include "simulate_runs.hpp"

using namespace resume_test;

namespace {

const std::string kThreaded = "\n[parallel]\nthreading = \"always\"\n";

// OMP_NUM_THREADS of the child processes started from here.
struct Threads {
  explicit Threads(int n) { ::setenv("OMP_NUM_THREADS", std::to_string(n).c_str(), 1); }
  ~Threads() { ::unsetenv("OMP_NUM_THREADS"); }
};

std::string abs_data(std::string t) {
  const std::string mats = "data/materials/table1.toml";
  const auto at = t.find(mats);
  if (at != std::string::npos) t.replace(at, mats.size(), std::string(DEBRIS_SOURCE_DIR) + "/" + mats);
  return t;
}

std::string dem_scene() {
  std::string t = slurp(fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/granular_collapse.toml");
  replace(t, "n_unbreakable = 3000", "n_unbreakable = 400");
  replace(t, "end = 2.0", "end = 0.3");
  replace(t, "interval = 0.005", "interval = 0.01");
  replace(t, "frame_interval = 0.25", "frame_interval = 1.0");
  return abs_data(t) + kThreaded;
}

std::string free_surface_scene() {
  return "[scene]\nname = \"fs_threads\"\n[domain]\nsize = [0.8, 0.1, 0.4]\ndx = 0.02\nslope_deg = 35.0\n"
         "periodic = { y = true }\n"
         "[effects]\nfluid = true\nfree_surface = true\nturbulence = \"smagorinsky\"\n"
         "[fluid]\ndensity = 1000.0\nviscosity = 1.0e-3\n[[fluid.liquid]]\nmin = [0.0, 0.0, 0.0]\nmax = [0.3, 0.1, 0.2]\n"
         "[time]\nend = 0.3\nmax_velocity = 6.0\nlattice_velocity = 0.1\n[output]\ninterval = 0.005\n" +
         kThreaded;
}

// The miniature slope impact, shortened, with spheres weak enough to break before t = 0.15 s.
std::string mini_scene(const std::string& end) {
  std::string t = slurp(fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/slope_impact_mini.toml");
  replace(t, "end = 1.6", "end = " + end);
  replace(t, "crushing_strength = 1.0e4", "crushing_strength = 2.0e2");
  replace(t, "frame_interval = 0.4", "frame_interval = 1.0");
  return abs_data(t) + kThreaded;
}

void expect_threaded_resume(const std::string& name, const std::string& scene, const std::string& stop_at) {
  if (omp_get_num_procs() < 2) GTEST_SKIP() << "needs 2 cores";
  Threads two(2);
  const auto dir = fresh_dir(name);
  ASSERT_NO_FATAL_FAILURE(full_and_resumed(dir, scene, stop_at));
  EXPECT_EQ(difference(dir / "full/series.h5", dir / "half/series.h5"), "");
  EXPECT_NE(slurp(dir / "full.log").find("threads: 2"), std::string::npos) << "the run did not use 2 threads:\n"
                                                                            << slurp(dir / "full.log");
  fs::remove_all(dir);
}

int slope_impact(const std::string& args, const fs::path& log) {
  const int st = std::system((std::string(SLOPE_IMPACT_EXE) + " " + args + " > " + log.string() + " 2>&1").c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

struct Invariants {
  double mass = 0, volume = 0, fines = 0, broken = 0;
};

Invariants invariants_of(const fs::path& series) {
  const auto me = io::read_column(series.string(), "mass_error"), sv = io::read_column(series.string(), "solid_volume"),
             bv = io::read_column(series.string(), "broken_volume"), fv = io::read_column(series.string(), "fines_volume");
  Invariants w;
  if (me.empty()) return {1e300, 1e300, 1e300, 0};
  const double v0 = sv.front() + bv.front();
  for (std::size_t k = 0; k < me.size(); ++k) {
    w.mass = std::max(w.mass, std::fabs(me[k]));
    w.volume = std::max(w.volume, std::fabs(sv[k] + bv[k] - v0) / v0);
    w.fines = std::max(w.fines, std::fabs(fv[k] - bv[k]) / v0);
  }
  w.broken = bv.back();
  return w;
}

}  // namespace

TEST(ThreadedRuns, DemCollapseResumedOnTwoThreadsIsBitForBit) {
  expect_threaded_resume("threads_dem", dem_scene(), "0.15");
}

TEST(ThreadedRuns, FreeSurfaceDamBreakResumedOnTwoThreadsIsBitForBit) {
  expect_threaded_resume("threads_fs", free_surface_scene(), "0.15");
}

TEST(ThreadedRuns, CoupledMiniatureResumedOnTwoThreadsIsBitForBit) {
  expect_threaded_resume("threads_coupled", mini_scene("0.3") + "\n[checkpoint]\ninterval = 0.25\n", "0.15");
}

// The same with the drag closure of unresolved spheres (the main job's coupling.drag): its weights are
// formed from the present state alone, so a resumed run has nothing to restore.
TEST(ThreadedRuns, CoupledMiniatureWithDragClosureResumedOnTwoThreadsIsBitForBit) {
  std::string t = mini_scene("0.3");
  replace(t, "[coupling]\nsubcells = 3\n", "[coupling]\nsubcells = 3\ndrag = \"di_felice\"\n");
  ASSERT_NE(t.find("di_felice"), std::string::npos);
  expect_threaded_resume("threads_closure", t + "\n[checkpoint]\ninterval = 0.25\n", "0.15");
}

TEST(ThreadedRuns, CoupledMiniatureOnOneAndTwoThreadsGivesTheSameBitsAndKeepsItsInvariants) {
  if (omp_get_num_procs() < 2) GTEST_SKIP() << "needs 2 cores";
  const auto dir = fresh_dir("threads_mini");
  std::ofstream(dir / "scene.toml") << mini_scene("0.4");
  Invariants w[2];
  for (int n = 1; n <= 2; ++n) {
    Threads t(n);
    std::string tag = "t";  // (not "t" + to_string(n): GCC 12's -Wrestrict false positive, bug 105329)
    tag += std::to_string(n);
    const fs::path out = dir / tag, log = dir / (tag + ".log");
    ASSERT_EQ(slope_impact("--scene " + (dir / "scene.toml").string() + " --out " + out.string() + " --no-plots --no-frames", log), 0)
        << slurp(log);
    w[n - 1] = invariants_of(out / "series.h5");
    std::printf("[threads] mini on %d thread(s): broken volume %.3e m^3; worst |mass error| %.2e, solid+broken %.2e, "
                "fines - broken %.2e\n", n, w[n - 1].broken, w[n - 1].mass, w[n - 1].volume, w[n - 1].fines);
  }
  for (const auto& x : w) {
    EXPECT_GT(x.broken, 0.0) << "spheres must break for the fines to be tested";
    EXPECT_LT(x.mass, 1e-12);    // exchanges antisymmetric, conversions move mass: round-off only
    EXPECT_LT(x.volume, 1e-12);  // a broken sphere's volume leaves the DEM whole
    EXPECT_LT(x.fines, 1e-12);   // ... and enters the fluid whole (transport conserves it)
  }
  EXPECT_EQ(difference(dir / "t1" / "series.h5", dir / "t2" / "series.h5"), "") << "1 and 2 threads";
  fs::remove_all(dir);
}

// The main job's scene (data/scenes/slope_impact.toml, case 6, grain scale 2, dx = 1 cm) at its
// real size: 3,407 spheres from the cached packing, the release box's ~80 k active cells, so that
// with the default thresholds the free surface, the coverage and the fines run threaded on 2 threads.
TEST(ThreadedRuns, MainJobAtItsRealSizeKeepsItsInvariants) {
  if (omp_get_num_procs() < 2) GTEST_SKIP() << "needs 2 cores";
  Threads two(2);
  const auto dir = fresh_dir("threads_main");
  const fs::path log = dir / "run.log";
  const std::string scene = std::string(DEBRIS_SOURCE_DIR) + "/data/scenes/slope_impact.toml";
  ASSERT_EQ(slope_impact("--scene " + scene + " --case 6 --grain-scale 2 --end 0.05 --no-plots --no-frames --out " +
                             (dir / "run").string(), log), 0)
      << slurp(log);
  const Invariants w = invariants_of(dir / "run" / "series.h5");
  const auto t = io::read_column((dir / "run" / "series.h5").string(), "time");
  std::printf("[threads] main job, %zu records to t = %.4f s: worst |mass error| %.2e, solid+broken %.2e, fines - broken %.2e\n",
              t.size(), t.empty() ? 0.0 : t.back(), w.mass, w.volume, w.fines);
  EXPECT_GE(t.size(), 2u);
  EXPECT_LT(w.mass, 1e-12);
  EXPECT_LT(w.volume, 1e-12);
  EXPECT_LT(w.fines, 1e-12);
  const std::string text = slurp(log);
  EXPECT_NE(text.find("503 unbreakable + 2904 breakable"), std::string::npos) << "not the main job's 3,407 spheres:\n" << text;
  fs::remove_all(dir);
}
