#include "coupling/analysis/impact_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace analysis {

std::vector<double> moving_average(const std::vector<double>& y, double dt, double width) {
  if (!(dt > 0)) throw std::invalid_argument("moving_average: sample spacing must be positive");
  const std::size_t n = y.size();
  const std::size_t half = std::size_t(std::max(0.0, std::floor(0.5 * width / dt + 1e-9)));
  std::vector<double> prefix(n + 1, 0.0), out(n);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + y[i];
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t h = std::min({half, i, n - 1 - i});  // symmetric window
    out[i] = (prefix[i + h + 1] - prefix[i - h]) / double(2 * h + 1);
  }
  return out;
}

std::vector<Peak> prominent_peaks(const std::vector<double>& t, const std::vector<double>& y, double min_prominence) {
  std::vector<Peak> peaks;
  const std::size_t n = y.size();
  for (std::size_t i = 0; i < n; ++i) {
    // a local maximum (plateaus: take the first sample of the plateau)
    const bool left = i == 0 || y[i] > y[i - 1];
    std::size_t j = i;
    while (j + 1 < n && y[j + 1] == y[i]) ++j;
    const bool right = j + 1 == n || y[j + 1] < y[i];
    if (!(left && right) || n < 2) continue;
    // prominence: walk each way until a higher sample; the minimum on each side
    double lmin = y[i], rmin = y[i];
    std::size_t k = i;
    while (k > 0 && y[k - 1] <= y[i]) lmin = std::min(lmin, y[--k]);
    k = j;
    while (k + 1 < n && y[k + 1] <= y[i]) rmin = std::min(rmin, y[++k]);
    const double prom = y[i] - std::max(lmin, rmin);
    if (prom >= min_prominence) peaks.push_back({i, t[i], y[i]});
    i = j;
  }
  return peaks;
}

ImpactPeaks impact_peaks(const std::vector<double>& t, const std::vector<double>& y, double rel_prominence) {
  if (y.empty() || t.size() != y.size()) throw std::invalid_argument("impact_peaks: empty or mismatched series");
  const std::size_t ib = std::size_t(std::max_element(y.begin(), y.end()) - y.begin());
  ImpactPeaks r;
  r.B = {ib, t[ib], y[ib]};
  r.A = r.B;
  const auto peaks = prominent_peaks(t, y, rel_prominence * y[ib]);
  for (const auto& p : peaks)
    if (p.index < ib) { r.A = p; break; }
  for (const auto& p : peaks)
    if (p.index > ib && (!r.C || p.value > r.C->value)) r.C = p;
  return r;
}

std::optional<double> first_crossing(const std::vector<double>& t, const std::vector<double>& y, double level) {
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (y[i] < level) continue;
    if (i == 0) return t[0];
    const double f = (level - y[i - 1]) / (y[i] - y[i - 1]);
    return t[i - 1] + f * (t[i] - t[i - 1]);
  }
  return std::nullopt;
}

std::optional<double> front_velocity(const std::vector<double>& t, const std::vector<double>& x_front, double x_gauge,
                                     double delta) {
  const auto t0 = first_crossing(t, x_front, x_gauge - delta);
  const auto t1 = first_crossing(t, x_front, x_gauge + delta);
  if (!t0 || !t1 || !(*t1 > *t0)) return std::nullopt;
  return 2.0 * delta / (*t1 - *t0);
}

double depth_at_arrival(const std::vector<double>& t, const std::vector<double>& depth, double t_arrival, double window) {
  double s = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t_arrival && t[i] <= t_arrival + window) { s += depth[i]; ++n; }
  if (n == 0) throw std::invalid_argument("depth_at_arrival: no sample in the window after arrival");
  return s / n;
}

std::pair<std::size_t, std::size_t> whole_window_range(const std::vector<double>& t, double width) {
  std::size_t lo = 0, hi = t.size();
  if (t.empty()) return {0, 0};
  while (lo < t.size() && t[lo] < t.front() + 0.5 * width - 1e-12) ++lo;
  while (hi > lo && t[hi - 1] > t.back() - 0.5 * width + 1e-12) --hi;
  if (hi <= lo) return {0, t.size()};
  return {lo, hi};
}

std::optional<Peak> surge_peak(const std::vector<double>& t, const std::vector<double>& y, double t_arrival, double window) {
  std::optional<Peak> best;
  for (std::size_t i = 0; i < t.size() && i < y.size(); ++i)
    if (t[i] >= t_arrival && t[i] <= t_arrival + window && (!best || y[i] > best->value)) best = Peak{i, t[i], y[i]};
  return best;
}

std::optional<double> tail_mean(const std::vector<double>& t, const std::vector<double>& y, double tail) {
  if (t.empty()) return std::nullopt;
  double s = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size() && i < y.size(); ++i)
    if (t[i] >= t.back() - tail) { s += y[i]; ++n; }
  if (n == 0) return std::nullopt;
  return s / n;
}

ImpactCoefficient impact_coefficient(double f_total_max, double w, double h, double rho, double v, double g, double theta) {
  if (!(w > 0 && h > 0 && rho > 0 && v > 0 && g > 0))
    throw std::invalid_argument("impact_coefficient: width, depth, density, velocity and gravity must be positive");
  ImpactCoefficient c;
  c.p_max = f_total_max / (w * h);
  c.alpha = c.p_max / (rho * v * v);
  c.froude = v / std::sqrt(g * h * std::cos(theta));
  c.alpha_cui = 5.3 * std::pow(c.froude, -1.5);
  return c;
}

}  // namespace analysis
