#include "dem/breakage.hpp"

#include <cmath>
#include <limits>

namespace dem {

double uniform_from_key(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;
}

double crushing_force(const BreakageParams& b, double diameter, std::uint64_t id) {
  if (b.criterion == BreakageCriterion::none) return std::numeric_limits<double>::infinity();
  if (b.criterion == BreakageCriterion::impact_energy)  // Vogel & Peukert's survival exp(-sum) as a threshold
    return -std::log(uniform_from_key(b.seed * 0xD1B54A32D192ED03ull ^ id));
  double sigma = b.crushing_strength;
  if (b.weibull_modulus > 0.0) {
    const double u = uniform_from_key(b.seed * 0xD1B54A32D192ED03ull ^ id);
    sigma *= std::pow(-std::log(u), 1.0 / b.weibull_modulus);  // inverse CDF of Weibull(sigma_c, m)
  }
  return sigma * diameter * diameter;
}

}  // namespace dem
