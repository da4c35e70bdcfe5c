#pragma once
// Breakage of breakable particles (DESIGN section 6): a particle breaks when its breaking force
// exceeds its crushing force F_c = sigma d^2, sigma either the scene's crushing strength sigma_c
// or, with a Weibull modulus m > 0, a strength drawn per particle from the Weibull distribution
// P(sigma) = 1 - exp(-(sigma/sigma_c)^m), reproducibly from (seed, id). The breaking force is
//  - max_normal_force: the largest normal contact force, times force_scale (s^(-2/5) recovers
//    impact peaks at the real stiffness, but multiplies the static load of a resting column too);
//  - impact_force: the larger of the normal contact force as it is (a static load does not depend
//    on the stiffness) and, for each contact at its first step (overlap below two steps of its
//    approach: a resting contact never qualifies), the Hertz peak force of an impact
//    at its normal approach speed with the real stiffness (Johnson 1985, Contact Mechanics,
//    sec. 11.4: F_max = (4/3) Y* R*^(1/2) delta_max^(3/2), delta_max = (15 m* v^2 / (16 Y* R*^(1/2)))^(2/5);
//    dem/contact_laws.hpp hertz_peak_force). A softened contact lasts longer and peaks lower, but
//    the impact it stands for is the one the real grains feel; a grain at rest feels no impact.
#include <cstdint>

#include "dem/vec3.hpp"

namespace dem {

enum class BreakageCriterion { none, max_normal_force, impact_force };

struct BreakageParams {
  BreakageCriterion criterion = BreakageCriterion::none;
  double crushing_strength = 0.0;  // sigma_c [Pa]
  double weibull_modulus = 0.0;    // m; 0 = every particle has sigma_c
  std::uint64_t seed = 1;
  // Contact forces are multiplied by this before the comparison with F_c. With Young's modulus
  // scaled by s (Parameters::young_scale), Hertz impact peak forces scale as s^(2/5)
  // (F_max ~ Y*^(2/5) m*^(3/5) R*^(1/5) v^(6/5)) while static loads do not change: impact-driven
  // breakage at the real stiffness is recovered with force_scale = s^(-2/5); 1 compares raw forces.
  double force_scale = 1.0;
  // impact_force: the real Young's modulus over the simulated one (1 / Parameters::young_scale)
  double stiffness_ratio = 1.0;
};

struct BreakageEvent {
  std::uint64_t id = 0;  // stable global id of the broken particle
  double volume = 0.0;   // its solid volume [m^3], handed to the fines model
  Vec3 position, velocity;
  int material = 0;
  double time = 0.0;      // simulation time at the end of the step in which it broke
  double force = 0.0;     // the normal contact force that broke it [N]
};

// Crushing force of one particle of diameter d with global id `id`.
double crushing_force(const BreakageParams& b, double diameter, std::uint64_t id);

// Uniform deviate in (0, 1) from a 64-bit key (splitmix64), identical on every platform.
double uniform_from_key(std::uint64_t key);

}  // namespace dem
