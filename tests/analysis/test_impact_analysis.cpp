// The impact analysis (DESIGN section 10) on synthetic series with known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "coupling/analysis/impact_analysis.hpp"

using namespace analysis;

namespace {
std::vector<double> times(int n, double dt) {
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = i * dt;
  return t;
}
double bump(double t, double t0, double s) { return std::exp(-0.5 * (t - t0) * (t - t0) / (s * s)); }
}  // namespace

TEST(Analysis, MovingAverageKeepsLinesAndRemovesNoise) {
  const double dt = 1e-3;
  const auto t = times(5001, dt);
  std::vector<double> line(t.size()), noisy(t.size());
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (std::size_t i = 0; i < t.size(); ++i) {
    line[i] = 2.0 + 3.0 * t[i];
    noisy[i] = 10.0 + noise(rng);
  }
  const auto sl = moving_average(line, dt, 0.1);
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(sl[i], line[i], 1e-9);  // centred: exact on lines
  const auto sn = moving_average(noisy, dt, 0.1);  // 101 samples: noise std / sqrt(101) ~ 0.1
  double var = 0;
  for (std::size_t i = 100; i + 100 < t.size(); ++i) var += (sn[i] - 10.0) * (sn[i] - 10.0);
  EXPECT_NEAR(std::sqrt(var / (t.size() - 200)), 1.0 / std::sqrt(101.0), 0.03);
}

TEST(Analysis, PeaksABCOfAThreeHumpSignal) {
  const double dt = 1e-3;
  const auto t = times(8001, dt);
  std::vector<double> y(t.size());
  for (std::size_t i = 0; i < t.size(); ++i)
    y[i] = 400 * bump(t[i], 1.0, 0.1) + 1000 * bump(t[i], 3.0, 0.3) + 700 * bump(t[i], 5.5, 0.3);
  const auto p = impact_peaks(t, y);
  EXPECT_NEAR(p.A.time, 1.0, 2e-3);
  EXPECT_NEAR(p.A.value, 400, 1.0);
  EXPECT_NEAR(p.B.time, 3.0, 2e-3);
  EXPECT_NEAR(p.B.value, 1000, 1.0);
  ASSERT_TRUE(p.C.has_value());
  EXPECT_NEAR(p.C->time, 5.5, 2e-3);
  // A ripple of 1% of the maximum is not a peak.
  for (std::size_t i = 0; i < t.size(); ++i) y[i] = 1000 * bump(t[i], 3.0, 0.5) + 10 * std::sin(40 * t[i]);
  const auto q = impact_peaks(t, y);
  EXPECT_EQ(q.A.index, q.B.index);
  EXPECT_FALSE(q.C.has_value());
}

TEST(Analysis, FrontVelocityAndDepthAtTheGauge) {
  // Front x_f = 0.5 a t^2 (constant acceleration a): at the gauge x_g the speed is sqrt(2 a x_g).
  const double dt = 1e-4, a = 4.0, xg = 1.8;
  const auto t = times(20001, dt);
  std::vector<double> xf(t.size()), h(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    xf[i] = 0.5 * a * t[i] * t[i];
    const double ta = std::sqrt(2 * xg / a);
    h[i] = t[i] < ta ? 0.0 : 0.08;  // a surge of 8 cm arrives with the front
  }
  const auto v = front_velocity(t, xf, xg, 0.05);
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR(*v, std::sqrt(2 * a * xg), 1e-3 * std::sqrt(2 * a * xg));
  const auto ta = first_crossing(t, xf, xg);
  ASSERT_TRUE(ta.has_value());
  EXPECT_NEAR(*ta, std::sqrt(2 * xg / a), 2 * dt);
  EXPECT_NEAR(depth_at_arrival(t, h, *ta + dt, 0.05), 0.08, 1e-12);
  EXPECT_FALSE(front_velocity(t, xf, 1e3, 0.05).has_value());  // never gets there
}

