#pragma once
// Least-squares fit of a power law y = a x^b, as the seed's Eq. 6 (alpha = a Fr^b; Cui et al. 2015:
// a = 5.3, b = -1.5), through the straight line ln y = ln a + b ln x over the points with x, y > 0.
// Ordinary least squares on the logarithms (errors multiplicative in y); standard errors from the
// residual variance s^2 = RSS / (n - 2) and (X^T X)^-1; 95% intervals with Student's t at n - 2
// degrees of freedom (the interval of a is exp of that of ln a, so it is not symmetric).
#include <cstddef>
#include <vector>

namespace analysis {

struct PowerLawFit {
  std::size_t n = 0;                  // points used (x > 0 and y > 0)
  double a = 0, b = 0;                // NaN with fewer than 2 points
  double ln_a_se = 0, b_se = 0;       // NaN with fewer than 3 points
  double a_lo = 0, a_hi = 0, b_lo = 0, b_hi = 0;  // 95% confidence intervals
  double r2 = 0;                      // of the fit in log-log
};

PowerLawFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y);

// Two-sided 95% quantile of Student's t with `dof` degrees of freedom (dof >= 1): tabulated to 30
// (Abramowitz & Stegun, Table 26.10), then the Cornish-Fisher expansion about z = 1.95996.
double student_t_975(std::size_t dof);

}  // namespace analysis
