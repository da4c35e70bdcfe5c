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

#include "lbm/ordered_sum.hpp"
#include "lbm/psm/solid_coverage.hpp"

namespace coupling {

// W of the free-surface solver `fs` under the coverage `cov` (lattice mass). The sums run in a
// fixed association (lbm/ordered_sum.hpp), so W does not depend on the thread count; threaded on
// the free surface's own threshold (taken after every fluid step when the particles displace water).
template <class FreeSurface, class S>
double water_volume(const FreeSurface& fs, const lbm::psm::SolidCoverageOf<S>& cov) {
  const double solid = lbm::ordered_sum(
      cov.covered.size(),
      [&](std::size_t s) {
        const auto& sp = cov.covered[s];
        double r = 0.0;
        for (std::uint32_t k = 0; k < sp.length; ++k) {
          const std::size_t cell = sp.start + k;
          if (fs.holds_fluid(cell)) r += fs.mass(cell) * double(cov.E[sp.slot + k]);
        }
        return r;
      },
      fs.active_cells() > fs.params().parallel.free_surface_cells);
  return fs.total_mass() - solid;
}

}  // namespace coupling
