#pragma once
// Time-step safety (DESIGN section 6): the DEM step must resolve both the Rayleigh wave time of
// the smallest particle and the Hertz contact duration of the stiffest/fastest impact.
#include <string>
#include <vector>

#include "dem/material.hpp"

namespace dem {

// Rayleigh time T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766), G = Y / (2 (1 + nu))
// (Li, Xu & Thornton 2005, Powder Technol. 160:219; the form LIGGGHTS checks against).
double rayleigh_time(double radius, double density, double young, double poisson);

struct TimeStepPolicy {
  double expected_impact_speed = 2.0;  // relative impact speed used for the Hertz time [m/s]
  double rayleigh_fraction = 0.2;      // dt <= rayleigh_fraction * T_R (LIGGGHTS warns above 20%)
  double hertz_fraction = 0.05;        // dt <= hertz_fraction * t_c (>= 20 steps per contact)
};

struct TimeStepLimits {
  double rayleigh_time = 0.0;  // smallest over particle types present
  double hertz_time = 0.0;     // smallest over particle-particle and particle-wall pairs present
  double dt_max = 0.0;         // min(rayleigh_fraction T_R, hertz_fraction t_c)
  std::string rayleigh_what, hertz_what;  // which material / pair limits
};

// `min_radius[m]` is the smallest radius of material m among the particles (<= 0: not present as
// a particle); `wall_materials` lists materials used by walls. Young's moduli are scaled by
// young_scale, as in the contacts.
TimeStepLimits time_step_limits(const std::vector<Material>& mats, const std::vector<double>& min_radius,
                                const std::vector<int>& wall_materials, double young_scale,
                                const TimeStepPolicy& policy);

// Throws std::invalid_argument with the numbers when dt exceeds limits.dt_max.
void check_time_step(double dt, const TimeStepLimits& limits, const TimeStepPolicy& policy);

}  // namespace dem
