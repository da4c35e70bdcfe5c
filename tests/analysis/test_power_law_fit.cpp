// The power-law fit of alpha against Fr (seed Eq. 6; coupling/analysis/power_law_fit.hpp): exact
// on an exact power law, equal to the closed-form least-squares line, and its 95% intervals cover
// the truth in 95% of noisy samples (binomial bounds), on data drawn from Cui et al.'s curve.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "coupling/analysis/power_law_fit.hpp"

namespace {

// Standard normal deviates from a fixed seed (splitmix64 + Box-Muller): the same on every platform.
struct Normal {
  std::uint64_t s;
  double uniform() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (double(z >> 11) + 0.5) * 0x1.0p-53;
  }
  double operator()() { return std::sqrt(-2.0 * std::log(uniform())) * std::cos(2.0 * M_PI * uniform()); }
};

}  // namespace

TEST(PowerLawFit, ExactOnAnExactPowerLaw) {
  std::vector<double> fr, alpha;
  for (double x = 0.5; x < 8.0; x *= 1.3) {
    fr.push_back(x);
    alpha.push_back(5.3 * std::pow(x, -1.5));
  }
  fr.push_back(-1.0);  // skipped: not positive
  alpha.push_back(2.0);
  const auto f = analysis::fit_power_law(fr, alpha);
  EXPECT_EQ(f.n, fr.size() - 1);
  EXPECT_NEAR(f.a, 5.3, 1e-12);
  EXPECT_NEAR(f.b, -1.5, 1e-12);
  EXPECT_LT(f.b_se, 1e-12);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
}

TEST(PowerLawFit, EqualsTheClosedFormLineAndItsStandardErrors) {
  Normal g{11};
  std::vector<double> x, y, lx, ly;
  for (int k = 0; k < 12; ++k) {
    x.push_back(0.3 + 0.7 * k);
    y.push_back(5.3 * std::pow(x.back(), -1.5) * std::exp(0.2 * g()));
    lx.push_back(std::log(x.back()));
    ly.push_back(std::log(y.back()));
  }
  double mx = 0, my = 0;
  for (int k = 0; k < 12; ++k) { mx += lx[k] / 12; my += ly[k] / 12; }
  double sxx = 0, sxy = 0;
  for (int k = 0; k < 12; ++k) { sxx += (lx[k] - mx) * (lx[k] - mx); sxy += (lx[k] - mx) * (ly[k] - my); }
  const double b = sxy / sxx, lna = my - b * mx;
  double rss = 0;
  for (int k = 0; k < 12; ++k) rss += std::pow(ly[k] - lna - b * lx[k], 2);
  const double s2 = rss / 10, b_se = std::sqrt(s2 / sxx), lna_se = std::sqrt(s2 * (1.0 / 12 + mx * mx / sxx));
  const auto f = analysis::fit_power_law(x, y);
  EXPECT_NEAR(f.b, b, 1e-12);
  EXPECT_NEAR(std::log(f.a), lna, 1e-12);
  EXPECT_NEAR(f.b_se, b_se, 1e-12);
  EXPECT_NEAR(f.ln_a_se, lna_se, 1e-12);
  EXPECT_NEAR(f.b_hi - f.b, 2.228 * b_se, 1e-12);  // t(0.975, 10 dof)
}

// 400 samples of 10 points with multiplicative noise (sigma 0.3 in ln alpha): the 95% interval of b
// must contain -1.5 in a share within the binomial 99.9% band of 400 draws at p = 0.95
// (380 +- 3.3 sd: 366..393 of 400); a t quantile replaced by the normal's, or a wrong dof, leaves it.
TEST(PowerLawFit, NinetyFivePercentIntervalsCoverTheTruth) {
  Normal g{7};
  int cover_b = 0, cover_a = 0;
  const int trials = 400;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> x, y;
    for (int k = 0; k < 10; ++k) {
      x.push_back(1.0 + 0.8 * k);
      y.push_back(5.3 * std::pow(x.back(), -1.5) * std::exp(0.3 * g()));
    }
    const auto f = analysis::fit_power_law(x, y);
    cover_b += f.b_lo <= -1.5 && -1.5 <= f.b_hi;
    cover_a += f.a_lo <= 5.3 && 5.3 <= f.a_hi;
  }
  std::printf("[fit] 95%% intervals cover the truth: b %d / %d, a %d / %d\n", cover_b, trials, cover_a, trials);
  EXPECT_GE(cover_b, 366);
  EXPECT_LE(cover_b, 393);
  EXPECT_GE(cover_a, 366);
  EXPECT_LE(cover_a, 393);
}

TEST(PowerLawFit, StudentQuantiles) {
  EXPECT_DOUBLE_EQ(analysis::student_t_975(1), 12.706);
  EXPECT_DOUBLE_EQ(analysis::student_t_975(30), 2.042);
  EXPECT_NEAR(analysis::student_t_975(31), 2.040, 1e-3);   // tables: 2.0395
  EXPECT_NEAR(analysis::student_t_975(60), 2.000, 1e-3);   // 2.0003
  EXPECT_NEAR(analysis::student_t_975(120), 1.980, 1e-3);  // 1.9799
  const auto f = analysis::fit_power_law({1.0, 2.0}, {1.0, 4.0});  // two points: a line, no errors
  EXPECT_NEAR(f.b, 2.0, 1e-14);
  EXPECT_TRUE(std::isnan(f.b_se));
}
