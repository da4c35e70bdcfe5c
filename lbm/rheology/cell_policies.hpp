#pragma once
// Small policies the relaxation providers are composed of (DESIGN 2: chosen once per scene, no
// per-cell branch on the model):
//   cell scale  a(cell) = M(cell) / rho_f(cell): viscosity multiplier over density, so that the
//               kinematic viscosity of a cell is nu = a mu(gamma_dot) (DESIGN 5.5, nu = mu_f/rho_f);
//   yield       with PerCellYieldFields the cell's own yield stress Y(cell) (fines, seed Eq. 4 with a
//               concentration law; coupling/fines): the law's yield stress becomes Y / M in the cell,
//               so that a tau_0 = Y / rho_f while the rest of the law keeps a = M / rho_f;
//   flags       a per-cell byte recording whether the cell is unyielded/capped or clamped, written by
//               the cell's own thread (race-free) and counted only when an output step asks.
#include <cstddef>
#include <cstdint>

#include "lbm/simd.hpp"

namespace lbm::rheology {

// Bits of the per-cell state byte.
enum CellState : std::uint8_t {
  kYielded = 0,
  kCapped = 1,        // apparent viscosity at the regularisation cap, or stress below the yield stress
  kClampedHigh = 2,   // tau limited to tau_max
  kClampedLow = 4,    // tau limited to tau_min
};

template <class T>
struct UniformCells {
  static constexpr bool per_cell = false;
  static constexpr bool own_yield = false;
  inline T operator()(std::size_t) const { return T(1); }
  template <class U>
  inline U at(std::size_t) const { return U(1); }
};

template <class T>
struct PerCellFields {
  static constexpr bool per_cell = true;
  static constexpr bool own_yield = false;
  const T* multiplier;  // M, dimensionless
  const T* density;     // rho_f / rho_ref
  inline T operator()(std::size_t c) const { return multiplier[c] / density[c]; }
  // the same for the cells c .. c + width of a register (U = simd::Vec<T>), or one cell (U = T)
  template <class U>
  inline U at(std::size_t c) const { return simd::load<U>(multiplier + c) / simd::load<U>(density + c); }
};

// M and rho_f as PerCellFields, and the yield stress Y per cell (lattice stress; the law's
// tau_0 in the cell is Y / M).
template <class T>
struct PerCellYieldFields {
  static constexpr bool per_cell = true;
  static constexpr bool own_yield = true;
  const T* multiplier;
  const T* density;
  const T* yield;
  inline T operator()(std::size_t c) const { return multiplier[c] / density[c]; }
  inline T yield_over_multiplier(std::size_t c) const { return yield[c] / multiplier[c]; }
};

struct NoFlags {
  inline void operator()(std::size_t, std::uint8_t) const {}
  inline void lane(std::size_t, std::uint8_t) const {}
};

// The state byte of a cell. A register form writes one per lane through lane(), which keeps to the
// cells below `end`: a kernel that updates a partial register at the end of its work unit (a span)
// sets end to the unit's end (lbm::bound_state_writes), so that the lanes past it, cells of another
// thread's unit, are not written.
struct CellFlags {
  std::uint8_t* state;
  std::size_t end = SIZE_MAX;
  inline void operator()(std::size_t c, std::uint8_t v) const { state[c] = v; }
  inline void lane(std::size_t c, std::uint8_t v) const {
    if (c < end) state[c] = v;
  }
};

}  // namespace lbm::rheology
