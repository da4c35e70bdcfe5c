// The seed study's trends (seed sec. 3.3-3.4) as a long ensemble target, outside CTest (hours on
// 2 cores; docs/testing.md): cases 2 (v_fines 16%) and 6 (49%) of the default scene, each run with
// $SLOPE_TRENDS_REALISATIONS packings (seeds 1..N, default 3), by `slope_impact --sweep --realisations N
// --resume` (an interrupted target continues where it stopped). The mixture with more fines must be
// more mobile (front velocity at the gauge), load the barrier harder (peak B) and give the fluid a
// larger share of the load, each by more than two standard errors of the difference of the
// ensemble means: a single realisation decides nothing (five 1 cm runs of case 6 span 213-336 N).
// It must also reach the barrier earlier, and alpha must lie within the scatter of the Cui curve.
// Output in $SLOPE_TRENDS_OUT (default /tmp/debris_slope_trends)/case_N/rK; $SLOPE_TRENDS_ARGS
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

#include "sweep_csv.hpp"

namespace {

std::string env_or(const char* name, const std::string& def) {
  const char* e = std::getenv(name);
  return e ? e : def;
}

}  // namespace

TEST(SlopeTrends, MoreFinesMoreMobileHarderImpactLargerFluidShare) {
  const std::string out = env_or("SLOPE_TRENDS_OUT", "/tmp/debris_slope_trends");
  const std::string args = env_or("SLOPE_TRENDS_ARGS", "");
  const int n = std::atoi(env_or("SLOPE_TRENDS_REALISATIONS", "3").c_str());
  ASSERT_GE(n, 2) << "SLOPE_TRENDS_REALISATIONS: an ensemble needs at least 2 members";
  if (!std::getenv("SLOPE_TRENDS_REUSE")) {
    // the default scene, packing seeds 1..n; --resume keeps the realisations that finished before
    const std::string cmd = std::string(SLOPE_IMPACT_EXE) + " --sweep --cases 2,6 --realisations " + std::to_string(n) +
                            " --no-frames --resume --out " + out + " " + args;
    const int st = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << cmd;
  }
  const auto csv = sweepcsv::read_csv(out + "/sweep_summary.csv");
  const long r2 = csv.find("2"), r6 = csv.find("6");
  ASSERT_TRUE(r2 >= 0 && r6 >= 0) << out << "/sweep_summary.csv lacks case 2 or 6";
  auto check = [&](const char* what, const std::string& f) {
    const double a = csv.at(r2, f), b = csv.at(r6, f), sa = csv.at(r2, f + "_se"), sb = csv.at(r6, f + "_se");
    const double se = std::sqrt(sa * sa + sb * sb);
    std::printf("[trends] %s: case 2 %.4g +- %.2g, case 6 %.4g +- %.2g (n = %.0f, %.0f); difference %.3g = %.2f SE\n", what, a, sa,
                b, sb, csv.at(r2, "realisations"), csv.at(r6, "realisations"), b - a, (b - a) / se);
    EXPECT_EQ(csv.at(r2, "realisations"), n);
    EXPECT_EQ(csv.at(r6, "realisations"), n);
    EXPECT_TRUE(std::isfinite(se)) << what << ": a figure missing from some realisations";
    EXPECT_GT(b - a, 2.0 * se) << what << " does not grow with fines by more than 2 standard errors";
  };
  check("front velocity [m/s]", "v_front_m_s");
  check("peak B force [N]", "peak_B_force_N");
  check("fluid share at B", "fluid_share_at_B");
  // mobility over the whole run-out: the mixture with more fines reaches the barrier earlier
  // (the negated arrival time grows), the seed's "higher mobility" read as a travel time
  {
    const double a = csv.at(r2, "t_arrival_barrier_s"), b = csv.at(r6, "t_arrival_barrier_s");
    const double se = std::hypot(csv.at(r2, "t_arrival_barrier_s_se"), csv.at(r6, "t_arrival_barrier_s_se"));
    std::printf("[trends] arrival at the barrier [s]: case 2 %.4g, case 6 %.4g; earlier by %.3g = %.2f SE\n", a, b, a - b, (a - b) / se);
    EXPECT_GT(a - b, 2.0 * se) << "the mixture with more fines does not reach the barrier earlier by more than 2 standard errors";
  }
  // alpha (Eq. 5, from the surge) against Cui et al.'s alpha = 5.3 Fr^-1.5 (Eq. 6) at the case's own
  // Fr: within a factor 2 either way, our reading of the scatter of the data the curve was fitted
  // to (seed Fig. 5; Cui et al. 2015 give no bound), the ensemble's standard error added
  for (const long r : {r2, r6}) {
    const double al = csv.at(r, "alpha"), se = csv.at(r, "alpha_se"), cui = csv.at(r, "alpha_cui_5.3Fr^-1.5");
    std::printf("[trends] alpha, case %s: %.3g +- %.2g against Cui's %.3g (ratio %.2f)\n", r == r2 ? "2" : "6", al, se, cui, al / cui);
    EXPECT_LE(al - 2.0 * se, 2.0 * cui) << "alpha lies above the scatter of the Cui curve";
    EXPECT_GE(al + 2.0 * se, 0.5 * cui) << "alpha lies below the scatter of the Cui curve";
  }
}
