#pragma once
// Builds the DEM of a scene: materials, the channel walls (bed, sides, back, gate, barrier, end)
// and the particles of the release box (DESIGN sections 6, 8; seed Fig. 2, Tables 1-2).
#include <memory>
#include <string>
#include <vector>

#include "coupling/scene.hpp"
#include "dem/dem_system.hpp"

namespace coupling {

struct DemSetup {
  std::unique_ptr<dem::System> system;
  double dt = 0;                     // DEM step [s]
  int barrier_wall = -1;             // index of the barrier among the walls
  std::string packing_report;        // what the packing did (counts, fraction, settling)
};

// Throws SimulationError (coupling/simulation.hpp) with the scene key on refusals.
DemSetup build_dem(const scene::Scene& s);

}  // namespace coupling
