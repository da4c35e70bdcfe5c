#pragma once
// Which cells are fluid and which are walls, per cell, for a box with a ghost layer (DESIGN 5.3).
// Faces of the box are either periodic or a wall (the ghost layer is then the wall); interior
// boxes of cells can be made solid (a barrier). Each wall has an id so that the force on it can
// be recorded separately, and a velocity for moving-wall bounce-back.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "lbm/grid.hpp"
#include "lbm/stream_collide.hpp"

namespace lbm {

enum class Face : int { x_min = 0, x_max, y_min, y_max, z_min, z_max };

class Geometry {
 public:
  static constexpr std::uint16_t kFluid = 0xFFFF;     // interior fluid cell
  static constexpr std::uint16_t kPeriodic = 0xFFFE;  // ghost cell filled by the periodic copy
  static constexpr std::uint16_t kPadding = 0xFFFD;   // row padding beyond the ghost layer, never used

  // face_wall[f] is the wall id of face f; periodic axes ignore it.
  Geometry(Grid g, std::array<bool, 3> periodic, std::array<std::uint16_t, 6> face_wall);

  const Grid& grid() const { return grid_; }
  const std::array<bool, 3>& periodic() const { return periodic_; }
  std::uint16_t wall(std::size_t cell) const { return wall_[cell]; }
  bool is_solid(std::size_t cell) const { return wall_[cell] < kPadding; }
  int wall_count() const { return wall_count_; }
  std::uint16_t face_wall(Face f) const { return face_wall_[int(f)]; }

  // Makes the interior cells [x0,x1]x[y0,y1]x[z0,z1] (inclusive, 1-based interior coords) solid.
  void set_solid_box(int x0, int x1, int y0, int y1, int z0, int z1, std::uint16_t wall_id);

  // The cell that a periodic ghost cell stands for (identity for others).
  std::size_t periodic_image(int x, int y, int z) const;

  // Maximal runs of consecutive interior fluid cells along x (the kernel's work list).
  std::vector<Span> fluid_spans() const;
  std::size_t fluid_cells() const;

 private:
  Grid grid_;
  std::array<bool, 3> periodic_;
  std::array<std::uint16_t, 6> face_wall_;
  std::vector<std::uint16_t> wall_;
  int wall_count_ = 0;
};

}  // namespace lbm
