#pragma once
// Analysis of impact records (DESIGN section 10): smoothing, peak picking, front velocity and
// flow depth at a gauge, and the impact coefficient alpha against the Froude number.
//   P_max = max F_total / (w h),  alpha = P_max / (rho v^2)   (seed Eq. 5-6),
//   Fr = v / sqrt(g h cos theta),  Cui et al. (2015): alpha = 5.3 Fr^-1.5.
// Plain functions of sampled series; no physics state, no I/O.
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

namespace analysis {

// Centred moving average over `width` seconds of a uniformly sampled series (sample spacing dt).
// The window shrinks symmetrically at the ends, so a constant stays constant and the length is kept.
std::vector<double> moving_average(const std::vector<double>& y, double dt, double width);

// The samples [first, last) at which a centred moving average of `width` seconds is whole: its
// window fits in the series. Near the ends the window shrinks to the raw samples, so peaks and
// maxima are taken over this range only. All samples when the series is shorter than the window.
std::pair<std::size_t, std::size_t> whole_window_range(const std::vector<double>& t, double width);

struct Peak {
  std::size_t index = 0;
  double time = 0, value = 0;
};

// Local maxima whose prominence (height above the higher of the two surrounding minima on the way
// to a higher peak or the series' end) is at least `min_prominence`.
std::vector<Peak> prominent_peaks(const std::vector<double>& t, const std::vector<double>& y, double min_prominence);

// Peaks A, B, C of a (smoothed) total force as in the seed's Fig. 4: B is the global maximum;
// A is the first prominent peak before B (A = B when none precedes it); C is the highest prominent
// peak after B (absent when none follows). Prominence threshold: `rel_prominence` x max.
struct ImpactPeaks {
  Peak A, B;
  std::optional<Peak> C;
};
ImpactPeaks impact_peaks(const std::vector<double>& t, const std::vector<double>& y, double rel_prominence = 0.05);

// First time the series reaches `level` (linear interpolation between samples), if it does.
std::optional<double> first_crossing(const std::vector<double>& t, const std::vector<double>& y, double level);

// Front velocity at a gauge from the front position x_f(t) (non-decreasing where it matters):
// v = 2 delta / (t(x_g + delta) - t(x_g - delta)), the times at which the front first reaches
// x_g +- delta. Empty when the front never gets past x_g + delta.
std::optional<double> front_velocity(const std::vector<double>& t, const std::vector<double>& x_front, double x_gauge,
                                     double delta);

// Flow depth at a gauge at arrival: the mean depth over [t_arrival, t_arrival + window].
double depth_at_arrival(const std::vector<double>& t, const std::vector<double>& depth, double t_arrival, double window);

// The surge and the deposit (issue 24, cause 5). The front's impact and the load of the deposit
// that builds up behind the barrier are different events. Eq. 5-6 take v and h from the front, so
// they take P_max from the load the front brings:
//   surge: the largest y within [t_arrival, t_arrival + window] (the front's passage at the barrier);
//   quasi-static: the mean of y over the last `tail` seconds of the run (the deposit's load, once the
//   flow behind the barrier has come to rest; the caller reports whether it has).
// Empty when the window or the tail holds no sample.
std::optional<Peak> surge_peak(const std::vector<double>& t, const std::vector<double>& y, double t_arrival, double window);
std::optional<double> tail_mean(const std::vector<double>& t, const std::vector<double>& y, double tail);

struct ImpactCoefficient {
  double p_max = 0;   // Pa
  double alpha = 0;   // -
  double froude = 0;  // -
  double alpha_cui = 0;  // 5.3 Fr^-1.5
};
// f_total_max [N], channel width w [m], depth h [m], bulk density rho [kg/m^3], velocity v [m/s],
// gravity g [m/s^2], slope theta [rad].
ImpactCoefficient impact_coefficient(double f_total_max, double w, double h, double rho, double v, double g,
                                     double theta);

}  // namespace analysis
