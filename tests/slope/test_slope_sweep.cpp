// The ensemble sweep of slope_impact (apps/slope_impact/ensemble.hpp; issue 24): a miniature of the
// study, cases 2 and 6 of the default scene with two packings each (coarse grained x4, dx 4 cm,
// 0.3 s: the machinery, not a result). Checks: one directory per realisation with its own seed;
// the sweep summary's means and standard errors against the realisations' own figures; the plots;
// a resume that reruns only the realisation whose summary is missing and reproduces the summary;
// and the trend miniature (case 6 ahead of case 2, by the ensembles' standard errors).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "sweep_csv.hpp"

namespace fs = std::filesystem;

namespace {

using sweepcsv::Csv;
using sweepcsv::read_csv;
using sweepcsv::slurp;

int run(const std::string& args, const fs::path& log) {
  const int st = std::system((std::string(SLOPE_IMPACT_EXE) + " " + args + " > " + log.string() + " 2>&1").c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// A fresh directory holding scene.toml: the default scene, its data paths absolute and its
// packings cached in the directory (never in the source tree).
fs::path scene_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("debris_slope_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string t = slurp(std::string(DEBRIS_SOURCE_DIR) + "/data/scenes/slope_impact.toml");
  const std::string seed = "seed = 1\n", mats = "data/materials/table1.toml";
  EXPECT_NE(t.find(seed), std::string::npos);
  EXPECT_NE(t.find(mats), std::string::npos);
  t.replace(t.find(seed), seed.size(), seed + "packing_cache = \"" + (dir / "packings").string() + "\"\n");
  t.replace(t.find(mats), mats.size(), std::string(DEBRIS_SOURCE_DIR) + "/" + mats);
  std::ofstream(dir / "scene.toml") << t;
  return dir;
}

}  // namespace

TEST(SlopeSweep, MiniatureEnsembleStatisticsResumeAndPlots) {
  const fs::path dir = scene_dir("sweep");
  const fs::path out = dir / "out";
  const std::string args = "--scene " + (dir / "scene.toml").string() +
                           " --sweep --cases 2,6 --realisations 2 --grain-scale 4 --dx 0.04 --end 0.3 --out " + out.string();
  ASSERT_EQ(run(args, dir / "log"), 0) << slurp(dir / "log");

  const Csv each = read_csv(out / "sweep_realisations.csv"), sum = read_csv(out / "sweep_summary.csv");
  ASSERT_EQ(each.rows.size(), 4u);
  ASSERT_EQ(sum.rows.size(), 2u);
  for (std::size_t r = 0; r < 4; ++r) {  // case 2 r1, r2, case 6 r1, r2 with seeds 1, 2
    EXPECT_EQ(each.at(r, "case"), r < 2 ? 2.0 : 6.0);
    EXPECT_EQ(each.at(r, "realisation"), double(r % 2 + 1));
    EXPECT_EQ(each.at(r, "seed"), double(r % 2 + 1));
    const fs::path run_dir = out / (r < 2 ? "case_2" : "case_6") / (r % 2 == 0 ? "r1" : "r2");
    EXPECT_TRUE(fs::exists(run_dir / "series.h5")) << run_dir;
  }
  // Two packings are two realisations: somewhere their figures differ.
  bool differ = false;
  for (const char* f : {"broken_final", "fines_volume_final_m3", "max_mass_error", "front_max_m"})
    for (std::size_t c = 0; c < 2; ++c) differ |= each.at(2 * c, f) != each.at(2 * c + 1, f);
  EXPECT_TRUE(differ) << "the two seeds gave identical runs";
  // Mean and standard error of two: (a + b) / 2 and |a - b| / 2 (SE = sd / sqrt(2), sd = |a - b| / sqrt(2)).
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(sum.at(c, "case"), c == 0 ? 2.0 : 6.0);
    EXPECT_EQ(sum.at(c, "realisations"), 2.0);
    for (const char* f : {"broken_final", "particles_initial", "fines_volume_final_m3", "max_mass_error", "front_max_m"}) {
      const double a = each.at(2 * c, f), b = each.at(2 * c + 1, f);
      EXPECT_NEAR(sum.at(c, f), 0.5 * (a + b), 1e-9 * (std::fabs(a) + std::fabs(b)) + 1e-300) << f;
      EXPECT_NEAR(sum.at(c, std::string(f) + "_se"), 0.5 * std::fabs(a - b), 1e-9 * (std::fabs(a) + std::fabs(b)) + 1e-300) << f;
    }
  }
  for (const char* png : {"alpha_froude.png", "mobility.png", "force_time_cases.png", "side_views.png"})
    EXPECT_GT(fs::exists(out / png) ? fs::file_size(out / png) : 0, 1000u) << png << " missing or empty";

  // Resume: only the realisation without a summary runs again, and the sweep summary is the same
  // (but for the wall times of the rerun).
  auto figures = [&] {
    const Csv s = read_csv(out / "sweep_summary.csv");
    std::string text;
    for (const auto& row : s.rows)
      for (std::size_t k = 0; k < s.names.size(); ++k)
        if (s.names[k].rfind("wall_time", 0) != 0 && s.names[k].rfind("stage_", 0) != 0) text += s.names[k] + "=" + row[k] + " ";
    return text;
  };
  const std::string before = figures();
  const auto kept = fs::last_write_time(out / "case_2" / "r1" / "series.h5");
  fs::remove(out / "case_6" / "r2" / "summary.csv");
  ASSERT_EQ(run(args + " --resume --no-plots", dir / "log2"), 0) << slurp(dir / "log2");
  EXPECT_EQ(fs::last_write_time(out / "case_2" / "r1" / "series.h5"), kept) << "a finished realisation ran again";
  EXPECT_TRUE(fs::exists(out / "case_6" / "r2" / "summary.csv"));
  EXPECT_EQ(figures(), before);
  // Other settings are refused, and nothing is changed.
  EXPECT_EQ(run(args + " --resume --young-scale 0.05", dir / "log3"), 2);
  EXPECT_NE(slurp(dir / "log3").find("other settings"), std::string::npos) << slurp(dir / "log3");
  EXPECT_EQ(figures(), before);
  fs::remove_all(dir);
}

// A realisation a watchdog stops does not stop the sweep: far too soft grains (Young x 1e-6) overlap
// beyond the watchdog's 25% of r under the released column; every realisation is tried, each is
// named in its stopped.txt and the exit code is 3.
TEST(SlopeSweep, ARealisationAWatchdogStopsIsLeftOutAndNamed) {
  const fs::path dir = scene_dir("sweep_stop");
  const fs::path out = dir / "out";
  const std::string args = "--scene " + (dir / "scene.toml").string() +
                           " --sweep --cases 6 --realisations 2 --grain-scale 4 --dx 0.04 --end 0.3 --young-scale 1e-6 --no-plots "
                           "--no-frames --out " + out.string();
  EXPECT_EQ(run(args, dir / "log"), 3) << slurp(dir / "log");
  for (const char* r : {"r1", "r2"}) {
    EXPECT_TRUE(fs::exists(out / "case_6" / r / "stopped.txt")) << r;
    EXPECT_NE(slurp(dir / "log").find((out / "case_6" / r).string()), std::string::npos) << "the log must name " << r;
  }
  EXPECT_NE(slurp(dir / "log").find("left out of the sweep summary"), std::string::npos) << slurp(dir / "log");
  fs::remove_all(dir);
}

// The trend miniature (issue 20, item 5; the long form is test_slope_trends, outside CTest): cases 2
// and 6 of the default scene, coarse grained x4 at dx 2 cm, 0.9 s, four packings each. The paper's
// central finding is that more fines make the mixture more mobile (seed, Sec. 3.2). Case 6's liquid
// front must reach the gauge (0.2 m upstream of the barrier) and the barrier earlier than case 2's,
// by more than 3 standard errors of the difference of the means and by more than one cell's crossing
// time (dx / front velocity: an arrival time is read from a front that moves cell by cell). Measured
// on the scene's u_lb 0.12 (session 24): gauge 0.6435 +- 0.0083 against 0.5876 +- 0.0015 s (6.6 SE),
// barrier 0.7046 +- 0.0065 against 0.6409 +- 0.0013 s (9.5 SE); with three packings the gauge's
// lead was 5.0 SE, too close to the bar for the scatter of a three-sample standard error. At u_lb
// 0.08, three packings: 9.9 / 6.7 SE. With `--fines off` the same trend holds (0.628 against 0.589 s
// at the gauge, u_lb 0.08): it comes from the mixture's composition and its breakage, not from the
// fines' lever on the liquid (docs/slope_impact.md, "Mobility").
TEST(SlopeSweep, TrendMiniatureMoreFinesReachTheGaugeAndTheBarrierEarlier) {
  const fs::path dir = scene_dir("trend");
  const fs::path out = dir / "out";
  const double dx = 0.02;
  const std::string args = "--scene " + (dir / "scene.toml").string() +
                           " --sweep --cases 2,6 --realisations 4 --grain-scale 4 --dx 0.02 --end 0.9 --no-frames --no-plots "
                           "--out " + out.string();
  ASSERT_EQ(run(args, dir / "log"), 0) << slurp(dir / "log");
  const Csv each = read_csv(out / "sweep_realisations.csv");
  ASSERT_EQ(each.rows.size(), 8u);
  auto stats = [&](double case_id, const std::string& f) {  // mean and standard error over the case's rows
    std::vector<double> v;
    for (std::size_t r = 0; r < each.rows.size(); ++r)
      if (each.at(r, "case") == case_id) v.push_back(each.at(r, f));
    double m = 0, s2 = 0;
    for (double x : v) m += x / double(v.size());
    for (double x : v) s2 += (x - m) * (x - m) / double(v.size() - 1);
    return std::pair<double, double>{m, std::sqrt(s2 / double(v.size()))};
  };
  const double v2 = stats(2, "v_front_m_s").first, v6 = stats(6, "v_front_m_s").first;
  ASSERT_TRUE(std::isfinite(v2) && std::isfinite(v6)) << "a front did not pass the gauge";
  const double cell_time = dx / std::max(v2, v6);
  for (const char* f : {"t_arrival_gauge_s", "t_arrival_barrier_s"}) {
    const auto [m2, se2] = stats(2, f);
    const auto [m6, se6] = stats(6, f);
    ASSERT_TRUE(std::isfinite(m2) && std::isfinite(m6)) << f << ": a front did not arrive";
    const double lead = m2 - m6, se = std::hypot(se2, se6);
    EXPECT_GT(lead, 3.0 * se) << f << ": case 2 " << m2 << " +- " << se2 << " s, case 6 " << m6 << " +- " << se6;
    EXPECT_GT(lead, cell_time) << f << ": case 6 leads by " << lead << " s, less than one cell's crossing (" << cell_time << " s)";
    std::printf("%s: case 2 %.4f +- %.4f s, case 6 %.4f +- %.4f s: lead %.4f s = %.1f SE\n", f, m2, se2, m6, se6, lead, lead / se);
  }
  fs::remove_all(dir);
}