TEST(Analysis, ImpactCoefficientAndFroude) {
  // F = 600 N on a 0.4 m wide barrier under 0.1 m of flow: P = 15 kPa; rho = 2000, v = 3 m/s.
  const double th = 35.0 * M_PI / 180.0;
  const auto c = impact_coefficient(600.0, 0.4, 0.1, 2000.0, 3.0, 9.81, th);
  EXPECT_NEAR(c.p_max, 15000.0, 1e-9);
  EXPECT_NEAR(c.alpha, 15000.0 / (2000.0 * 9.0), 1e-12);
  EXPECT_NEAR(c.froude, 3.0 / std::sqrt(9.81 * 0.1 * std::cos(th)), 1e-12);
  EXPECT_NEAR(c.alpha_cui, 5.3 * std::pow(c.froude, -1.5), 1e-12);
  EXPECT_THROW(impact_coefficient(1.0, 0.4, 0.0, 1.0, 1.0, 9.81, th), std::invalid_argument);
}

// A surge then a deposit (issue 24, cause 5): the front brings a Gaussian pulse of 300 N at 1.2 s;
// behind it a deposit load ramps from 0 at 1.5 s to 500 N at 4 s and holds it to 6 s (larger
// than the surge, as the ponds of the slope runs). The surge peak within 0.5 s of the arrival at
// 1.1 s is the pulse, not the deposit; the quasi-static load is the plateau; a window that
// starts after the last sample is empty.
TEST(Analysis, SurgeAndQuasiStaticLoadAreSeparateEvents) {
  const double dt = 1e-3;
  const auto t = times(6001, dt);
  std::vector<double> f(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double pulse = 300.0 * std::exp(-0.5 * std::pow((t[i] - 1.2) / 0.05, 2));
    const double deposit = t[i] < 1.5 ? 0.0 : (t[i] < 4.0 ? 500.0 * (t[i] - 1.5) / 2.5 : 500.0);
    f[i] = pulse + deposit;
  }
  const auto s = surge_peak(t, f, 1.1, 0.5);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->time, 1.2, dt);
  EXPECT_NEAR(s->value, 300.0, 1e-6);
  const auto q = tail_mean(t, f, 0.5);
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR(*q, 500.0, 1e-9);
  EXPECT_GT(*std::max_element(f.begin(), f.end()), s->value);  // the run's maximum is the deposit's
  EXPECT_FALSE(surge_peak(t, f, 7.0, 0.5).has_value());
  EXPECT_FALSE(tail_mean({}, {}, 0.5).has_value());
}

// The moving average is whole only where its window fits: over 0..1 s sampled every 0.01 s with a
// 0.1 s window, the samples from 0.05 to 0.95 s. A spike in the last raw sample survives whole in
// the shrunk end window (the end spikes of the slope runs' smoothed forces); within the range it is
// averaged over a whole window.
TEST(Analysis, WholeWindowRangeExcludesTheShrunkEnds) {
  const auto t = times(101, 0.01);
  const auto [lo, hi] = whole_window_range(t, 0.1);
  EXPECT_EQ(lo, 5u);
  EXPECT_EQ(hi, 96u);
  std::vector<double> y(t.size(), 1.0);
  y.back() = 50.0;
  const auto s = moving_average(y, 0.01, 0.1);
  EXPECT_NEAR(s.back(), 50.0, 1e-12);  // the window shrinks to the raw end sample
  // within the range the spike is averaged over a whole window of 11 samples
  EXPECT_NEAR(*std::max_element(s.begin() + std::ptrdiff_t(lo), s.begin() + std::ptrdiff_t(hi)), 60.0 / 11.0, 1e-12);
  const auto all = whole_window_range(times(5, 0.01), 1.0);  // shorter than the window
  EXPECT_EQ(all.first, 0u);
  EXPECT_EQ(all.second, 5u);
}
