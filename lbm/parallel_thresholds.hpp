#pragma once
// Sizes from which a loop of the fluid side enters its OpenMP region. Below them the loop runs on
// one thread: the work is smaller than a fork/join (a few microseconds here), as in the tests'
// small boxes. The defaults are those the kernels were tuned with (docs/performance.md); a scene
// sets them with [parallel] (docs/scene_schema.md), and `always()` makes every region threaded,
// so that a small test runs the code the main job runs (tests/threads). The DEM's counterpart is
// dem::Parameters::min_particles_per_thread.
#include <cstddef>

namespace lbm {

struct ParallelThresholds {
  std::size_t free_surface_cells = 32768;  // active cells: free-surface kernel, conversions, fills
  std::size_t periodic_ghosts = 4096;      // ghost cells of the periodic exchange
  std::size_t psm_slots = 2048;            // covered cells: PSM kernels (lbm/psm/psm_kernel.hpp)
  std::size_t fines_cells = 2048;          // work-list cells of the fines transport
  std::size_t coverage_slots = 4096;       // covered cells: the coupler's passes over the slots
  std::size_t coverage_contributions = 20000;  // (cell, sphere) overlaps: the force gather
  std::size_t coverage_spheres = 8;        // spheres whose overlaps the coupler computes

  static constexpr ParallelThresholds always() { return {0, 0, 0, 0, 0, 0, 0}; }
};

}  // namespace lbm
