#include "dem/timestep.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "dem/contact_laws.hpp"

namespace dem {

double rayleigh_time(double radius, double density, double young, double poisson) {
  const double g = young / (2.0 * (1.0 + poisson));
  return std::numbers::pi * radius * std::sqrt(density / g) / (0.1631 * poisson + 0.8766);
}

TimeStepLimits time_step_limits(const std::vector<Material>& mats, const std::vector<double>& min_radius,
                                const std::vector<int>& wall_materials, double young_scale,
                                const TimeStepPolicy& policy) {
  TimeStepLimits L;
  L.rayleigh_time = L.hertz_time = std::numeric_limits<double>::infinity();
  const PairTable table(mats, young_scale);
  const double v = policy.expected_impact_speed;
  auto mass = [&](int m) {
    const double r = min_radius[m];
    return mats[m].density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  };
  for (std::size_t a = 0; a < mats.size(); ++a) {
    if (!(min_radius[a] > 0.0)) continue;
    const double tr = rayleigh_time(min_radius[a], mats[a].density, mats[a].young * young_scale, mats[a].poisson);
    if (tr < L.rayleigh_time) {
      L.rayleigh_time = tr;
      L.rayleigh_what = "particles of '" + mats[a].name + "' (r = " + std::to_string(min_radius[a]) + " m)";
    }
    for (std::size_t b = a; b < mats.size(); ++b) {
      if (!(min_radius[b] > 0.0)) continue;
      const double ma = mass(a), mb = mass(b);
      const double ra = min_radius[a], rb = min_radius[b];
      const double tc = hertz_contact_time(ma * mb / (ma + mb), ra * rb / (ra + rb), table(a, b).y_eff, v);
      if (tc < L.hertz_time) {
        L.hertz_time = tc;
        L.hertz_what = "'" + mats[a].name + "'-'" + mats[b].name + "' impact";
      }
    }
    for (int w : wall_materials) {
      const double tc = hertz_contact_time(mass(a), min_radius[a], table(a, w).y_eff, v);
      if (tc < L.hertz_time) {
        L.hertz_time = tc;
        L.hertz_what = "'" + mats[a].name + "' on wall material '" + mats[w].name + "'";
      }
    }
  }
  L.dt_max = std::min(policy.rayleigh_fraction * L.rayleigh_time, policy.hertz_fraction * L.hertz_time);
  return L;
}

void check_time_step(double dt, const TimeStepLimits& L, const TimeStepPolicy& policy) {
  if (dt > 0.0 && dt <= L.dt_max) return;
  std::ostringstream s;
  s << "DEM time step dt = " << dt << " s refused: Rayleigh time T_R = " << L.rayleigh_time << " s ("
    << L.rayleigh_what << "), allowed " << policy.rayleigh_fraction << " T_R = " << policy.rayleigh_fraction * L.rayleigh_time
    << " s; Hertz contact time at " << policy.expected_impact_speed << " m/s t_c = " << L.hertz_time << " s ("
    << L.hertz_what << "), allowed " << policy.hertz_fraction << " t_c = " << policy.hertz_fraction * L.hertz_time
    << " s. Use dt <= " << L.dt_max << " s or scale Young's modulus down.";
  throw std::invalid_argument(s.str());
}

}  // namespace dem
