// The seed study's trends (issue 7; seed sec. 3.3-3.4), on cases 2 (v_fines 16%) and 6 (49%) of
// the default scene: the mixture with more fines is more mobile (higher front velocity at the
// gauge), loads the barrier harder, and the fluid's share of the peak force grows. Not in CTest:
// two full coupled cases. Output in $SLOPE_TRENDS_OUT (default /tmp/debris_slope_trends);
// $SLOPE_TRENDS_ARGS adds options (e.g. "--grain-scale 2", the coarse cases of the main job);
// SLOPE_TRENDS_REUSE=1 checks the summaries already in the output directory without running.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>


namespace {

std::string out_dir() {
  const char* e = std::getenv("SLOPE_TRENDS_OUT");
  return e ? e : "/tmp/debris_slope_trends";
}

// value of "key" in case DIR's summary.json
double summary(const std::string& dir, const std::string& key) {
  std::FILE* f = std::fopen((dir + "/summary.json").c_str(), "r");
  if (!f) return std::nan("");
  std::string text;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  std::fclose(f);
  const auto p = text.find("\"" + key + "\": ");
  return p == std::string::npos ? std::nan("") : std::atof(text.c_str() + p + key.size() + 4);
}

}  // namespace

TEST(SlopeTrends, MoreFinesMoreMobileHarderImpactLargerFluidShare) {
  const std::string out = out_dir();
  const char* args = std::getenv("SLOPE_TRENDS_ARGS");
  const std::string c2 = out + "/case_2", c6 = out + "/case_6";
  if (!std::getenv("SLOPE_TRENDS_REUSE")) {
    const std::string cmd = std::string(SLOPE_IMPACT_EXE) + " --sweep --cases 2,6 --no-frames --force --out " + out + " " +
                            (args ? args : "");
    const int st = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << cmd;
  }
  const double v2 = summary(c2, "v_front_m_s"), v6 = summary(c6, "v_front_m_s");
  const double f2 = summary(c2, "F_total_max_N"), f6 = summary(c6, "F_total_max_N");
  const double s2 = summary(c2, "fluid_share_at_B"), s6 = summary(c6, "fluid_share_at_B");
  std::printf("[trends] front velocity %.3f -> %.3f m/s, peak force %.4g -> %.4g N, fluid share at B %.3f -> %.3f\n", v2, v6,
              f2, f6, s2, s6);
  EXPECT_GT(v6, v2);
  EXPECT_GT(f6, f2);
  EXPECT_GT(s6, s2);
}
