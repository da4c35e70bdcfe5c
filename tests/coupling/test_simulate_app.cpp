// The simulate app end to end: a valid scene runs and its outputs reopen; a bad scene exits 2 and
// writes nothing; an existing output directory is not overwritten without --force.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/time_series.hpp"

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
