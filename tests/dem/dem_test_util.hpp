#pragma once
// Small helpers shared by the DEM tests.
#include <string>
#include <vector>

#include "dem/dem_system.hpp"

namespace dem_test {

inline dem::Material material(double young, double e, double mu, double mu_r = 0.0, double density = 2500.0,
                              double nu = 0.3, const std::string& name = "m") {
  return dem::Material{name, density, young, nu, e, mu, mu_r, 0.02};
}

// Runs until no contact is active any more (after at least one contact), max `max_steps`.
// Returns the number of steps with at least one contact.
inline int run_through_contact(dem::System& s, double dt, int max_steps) {
  int in_contact = 0;
  bool touched = false;
  for (int k = 0; k < max_steps; ++k) {
    s.step(dt);
    if (s.stats().contacts > 0) {
      touched = true;
      ++in_contact;
    } else if (touched) {
      break;
    }
  }
  return in_contact;
}

}  // namespace dem_test
