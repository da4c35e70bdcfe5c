#pragma once
// Per-cell storage of the rheology effect, owned by the fluid solver and allocated only when the
// scene enables it (DESIGN 8): the state byte (when any rheology/LES provider runs) and the
// viscosity multiplier and density fields (only with per_cell_fields, for the fines model).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace lbm {

// Cells whose tau was bounded during the last step (reported each output step, DESIGN 5.5).
struct RheologyStats {
  std::size_t cells = 0;         // fluid cells counted
  std::size_t capped = 0;        // at the viscosity cap / below the yield stress (unyielded)
  std::size_t clamped_high = 0;  // tau limited to tau_max
  std::size_t clamped_low = 0;   // tau limited to tau_min
  std::size_t clamped() const { return clamped_high + clamped_low; }
};

template <class T>
struct RheologyFields {
  std::vector<std::uint8_t> state;  // rheology::CellState bits per cell
  std::vector<T> multiplier;        // M per cell (dimensionless), 1 by default
  std::vector<T> density;           // rho_f / rho_ref per cell, 1 by default
};

}  // namespace lbm
