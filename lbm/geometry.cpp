#include "lbm/geometry.hpp"

#include <algorithm>
#include <stdexcept>

namespace lbm {

Geometry::Geometry(Grid g, std::array<bool, 3> periodic, std::array<std::uint16_t, 6> face_wall)
    : grid_(g), periodic_(periodic), face_wall_(face_wall), wall_(g.cells(), kPadding) {
  const int n[3] = {g.nx, g.ny, g.nz};
  for (int z = 0; z <= g.nz + 1; ++z)
    for (int y = 0; y <= g.ny + 1; ++y)
      for (int x = 0; x <= g.nx + 1; ++x) {
        const int p[3] = {x, y, z};
        std::uint16_t v = kFluid;
        for (int a = 0; a < 3; ++a) {
          const bool lo = p[a] == 0, hi = p[a] == n[a] + 1;
          if (!lo && !hi) continue;
          if (periodic_[a]) {
            if (v == kFluid) v = kPeriodic;
          } else {
            // A ghost cell on any wall face is that wall (walls win over periodic images).
            const std::uint16_t id = face_wall[2 * a + (hi ? 1 : 0)];
            if (v >= kPeriodic) v = id;
          }
        }
        wall_[g.index(x, y, z)] = v;
        if (v < kPadding) wall_count_ = std::max<int>(wall_count_, v + 1);
      }
}

void Geometry::set_solid_box(int x0, int x1, int y0, int y1, int z0, int z1, std::uint16_t wall_id) {
  if (wall_id >= kPadding) throw std::invalid_argument("Geometry: wall id too large");
  x0 = std::max(x0, 1); y0 = std::max(y0, 1); z0 = std::max(z0, 1);
  x1 = std::min(x1, grid_.nx); y1 = std::min(y1, grid_.ny); z1 = std::min(z1, grid_.nz);
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) wall_[grid_.index(x, y, z)] = wall_id;
  wall_count_ = std::max<int>(wall_count_, wall_id + 1);
}

std::size_t Geometry::periodic_image(int x, int y, int z) const {
  const int n[3] = {grid_.nx, grid_.ny, grid_.nz};
  int p[3] = {x, y, z};
  for (int a = 0; a < 3; ++a) {
    if (!periodic_[a]) continue;
    if (p[a] == 0) p[a] = n[a];
    else if (p[a] == n[a] + 1) p[a] = 1;
  }
  return grid_.index(p[0], p[1], p[2]);
}

std::vector<Span> Geometry::fluid_spans() const {
  std::vector<Span> spans;
  for (int z = 1; z <= grid_.nz; ++z)
    for (int y = 1; y <= grid_.ny; ++y) {
      int x = 1;
      while (x <= grid_.nx) {
        while (x <= grid_.nx && wall_[grid_.index(x, y, z)] != kFluid) ++x;
        const int start = x;
        while (x <= grid_.nx && wall_[grid_.index(x, y, z)] == kFluid) ++x;
        if (x > start) spans.push_back({grid_.index(start, y, z), std::uint32_t(x - start)});
      }
    }
  return spans;
}

std::size_t Geometry::fluid_cells() const {
  std::size_t n = 0;
  for (const auto& s : fluid_spans()) n += s.length;
  return n;
}

}  // namespace lbm
