#pragma once
// Particle-overlap watchdog (issue 9): the deepest overlap of any touching pair or particle-wall
// contact, relative to the smaller radius. A large one means the contacts are too soft for the
// loads (young_scale too small) or the DEM step too large to resolve the impact.
#include <cstdint>
#include <string>

#include "dem/dem_system.hpp"

namespace coupling {

struct DeepestOverlap {
  double ratio = 0;              // overlap / smaller radius (wall contacts: / particle radius)
  double overlap = 0;            // m
  std::uint64_t id = 0;          // particle
  std::int64_t other_id = -1;    // other particle, or -1 for a wall
  std::string wall;              // wall name when other_id < 0
};

// One pass over the neighbour pairs and the active walls (cost of one contact search).
DeepestOverlap deepest_overlap(const dem::System& sys);

// "" if ratio <= limit, else the watchdog message (step, particle ids, value, likely cause).
std::string overlap_message(const DeepestOverlap& o, double limit, long step, double time);

}  // namespace coupling
