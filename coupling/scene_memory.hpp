#pragma once
// What a scene would allocate, estimated from the scene alone before anything is allocated (issue
// 9: absurd sizes are refused with the memory they would need). Per lattice cell it counts the
// arrays the enabled solvers hold, at the scene's precision: populations (two buffers), geometry,
// free-surface fields (flags, mass, fill, density, velocity), PSM slot maps, per-cell density and
// viscosity, fines (volume, fraction, E, transport scratch). Per particle: the DEM (a rough 600 B
// with lists and histories) and, coupled, the PSM coverage of the cells its sphere touches.
#include <string>

#include "coupling/scene.hpp"

namespace scene {

struct MemoryEstimate {
  double cells = 0;                // lattice cells, ghosts and row padding included (0 without fluid)
  double bytes_per_cell = 0;
  double particles = 0;
  double bytes_per_particle = 0;
  double fluid() const { return cells * bytes_per_cell; }
  double solids() const { return particles * bytes_per_particle; }
  double total() const { return fluid() + solids(); }
};

MemoryEstimate estimate_memory(const Scene& s);

// Memory this process may use [bytes]: the physical memory, or the cgroup limit when lower;
// 16 GB when neither can be read.
struct MemoryCap {
  double bytes = 16e9;
  std::string source = "assumed (physical memory unknown)";
};
MemoryCap memory_cap();

}  // namespace scene
