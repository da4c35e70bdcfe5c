#pragma once
// Periodic boundaries by ghost-layer copy, applied to the source buffer before the pull kernel.
// Only the populations a boundary cell pulls from the ghost are copied (c_i pointing inward).
// Axes are swept x, y, z, each sweep spanning the ghosts of the previous ones, so edge ghosts
// get the right images.
#include "lbm/d3q19.hpp"
#include "lbm/grid.hpp"
#include "lbm/populations.hpp"

namespace lbm {

template <class T>
void periodic_copy(const Grid& g, const std::array<bool, 3>& periodic, Populations<T>& f) {
  using namespace d3q19;
  const int n[3] = {g.nx, g.ny, g.nz};
  for (int a = 0; a < 3; ++a) {
    if (!periodic[a]) continue;
    // ranges of the two other axes: previous axes include their ghosts, later ones do not
    const int b = (a + 1) % 3, cax = (a + 2) % 3;
    auto lo = [&](int ax) { return ax < a ? 0 : 1; };
    auto hi = [&](int ax) { return ax < a ? n[ax] + 1 : n[ax]; };
#pragma omp parallel for collapse(2) schedule(static)
    for (int q = lo(cax); q <= hi(cax); ++q)
      for (int p = lo(b); p <= hi(b); ++p) {
        int ghost_lo[3], ghost_hi[3], src_lo[3], src_hi[3];
        ghost_lo[b] = ghost_hi[b] = src_lo[b] = src_hi[b] = p;
        ghost_lo[cax] = ghost_hi[cax] = src_lo[cax] = src_hi[cax] = q;
        ghost_lo[a] = 0; src_lo[a] = n[a];
        ghost_hi[a] = n[a] + 1; src_hi[a] = 1;
        const std::size_t gl = g.index(ghost_lo[0], ghost_lo[1], ghost_lo[2]);
        const std::size_t sl = g.index(src_lo[0], src_lo[1], src_lo[2]);
        const std::size_t gh = g.index(ghost_hi[0], ghost_hi[1], ghost_hi[2]);
        const std::size_t sh = g.index(src_hi[0], src_hi[1], src_hi[2]);
        for (int i = 1; i < Q; ++i) {
          if (c[i][a] == 1) f[i][gl] = f[i][sl];    // pulled by the cell at 1
          if (c[i][a] == -1) f[i][gh] = f[i][sh];   // pulled by the cell at n
        }
      }
  }
}

}  // namespace lbm
