#pragma once
// The water of a free-surface run with particles (DESIGN 7.3; issue 24, cause 1).
//
// In the partially saturated method the lattice liquid fills the particles' volume too: particles
// are porous to the free surface (lbm/free_surface/free_surface_solver.hpp). The lattice liquid is
// therefore the water plus the solids inside it, and its water is
//   W = sum over liquid and interface cells of m (1 - E)  +  the mass in flight,
// in lattice units (m the cell's lattice mass, E its PSM solid fraction; the mass in flight, not yet
// spread over the interface, counts as water). Streaming and the free surface conserve sum m, not W:
// a sphere that sinks into the liquid raises sum m E and takes its volume out of the water (the
// surface stays where it was), and one that leaves the liquid leaves its volume behind as water
// (the slope runs' ponds held the grains' volume as water).
//
// Displacement (scene key coupling.displacement) keeps W at its initial value plus the volume of
// the grains broken since (their fines stay in the fluid, seed Eq. 1): after each fluid step the
// difference is put in flight, and the next step spreads it equally over the interface cells
// (lbm/free_surface/free_surface_solver.hpp, step 5). The surface then rises by the volume of the
// solids that enter the liquid and falls by the volume of those that leave it.
// Limit: the volume goes back to the surface as a whole, not next to the particle that displaced it:
// the level of one connected body of water is right, the shape of the bulge round a sinking sphere
// is not, and separate bodies of water (a pond and a thin sheet) exchange the displaced volume.
#include <cstddef>
#include <cstdint>

#include "lbm/psm/solid_coverage.hpp"

namespace coupling {

// W of the free-surface solver `fs` under the coverage `cov` (lattice mass). The sums run in a
// fixed order, so W does not depend on the thread count.
template <class FreeSurface, class S>
double water_volume(const FreeSurface& fs, const lbm::psm::SolidCoverageOf<S>& cov) {
  double solid = 0.0;
  for (const auto& sp : cov.covered)
    for (std::uint32_t k = 0; k < sp.length; ++k) {
      const std::size_t cell = sp.start + k;
      if (fs.holds_fluid(cell)) solid += fs.mass(cell) * double(cov.E[sp.slot + k]);
    }
  return fs.total_mass() - solid;
}

}  // namespace coupling
