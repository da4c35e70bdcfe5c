// Exact resume through `simulate` (issue 9): a run stopped half-way (--stop-at, SIGTERM or SIGKILL)
// and resumed with --resume writes the same series.h5 as a run that was never stopped, bit for bit
// (every dataset but wall_time), for a DEM-only, a plain-fluid and a free-surface scene. Also: the
// particle-overlap watchdog and its diagnostic checkpoint, a full disk while checkpointing, resume
// without checkpoint.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <thread>

#include "io/checkpoint.hpp"
#include "simulate_runs.hpp"

using namespace resume_test;

namespace {

// The granular collapse with 400 spheres, `end` s long (about 3 s of wall time per simulated s).
std::string dem_scene(const std::string& end, const std::string& extra = "") {
  std::string t = slurp(fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/granular_collapse.toml");
  replace(t, "n_unbreakable = 3000", "n_unbreakable = 400");
  replace(t, "end = 2.0", "end = " + end);
  replace(t, "interval = 0.005", "interval = 0.01");
  replace(t, "frame_interval = 0.25", "frame_interval = 0.1");
  replace(t, "data/materials/table1.toml", std::string(DEBRIS_SOURCE_DIR) + "/data/materials/table1.toml");
  return t + extra;
}

// The demo channel on 8 x 8 x 20 cells, `end` s long.
std::string fluid_scene(const std::string& end, const std::string& extra = "") {
  std::string t = slurp(fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/demo_inclined_channel.toml");
  replace(t, "size = [0.02, 0.02, 0.05]", "size = [0.01, 0.01, 0.025]");
  replace(t, "end = 4.0", "end = " + end);
  replace(t, "interval = 0.02", "interval = 0.005");
  return t + extra;
}

// A small water dam break on the free surface (Smagorinsky), 40 x 5 x 20 cells, `end` s long.
std::string free_surface_scene(const std::string& end) {
  return "[scene]\nname = \"fs_resume\"\n[domain]\nsize = [0.8, 0.1, 0.4]\ndx = 0.02\nslope_deg = 35.0\n"
         "[effects]\nfluid = true\nfree_surface = true\nturbulence = \"smagorinsky\"\n"
         "[fluid]\ndensity = 1000.0\nviscosity = 1.0e-3\n[[fluid.liquid]]\nmin = [0.0, 0.0, 0.0]\nmax = [0.3, 0.1, 0.2]\n"
         "[time]\nend = " + end + "\nmax_velocity = 6.0\nlattice_velocity = 0.1\n[output]\ninterval = 0.005\n";
}

}  // namespace

TEST(Resume, DemOnlyRunResumedHalfWayIsBitForBit) {
  const auto dir = fresh_dir("dem");
  ASSERT_NO_FATAL_FAILURE(full_and_resumed(dir, dem_scene("0.4"), "0.2"));
  EXPECT_EQ(difference(dir / "full/series.h5", dir / "half/series.h5"), "");
  int frames = 0;
  for (const auto& e : fs::directory_iterator(dir / "full"))
    if (e.path().filename().string().rfind("particles_", 0) == 0) {
      EXPECT_EQ(difference(e.path(), dir / "half" / e.path().filename()), "") << e.path();
      ++frames;
    }
  EXPECT_EQ(frames, 5);  // t = 0, 0.1, ..., 0.4: frames after the checkpoint are written by the resumed run
  fs::remove_all(dir);
}

TEST(Resume, PlainFluidRunResumedHalfWayIsBitForBitAndKeepsTwoCheckpoints) {
  const auto dir = fresh_dir("fluid");
  ASSERT_NO_FATAL_FAILURE(full_and_resumed(dir, fluid_scene("0.04", "\n[checkpoint]\ninterval = 0.015\n"), "0.02"));
  EXPECT_EQ(difference(dir / "full/series.h5", dir / "half/series.h5"), "");
  EXPECT_EQ(difference(dir / "full/profile.h5", dir / "half/profile.h5"), "");
  EXPECT_EQ(io::list_checkpoints((dir / "full/checkpoints").string()).size(), 2u);
  EXPECT_EQ(io::list_checkpoints((dir / "half/checkpoints").string()).size(), 2u);
  fs::remove_all(dir);
}

TEST(Resume, FreeSurfaceRunResumedHalfWayIsBitForBit) {
  const auto dir = fresh_dir("free_surface");
  ASSERT_NO_FATAL_FAILURE(full_and_resumed(dir, free_surface_scene("0.2"), "0.1"));
  EXPECT_EQ(difference(dir / "full/series.h5", dir / "half/series.h5"), "");
  fs::remove_all(dir);
}

TEST(Resume, RunKilledWithSigkillResumesFromItsLastCheckpoint) {
  const auto dir = fresh_dir("sigkill");
  std::ofstream(dir / "g.toml") << dem_scene("1.0", "\n[checkpoint]\ninterval = 0.1\n");
  const std::string scene = (dir / "g.toml").string();
  ASSERT_EQ(run({"--scene", scene, "--out", out_arg(dir / "full"), "--no-plots"}, dir / "full.log"), 0) << slurp(dir / "full.log");
  const pid_t pid = spawn({"--scene", scene, "--out", out_arg(dir / "killed"), "--no-plots"}, dir / "killed.log");
  const auto t0 = std::chrono::steady_clock::now();
  while (io::list_checkpoints((dir / "killed/checkpoints").string()).size() < 2 &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid, SIGKILL);
  ASSERT_EQ(wait_exit(pid), -SIGKILL) << "the run ended before it could be killed: " << slurp(dir / "killed.log");
  ASSERT_EQ(run({"--resume", out_arg(dir / "killed"), "--no-plots"}, dir / "resume.log"), 0) << slurp(dir / "resume.log");
  EXPECT_NE(slurp(dir / "resume.log").find("resuming from"), std::string::npos);
  EXPECT_EQ(difference(dir / "full/series.h5", dir / "killed/series.h5"), "");
  fs::remove_all(dir);
}

TEST(Resume, SigtermWritesACheckpointAndSaysHowToResume) {
  const auto dir = fresh_dir("sigterm");
  std::ofstream(dir / "f.toml") << fluid_scene("20.0");
  const pid_t pid = spawn({"--scene", (dir / "f.toml").string(), "--out", out_arg(dir / "out"), "--no-plots"}, dir / "run.log");
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  while (!(fs::exists(dir / "out/series.h5", ec) && std::chrono::steady_clock::now() - t0 > std::chrono::milliseconds(500)))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ::kill(pid, SIGTERM);
  ASSERT_EQ(wait_exit(pid), 130) << slurp(dir / "run.log");
  const std::string log = slurp(dir / "run.log");
  EXPECT_NE(log.find("resume with: simulate --resume " + (dir / "out").string()), std::string::npos) << log;
  const auto ck = io::list_checkpoints((dir / "out/checkpoints").string());
  ASSERT_EQ(ck.size(), 1u) << log;
  io::CheckpointReader r(ck[0]);
  const double t_stop = r.value<double>("run/time");
  EXPECT_GT(t_stop, 0.0);
  // The resumed run goes on from there (a short stretch: --stop-at)
  ASSERT_EQ(run({"--resume", out_arg(dir / "out"), "--no-plots", "--stop-at", std::to_string(t_stop + 0.01)}, dir / "again.log"), 130)
      << slurp(dir / "again.log");
  const auto t = io::read_column((dir / "out/series.h5").string(), "time");
  ASSERT_FALSE(t.empty());
  EXPECT_GT(t.back(), t_stop);
  fs::remove_all(dir);
}

TEST(Resume, OverlapWatchdogStopsTheRunWithADiagnosticCheckpoint) {
  const auto dir = fresh_dir("overlap");
  std::string soft = dem_scene("0.5");
  replace(soft, "young_scale = 1e-3", "young_scale = 1e-8");  // far too soft: spheres sink into the bed
  std::ofstream(dir / "soft.toml") << soft;
  ASSERT_EQ(run({"--scene", (dir / "soft.toml").string(), "--out", out_arg(dir / "out"), "--no-plots"}, dir / "run.log"), 3);
  const std::string log = slurp(dir / "run.log");
  for (const char* s : {"watchdog: step ", "particle id ", "of the radius", "max_overlap = 0.25", "young_scale"})
    EXPECT_NE(log.find(s), std::string::npos) << s << " missing in: " << log;
  std::string diag;
  for (const auto& e : fs::directory_iterator(dir / "out"))
    if (e.path().filename().string().rfind("diagnostic_step_", 0) == 0) diag = e.path().string();
  ASSERT_FALSE(diag.empty()) << log;
  io::CheckpointReader r(diag);
  EXPECT_GT(r.size("dem/particles/x"), 0u);
  EXPECT_TRUE(io::list_checkpoints((dir / "out/checkpoints").string()).empty()) << "a diagnostic file is not for resuming";
  fs::remove_all(dir);
}

TEST(Resume, FullDiskWhileCheckpointingIsAClearError) {
  const auto dir = fresh_dir("disk");
  std::ofstream(dir / "f.toml") << fluid_scene("0.04", "\n[checkpoint]\ninterval = 0.01\n");
  // 192 KiB: the series fits, a checkpoint (about 0.5 MB of populations) does not
  const std::string cmd = "bash -c 'ulimit -f 192; exec " + std::string(SIMULATE_EXE) + " --scene " + (dir / "f.toml").string() +
                          " --out " + (dir / "out").string() + " --no-plots' > " + (dir / "log").string() + " 2>&1";
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st)) << slurp(dir / "log");
  EXPECT_EQ(WEXITSTATUS(st), 4) << slurp(dir / "log");
  const std::string log = slurp(dir / "log");
  EXPECT_NE(log.find("checkpoint"), std::string::npos) << log;
  EXPECT_NE(log.find("disk full"), std::string::npos) << log;
  for (const auto& e : fs::directory_iterator(dir / "out/checkpoints")) ADD_FAILURE() << "left behind: " << e.path();
  EXPECT_FALSE(io::read_column((dir / "out/series.h5").string(), "time").empty());
  fs::remove_all(dir);
}

TEST(Resume, ResumeWithoutACheckpointIsRefused) {
  const auto dir = fresh_dir("none");
  fs::create_directories(dir / "out");
  EXPECT_EQ(run({"--resume", out_arg(dir / "out"), "--no-plots"}, dir / "log"), 2);
  EXPECT_NE(slurp(dir / "log").find("no complete checkpoint"), std::string::npos) << slurp(dir / "log");
  fs::remove_all(dir);
}
