// slope_impact checkpoints (issue 25, item 5): the coupled miniature (free surface, PSM, sub-cycled
// DEM, breakage, fines) run whole against stopped (--stop-at, or SIGTERM at an unknown moment) and
// resumed with `slope_impact --resume DIR`. The series (every column but wall_time), the summary
// (every figure but the wall-clock times) and the frame files are those of the run never stopped.
// (tests/reliability/simulate_runs.hpp's helpers, with SIMULATE_EXE set to slope_impact.)
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <sstream>
#include <thread>

#include "io/checkpoint.hpp"
#include "tests/reliability/simulate_runs.hpp"

using namespace resume_test;

namespace {

const std::string kScene = std::string(DEBRIS_SOURCE_DIR) + "/data/scenes/slope_impact_mini.toml";

std::vector<std::string> case_args(const fs::path& out) {
  return {"--scene", kScene, "--end", "0.3", "--out", out.string(), "--no-plots"};
}

// summary.csv without its wall-clock columns (wall_time_s, stage_*_s)
std::string summary_without_wall_time(const fs::path& p) {
  std::stringstream in(slurp(p));
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  auto split = [](const std::string& s) {
    std::vector<std::string> v;
    std::stringstream ss(s);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(c);
    return v;
  };
  const auto h = split(header), r = split(row);
  std::string out;
  for (std::size_t k = 0; k < h.size() && k < r.size(); ++k)
    if (h[k] != "wall_time_s" && h[k].rfind("stage_", 0) != 0) out += h[k] + "=" + r[k] + "\n";  // wall-clock figures
  return out;
}

std::vector<std::string> frame_files(const fs::path& dir) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(dir / "frames")) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

void expect_same_outputs(const fs::path& full, const fs::path& resumed) {
  EXPECT_EQ(difference(full / "series.h5", resumed / "series.h5"), "");
  EXPECT_EQ(fs::exists(full / "probes.h5"), fs::exists(resumed / "probes.h5"));
  if (fs::exists(full / "probes.h5")) {  // the gauges on their own clock (output.probe_interval)
    EXPECT_EQ(difference(full / "probes.h5", resumed / "probes.h5"), "");
    EXPECT_EQ(slurp(full / "probes.csv"), slurp(resumed / "probes.csv"));
  }
  const std::string a = summary_without_wall_time(full / "summary.csv"), b = summary_without_wall_time(resumed / "summary.csv");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_EQ(frame_files(full), frame_files(resumed));
  EXPECT_FALSE(fs::exists(resumed / "checkpoints")) << "a finished case keeps no checkpoint";
}

const fs::path& full_run() {
  static const fs::path dir = [] {
    const fs::path d = fresh_dir("slope_resume_full");
    EXPECT_EQ(run(case_args(d / "out"), d / "full.log"), 0) << slurp(d / "full.log");
    return d;
  }();
  return dir;
}

}  // namespace

TEST(SlopeResume, StoppedAtAGivenTimeAndResumedIsBitForBit) {
  const fs::path dir = fresh_dir("slope_resume_stop");
  auto args = case_args(dir / "out");
  args.insert(args.end(), {"--stop-at", "0.15"});
  ASSERT_EQ(run(args, dir / "half.log"), 130) << slurp(dir / "half.log");
  EXPECT_NE(slurp(dir / "half.log").find("resume with: slope_impact --resume " + (dir / "out").string()), std::string::npos)
      << slurp(dir / "half.log");
  EXPECT_EQ(io::list_checkpoints((dir / "out/checkpoints").string()).size(), 1u);
  EXPECT_FALSE(fs::exists(dir / "out/summary.csv"));
  ASSERT_EQ(run({"--resume", (dir / "out").string()}, dir / "resume.log"), 0) << slurp(dir / "resume.log");
  EXPECT_NE(slurp(dir / "resume.log").find("resuming from"), std::string::npos);
  expect_same_outputs(full_run() / "out", dir / "out");
  // a resume with other options is refused, naming them, and changes nothing
  ASSERT_EQ(run({"--scene", kScene, "--end", "0.2", "--out", (dir / "out").string(), "--resume"}, dir / "other.log"), 2);
  EXPECT_NE(slurp(dir / "other.log").find("started with other options"), std::string::npos) << slurp(dir / "other.log");
  expect_same_outputs(full_run() / "out", dir / "out");
  fs::remove_all(dir);
}

TEST(SlopeResume, SigtermWritesACheckpointAndTheResumedRunIsBitForBit) {
  const fs::path dir = fresh_dir("slope_resume_term");
  const pid_t pid = spawn(case_args(dir / "out"), dir / "run.log");
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  while (!(fs::exists(dir / "out/particles_0002.h5", ec) || std::chrono::steady_clock::now() - t0 > std::chrono::seconds(60)))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ::kill(pid, SIGTERM);
  const int rc = wait_exit(pid);
  if (rc == 0) GTEST_SKIP() << "the run finished before the signal reached it";
  ASSERT_EQ(rc, 130) << slurp(dir / "run.log");
  EXPECT_NE(slurp(dir / "run.log").find("SIGTERM"), std::string::npos);
  ASSERT_EQ(run({"--resume", (dir / "out").string()}, dir / "resume.log"), 0) << slurp(dir / "resume.log");
  expect_same_outputs(full_run() / "out", dir / "out");
  fs::remove_all(dir);
}

// The dry granular collapse (400 spheres) loads the barrier from 0.94 s: stopped at 1.1023 s, mid
// impact and between two records, the resumed run must carry the last record's time and barrier
// impulse (the solid load is the impulse's rate between records) to write the same load.
TEST(SlopeResume, DryCollapseStoppedMidImpactBetweenRecordsIsBitForBit) {
  const fs::path dir = fresh_dir("slope_resume_dry");
  std::string t = slurp(fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/granular_collapse.toml");
  replace(t, "n_unbreakable = 3000", "n_unbreakable = 400");
  replace(t, "data/materials/table1.toml", std::string(DEBRIS_SOURCE_DIR) + "/data/materials/table1.toml");
  std::ofstream(dir / "dry.toml") << t;
  auto args = [&](const fs::path& out) {
    return std::vector<std::string>{"--scene", (dir / "dry.toml").string(), "--end", "1.3", "--out", out.string(), "--no-plots"};
  };
  ASSERT_EQ(run(args(dir / "full"), dir / "full.log"), 0) << slurp(dir / "full.log");
  auto half = args(dir / "half");
  half.insert(half.end(), {"--stop-at", "1.1023"});
  ASSERT_EQ(run(half, dir / "half.log"), 130) << slurp(dir / "half.log");
  ASSERT_EQ(run({"--resume", (dir / "half").string()}, dir / "resume.log"), 0) << slurp(dir / "resume.log");
  expect_same_outputs(dir / "full", dir / "half");
  const auto fs_after = io::read_column((dir / "half/series.h5").string(), "force_solid");
  double peak = 0.0;
  for (double f : fs_after) peak = std::max(peak, f);
  EXPECT_GT(peak, 100.0) << "the barrier must be loaded around the stop for this test to mean anything";
  fs::remove_all(dir);
}

TEST(SlopeResume, ResumeOfADirectoryWithoutARunIsRefused) {
  const fs::path dir = fresh_dir("slope_resume_none");
  ASSERT_EQ(run({"--resume", (dir / "nothing").string()}, dir / "log"), 2);
  EXPECT_NE(slurp(dir / "log").find("command.txt is missing"), std::string::npos) << slurp(dir / "log");
  fs::remove_all(dir);
}
