#pragma once
// A box of nx*ny*nz cells with one ghost layer on every side: the single indexing type of the
// lattice (DESIGN 5.1, 11). Cell (x,y,z) with x in [0, nx+1]; interior cells are 1..nx.
// Linear index = (z*sy + y)*sx + x, x fastest (SoA arrays are contiguous along x). Rows are
// padded to a multiple of 16 cells (one 64-byte line of floats) so that, with the population
// arrays offset by one element, every row's first interior cell starts a cache line: the
// kernel's streaming stores then write whole lines. Padding cells (x > nx+1) are never used.
#include <array>
#include <cstddef>
#include <cstdint>

namespace lbm {

struct Grid {
  int nx = 0, ny = 0, nz = 0;  // interior cells
  std::size_t sx = 0, sy = 0, sz = 0;  // with ghosts

  Grid() = default;
  Grid(int nx_, int ny_, int nz_)
      : nx(nx_), ny(ny_), nz(nz_), sx((std::size_t(nx_) + 2 + 15) / 16 * 16), sy(std::size_t(ny_) + 2),
        sz(std::size_t(nz_) + 2) {}

  std::size_t cells() const { return sx * sy * sz; }            // including ghosts
  std::size_t interior_cells() const { return std::size_t(nx) * ny * nz; }
  std::size_t index(int x, int y, int z) const { return (std::size_t(z) * sy + std::size_t(y)) * sx + std::size_t(x); }
  std::array<int, 3> coords(std::size_t i) const {
    return {int(i % sx), int((i / sx) % sy), int(i / (sx * sy))};
  }
  // Linear offset of the neighbour in lattice direction (cx,cy,cz).
  std::ptrdiff_t offset(int cx, int cy, int cz) const {
    return (std::ptrdiff_t(cz) * std::ptrdiff_t(sy) + cy) * std::ptrdiff_t(sx) + cx;
  }
  bool is_ghost(int x, int y, int z) const {
    return x == 0 || y == 0 || z == 0 || x == nx + 1 || y == ny + 1 || z == nz + 1;
  }
};

}  // namespace lbm
