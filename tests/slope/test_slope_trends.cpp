// The seed study's trends (seed sec. 3.3-3.4) as a long ensemble target, outside CTest (hours on
// 2 cores; docs/testing.md): cases 2 (v_fines 16%) and 6 (49%) of the default scene, each run with
// $SLOPE_TRENDS_REALISATIONS packings (seeds 1..N, default 3). The mixture with more fines must be
// more mobile (front velocity at the gauge), load the barrier harder (peak B) and give the fluid a
// larger share of the load, each by more than two standard errors of the difference of the
// ensemble means: a single realisation decides nothing (five 1 cm runs of case 6 span 213-336 N).
// Output in $SLOPE_TRENDS_OUT (default /tmp/debris_slope_trends)/seed_K/case_N; $SLOPE_TRENDS_ARGS
// adds options (e.g. "--grain-scale 2 --end 4", the coarse cases of the main job);
// SLOPE_TRENDS_REUSE=1 checks the summaries already there without running.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::string env_or(const char* name, const std::string& def) {
  const char* e = std::getenv(name);
  return e ? e : def;
}

// value of "key" in DIR's summary.json (NaN if absent)
double summary(const std::string& dir, const std::string& key) {
  std::ifstream in(dir + "/summary.json");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const auto p = text.find("\"" + key + "\": ");
  return p == std::string::npos ? std::nan("") : std::atof(text.c_str() + p + key.size() + 4);
}

struct Stat {
  double mean = 0, se = 0;
  int n = 0;
};

Stat stat(const std::vector<double>& v) {
  Stat s;
  for (double x : v)
    if (std::isfinite(x)) { s.mean += x; ++s.n; }
  if (s.n == 0) return {std::nan(""), std::nan(""), 0};
  s.mean /= s.n;
  double ss = 0;
  for (double x : v)
    if (std::isfinite(x)) ss += (x - s.mean) * (x - s.mean);
  s.se = s.n > 1 ? std::sqrt(ss / (s.n - 1) / s.n) : std::nan("");
  return s;
}

}  // namespace

TEST(SlopeTrends, MoreFinesMoreMobileHarderImpactLargerFluidShare) {
  namespace fs = std::filesystem;
  const std::string out = env_or("SLOPE_TRENDS_OUT", "/tmp/debris_slope_trends");
  const std::string args = env_or("SLOPE_TRENDS_ARGS", "");
  const int n = std::atoi(env_or("SLOPE_TRENDS_REALISATIONS", "3").c_str());
  ASSERT_GE(n, 2) << "SLOPE_TRENDS_REALISATIONS: an ensemble needs at least 2 members";
  const std::string base = std::string(DEBRIS_SOURCE_DIR) + "/data/scenes/slope_impact.toml";
  std::vector<double> v[2], fb[2], share[2];
  for (int k = 1; k <= n; ++k) {
    const std::string dir = out + "/seed_" + std::to_string(k);
    if (!std::getenv("SLOPE_TRENDS_REUSE")) {
      fs::create_directories(out);
      // the default scene with packing seed k (absolute data paths: the copy lives elsewhere)
      std::ifstream in(base);
      std::stringstream ss;
      ss << in.rdbuf();
      std::string t = ss.str();
      const std::string seed = "seed = 1\n", mats = "data/materials/table1.toml";
      ASSERT_NE(t.find(seed), std::string::npos);
      t.replace(t.find(seed), seed.size(),
                "seed = " + std::to_string(k) + "\npacking_cache = \"" + DEBRIS_SOURCE_DIR + "/data/packings\"\n");
      t.replace(t.find(mats), mats.size(), std::string(DEBRIS_SOURCE_DIR) + "/" + mats);
      const std::string scene = out + "/scene_seed_" + std::to_string(k) + ".toml";
      std::ofstream(scene) << t;
      const std::string cmd = std::string(SLOPE_IMPACT_EXE) + " --scene " + scene + " --sweep --cases 2,6 --no-frames --force --out " +
                              dir + " " + args;
      const int st = std::system(cmd.c_str());
      ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << cmd;
    }
    for (int c = 0; c < 2; ++c) {
      const std::string cd = dir + (c == 0 ? "/case_2" : "/case_6");
      v[c].push_back(summary(cd, "v_front_m_s"));
      fb[c].push_back(summary(cd, "peak_B_force_N"));
      share[c].push_back(summary(cd, "fluid_share_at_B"));
    }
  }
  auto check = [&](const char* what, const std::vector<double>* x) {
    const Stat a = stat(x[0]), b = stat(x[1]);
    const double se = std::sqrt(a.se * a.se + b.se * b.se);
    std::printf("[trends] %s: case 2 %.4g +- %.2g, case 6 %.4g +- %.2g (n = %d, %d); difference %.3g = %.2f SE\n", what, a.mean,
                a.se, b.mean, b.se, a.n, b.n, b.mean - a.mean, (b.mean - a.mean) / se);
    EXPECT_EQ(a.n, n) << what << ": missing summaries of case 2";
    EXPECT_EQ(b.n, n) << what << ": missing summaries of case 6";
    EXPECT_GT(b.mean - a.mean, 2.0 * se) << what << " does not grow with fines by more than 2 standard errors";
  };
  check("front velocity [m/s]", v);
  check("peak B force [N]", fb);
  check("fluid share at B", share);
}
