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
// impact_energy compares no force. Each impact (a contact's first step: the pair did not overlap
// one step before, dn < -v_n dt) hands the grain its share of the collision energy,
// W = s (1/2) m* v_n^2 / m per unit mass (s: PairProperties::energy_share), and the grain breaks
// with Vogel & Peukert's (2003, Powder Technol. 129:101, Eq. 10) probability over its impacts,
//   P = 1 - exp(-f_Mat x sum_k (W_k - W_m,min)+),   x W_m,min = const (the material's),
// x its diameter. Drawn once per grain: a threshold T = -ln u, u uniform from (seed, id); the grain
// breaks when the sum reaches T (the same law as a draw per impact, reproducible). The collision
// energy does not depend on the contact stiffness, so the softened DEM (young_scale) needs no
// rescaling, and a resting or slowly loaded grain never breaks, however heavy its load.
#include <cstdint>

#include "dem/vec3.hpp"

namespace dem {

enum class BreakageCriterion { none, max_normal_force, impact_force, impact_energy };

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
  // impact_energy (Vogel & Peukert 2003): f_Mat [kg/(J m)] and x W_m,min [J m/kg]
  double f_mat = 0.0;
  double xw_min = 0.0;
};

struct BreakageEvent {
  std::uint64_t id = 0;  // stable global id of the broken particle
  double volume = 0.0;   // its solid volume [m^3], handed to the fines model
  Vec3 position, velocity;
  int material = 0;
  double time = 0.0;      // simulation time at the end of the step in which it broke
  double force = 0.0;     // the normal contact force that broke it [N] (impact_energy: its last step's impact damage)
};

// The breakage threshold of one particle of diameter d with global id `id`: its crushing force
// F_c [N] for the force criteria; for impact_energy the exponent T = -ln u its impacts must sum to.
double crushing_force(const BreakageParams& b, double diameter, std::uint64_t id);

// impact_energy: the exponent one impact adds, f_Mat x (W - W_m,min)+, for a grain of diameter x
// that takes the mass-specific energy W [J/kg].
inline double impact_damage(const BreakageParams& b, double diameter, double specific_energy) {
  const double excess = specific_energy - b.xw_min / diameter;
  return excess > 0.0 ? b.f_mat * diameter * excess : 0.0;
}

// Uniform deviate in (0, 1) from a 64-bit key (splitmix64), identical on every platform.
double uniform_from_key(std::uint64_t key);

}  // namespace dem
