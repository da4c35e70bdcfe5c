#include "coupling/analysis/power_law_fit.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace analysis {

double student_t_975(std::size_t dof) {
  static const double table[31] = {0,      12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                   2.201, 2.179,  2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080,
                                   2.074, 2.069,  2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof == 0) return std::numeric_limits<double>::quiet_NaN();
  if (dof <= 30) return table[dof];
  const double z = 1.959964, v = double(dof);
  return z + (z * z * z + z) / (4 * v) + (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * v * v);
}

PowerLawFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> lx, ly;
  for (std::size_t k = 0; k < x.size() && k < y.size(); ++k)
    if (x[k] > 0 && y[k] > 0 && std::isfinite(x[k]) && std::isfinite(y[k])) {
      lx.push_back(std::log(x[k]));
      ly.push_back(std::log(y[k]));
    }
  PowerLawFit f;
  f.n = lx.size();
  f.a = f.b = f.ln_a_se = f.b_se = f.a_lo = f.a_hi = f.b_lo = f.b_hi = f.r2 = nan;
  if (f.n < 2) return f;
  // normal equations of the line, 2 x 2 (centred on the mean of ln x for conditioning)
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < f.n; ++k) { mx += lx[k]; my += ly[k]; }
  mx /= double(f.n);
  my /= double(f.n);
  Eigen::Matrix2d XtX = Eigen::Matrix2d::Zero();
  Eigen::Vector2d XtY = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < f.n; ++k) {
    const Eigen::Vector2d row(1.0, lx[k] - mx);
    XtX += row * row.transpose();
    XtY += row * (ly[k] - my);
  }
  if (!(XtX(1, 1) > 0.0)) return f;  // all x equal: no slope
  const Eigen::Matrix2d inv = XtX.inverse();
  const Eigen::Vector2d beta = inv * XtY;  // (mean offset, slope) of ln y - my against ln x - mx
  f.b = beta(1);
  const double ln_a = my + beta(0) - f.b * mx;
  f.a = std::exp(ln_a);
  double rss = 0, tss = 0;
  for (std::size_t k = 0; k < f.n; ++k) {
    rss += std::pow(ly[k] - ln_a - f.b * lx[k], 2);
    tss += std::pow(ly[k] - my, 2);
  }
  f.r2 = tss > 0 ? 1.0 - rss / tss : 1.0;
  if (f.n < 3) return f;
  const double s2 = rss / double(f.n - 2);
  // var(ln a) = var(intercept at mx) + mx^2 var(b): the centred parameters are uncorrelated
  f.b_se = std::sqrt(s2 * inv(1, 1));
  f.ln_a_se = std::sqrt(s2 * (inv(0, 0) + mx * mx * inv(1, 1)));
  const double t = student_t_975(f.n - 2);
  f.a_lo = std::exp(ln_a - t * f.ln_a_se);
  f.a_hi = std::exp(ln_a + t * f.ln_a_se);
  f.b_lo = f.b - t * f.b_se;
  f.b_hi = f.b + t * f.b_se;
  return f;
}

}  // namespace analysis
