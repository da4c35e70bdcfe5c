// The simulate app end to end: a valid scene runs and its outputs reopen; a bad scene exits 2 and
// writes nothing; an existing output directory is not overwritten without --force.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/time_series.hpp"
#include "io/vdb_frames.hpp"

namespace fs = std::filesystem;

namespace {
int run(const std::string& args) {
  const int st = std::system((std::string(SIMULATE_EXE) + " " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}
fs::path tmpdir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("debris_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}
}  // namespace

TEST(SimulateApp, BadSceneExitsTwoAndWritesNothing) {
  const auto dir = tmpdir("bad");
  fs::create_directories(dir);
  const auto scene = dir / "bad.toml";
  std::ofstream(scene) << "[scene]\nname = \"x\"\n[domain]\nsize = [0.1, 0.1, 0.1]\ndx = -1\n";
  const auto out = dir / "out";
  EXPECT_EQ(run("--scene " + scene.string() + " --out " + out.string() + " --no-plots"), 2);
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

TEST(SimulateApp, RunsDemoAndRefusesToOverwrite) {
  const auto dir = tmpdir("demo");
  const auto src = fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/demo_inclined_channel.toml";
  // A shorter copy of the demo: same physics, 0.4 s.
  fs::create_directories(dir);
  std::ifstream in(src);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  text.replace(text.find("end = 4.0"), 9, "end = 0.4");
  std::ofstream(dir / "short.toml") << text;
  const auto out = dir / "out";
  ASSERT_EQ(run("--scene " + (dir / "short.toml").string() + " --out " + out.string() + " --no-plots"), 0);
  const auto t = io::read_column((out / "series.h5").string(), "time");
  ASSERT_GE(t.size(), 10u);
  EXPECT_NEAR(t.back(), 0.4, 1e-3);
  EXPECT_EQ(io::read_unit((out / "series.h5").string(), "force_bed_x"), "N");
  const auto err = io::read_column((out / "series.h5").string(), "mass_error");
  for (double e : err) EXPECT_LT(std::fabs(e), 1e-12);
  // The bed carries the driving weight along the slope once the flow is steady-ish: positive x force.
  const auto fb = io::read_column((out / "series.h5").string(), "force_bed_x");
  EXPECT_GT(fb.back(), 0.0);
  EXPECT_TRUE(fs::exists(out / "profile.h5"));
  // Second run into the same directory: refused without --force, accepted with it.
  EXPECT_EQ(run("--scene " + (dir / "short.toml").string() + " --out " + out.string() + " --no-plots"), 2);
  EXPECT_EQ(run("--scene " + (dir / "short.toml").string() + " --out " + out.string() + " --no-plots --force"), 0);
  fs::remove_all(dir);
}

TEST(SimulateApp, DryGranularCollapseLoadsTheBarrierOnlyAfterArrival) {
  const auto dir = tmpdir("granular");
  fs::create_directories(dir);
  std::ifstream in(fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/granular_collapse.toml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  auto sub = [&](const std::string& a, const std::string& b) { text.replace(text.find(a), a.size(), b); };
  sub("n_unbreakable = 3000", "n_unbreakable = 400");
  sub("end = 2.0", "end = 3.5");  // at rest by 3.0-3.5 s (kinetic energy 1e-7 J and less); at 2.5 s a
                                  // realisation may still be settling (0.009 J: load 4-20% off)
  sub("data/materials/table1.toml", std::string(DEBRIS_SOURCE_DIR) + "/data/materials/table1.toml");
  std::ofstream(dir / "mini.toml") << text;
  const auto out = dir / "out";
  ASSERT_EQ(run("--scene " + (dir / "mini.toml").string() + " --out " + out.string() + " --no-plots"), 0);
  const auto h5 = (out / "series.h5").string();
  const auto t = io::read_column(h5, "time"), front = io::read_column(h5, "front_x");
  const auto fb = io::read_column(h5, "solid_force_barrier_x"), vol = io::read_column(h5, "solid_volume");
  const double d = 0.02, xb = 2.0;
  bool arrived = false;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (front[i] + 0.5 * d < xb - 1e-6) {
      EXPECT_EQ(fb[i], 0.0) << "barrier loaded before the front at t = " << t[i];
    }
    if (fb[i] > 0) arrived = true;
    EXPECT_NEAR(vol[i], vol[0], 1e-12 * vol[0]);  // no breakage: solid volume constant
  }
  EXPECT_TRUE(arrived);
  // At rest at the end, the walls carry the weight: sum of wall forces = m g (static balance; at
  // rest it holds to 1e-4 and better, the 1% allows for the last record's mean over its interval).
  const double m = 400 * 2500.0 * M_PI / 6.0 * d * d * d, g = 9.81, th = 35.0 * M_PI / 180.0;
  double fx = 0, fz = 0;
  for (const char* w : {"bed", "side_left", "side_right", "back", "end", "lid", "gate", "barrier"}) {
    fx += io::read_column(h5, std::string("solid_force_") + w + "_x").back();
    fz += io::read_column(h5, std::string("solid_force_") + w + "_z").back();
  }
  EXPECT_NEAR(fx / (m * g * std::sin(th)), 1.0, 0.01);
  EXPECT_NEAR(fz / (-m * g * std::cos(th)), 1.0, 0.01);
  EXPECT_TRUE(fs::exists(out / "particles_0000.h5"));
  fs::remove_all(dir);
}

TEST(SimulateApp, FullDiskAndUnwritableDirectoryAreClearErrors) {
  const auto dir = tmpdir("disk");
  fs::create_directories(dir);
  const auto scene = (fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/demo_inclined_channel.toml").string();
  // A 64 KiB file-size limit: the series outgrows it during the run.
  const std::string cmd = "bash -c 'ulimit -f 64; " + std::string(SIMULATE_EXE) + " --scene " + scene + " --out " +
                          (dir / "out").string() + " --no-plots' > " + (dir / "log").string() + " 2>&1";
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 4);
  std::ifstream log(dir / "log");
  const std::string text((std::istreambuf_iterator<char>(log)), {});
  EXPECT_NE(text.find("output error"), std::string::npos) << text;
  EXPECT_NE(text.find("disk full"), std::string::npos) << text;
  // An output directory that cannot be created: exit 2, nothing written.
  EXPECT_EQ(run("--scene " + scene + " --out /proc/debris_cannot_be_here --no-plots"), 2);
  fs::remove_all(dir);
}

TEST(SimulateApp, SigtermStopsCleanlyWithCompleteOutputs) {
  const auto dir = tmpdir("sigterm");
  const auto scene = (fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/demo_inclined_channel.toml").string();
  const auto out = dir / "out";
  const std::string cmd = "bash -c '" + std::string(SIMULATE_EXE) + " --scene " + scene + " --out " + out.string() +
                          " --no-plots > /dev/null 2>&1 & pid=$!; sleep 2; kill -TERM $pid; wait $pid; exit $?'";
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 130);
  const auto t = io::read_column((out / "series.h5").string(), "time");
  ASSERT_GE(t.size(), 2u);
  EXPECT_LT(t.back(), 4.0);  // stopped before the end
  EXPECT_TRUE(fs::exists(out / "scene.toml"));
  fs::remove_all(dir);
}

TEST(SimulateApp, BinghamChannelRunsThroughTheRheologyEffect) {
  // The demo channel with a Bingham fluid (yield stress 20 Pa): an unyielded plug forms in the
  // middle, whose cells the series counts (tau_capped > 0), and the run stays finite.
  const auto dir = tmpdir("bingham");
  fs::create_directories(dir);
  std::ifstream in(fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/demo_inclined_channel.toml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  text.replace(text.find("end = 4.0"), 9, "end = 0.2");
  text.replace(text.find("fluid = true"), 12, "fluid = true\nrheology = \"bingham\"");
  text += "\n[rheology]\nyield_stress = 20.0\nplastic_viscosity = 1.0\n";
  std::ofstream(dir / "bingham.toml") << text;
  const auto out = dir / "out";
  ASSERT_EQ(run("--scene " + (dir / "bingham.toml").string() + " --out " + out.string() + " --no-plots"), 0);
  const auto capped = io::read_column((out / "series.h5").string(), "tau_capped");
  EXPECT_GT(capped.back(), 0.0);
  const auto err = io::read_column((out / "series.h5").string(), "mass_error");
  EXPECT_LT(std::fabs(err.back()), 1e-12);
  fs::remove_all(dir);
}

TEST(SimulateApp, FreeSurfaceRunWritesVdbFramesThatReadBack) {
  const auto dir = tmpdir("water");
  fs::create_directories(dir);
  std::ifstream in(fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/water_dam_break_channel.toml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  text.replace(text.find("end = 1.5"), 9, "end = 0.2");
  std::ofstream(dir / "water.toml") << text;
  const auto out = dir / "out";
  ASSERT_EQ(run("--scene " + (dir / "water.toml").string() + " --out " + out.string() + " --no-plots"), 0);
  const auto h5 = (out / "series.h5").string();
  for (double e : io::read_column(h5, "mass_error")) EXPECT_LT(std::fabs(e), 1e-12);  // mass to round-off
  const auto front = io::read_column(h5, "front_x_liquid");
  EXPECT_GT(front.back(), front.front() + 0.05);  // the water has started down the slope
  // 0.5 x 0.4 x 0.4 m of water at dx = 2 cm: 25 x 20 x 20 = 10000 liquid cells at t = 0.
  const auto f0 = io::read_vdb_frame((out / "frames/fluid_0000.vdb").string());
  EXPECT_EQ(f0.voxels.size(), 10000u);
  ASSERT_FALSE(f0.scalars.empty());
  for (const auto& g : f0.scalars) {
    if (g.name != "fill") continue;
    for (float v : g.values) EXPECT_TRUE(v >= 0.0f && v <= 1.0f);
  }
  EXPECT_TRUE(fs::exists(out / "frames/fluid_0001.vdb"));
  fs::remove_all(dir);
}

TEST(SimulateApp, WatchdogsStopTheRunWithWhereAndWhy) {
  const auto dir = tmpdir("watchdog");
  fs::create_directories(dir);
  std::ifstream in(fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/demo_inclined_channel.toml");
  const std::string base((std::istreambuf_iterator<char>(in)), {});
  auto run_logged = [&](const std::string& text, const std::string& name) {
    std::ofstream(dir / (name + ".toml")) << text;
    const std::string cmd = std::string(SIMULATE_EXE) + " --scene " + (dir / (name + ".toml")).string() + " --out " +
                            (dir / name).string() + " --no-plots > " + (dir / (name + ".log")).string() + " 2>&1";
    const int st = std::system(cmd.c_str());
    std::ifstream log(dir / (name + ".log"));
    return std::make_pair(WIFEXITED(st) ? WEXITSTATUS(st) : -1, std::string((std::istreambuf_iterator<char>(log)), {}));
  };
  // Mass drift: a bound below round-off trips on the first records.
  auto [st1, log1] = run_logged(base + "\n[watchdog]\nmax_mass_drift = 1e-18\n", "drift");
  EXPECT_EQ(st1, 3) << log1;
  EXPECT_NE(log1.find("mass drifted"), std::string::npos) << log1;
  EXPECT_NE(log1.find("step"), std::string::npos) << log1;
  // Tau clamp share: a Bingham fluid whose sheared cells want tau below a raised tau_min.
  std::string bing = base;
  bing.replace(bing.find("fluid = true"), 12, "fluid = true\nrheology = \"bingham\"");
  bing.replace(bing.find("end = 4.0"), 9, "end = 0.3");
  bing += "\n[rheology]\nyield_stress = 20.0\nplastic_viscosity = 1.0\ntau_min = 0.9\n[watchdog]\nmax_clamped_share = 0.05\n";
  auto [st2, log2] = run_logged(bing, "clamp");
  EXPECT_EQ(st2, 3) << log2;
  EXPECT_NE(log2.find("tau was clamped"), std::string::npos) << log2;
  // Speed limit: a fluid far faster than the scene expected.
  std::string fast = base;
  fast.replace(fast.find("max_velocity = 0.7"), 18, "max_velocity = 0.05");
  fast.replace(fast.find("lattice_velocity = 0.05"), 23, "lattice_velocity = 0.03");
  auto [st3, log3] = run_logged(fast, "fast");
  EXPECT_EQ(st3, 3) << log3;
  EXPECT_NE(log3.find("lattice speed > 0.3"), std::string::npos) << log3;
  EXPECT_NE(log3.find("cell ("), std::string::npos) << log3;
  fs::remove_all(dir);
}
