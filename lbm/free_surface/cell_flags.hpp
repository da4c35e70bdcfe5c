#pragma once
// Cell types of the free-surface model (DESIGN 5.4; Koerner et al. 2005, sec. 3; Thuerey 2007, ch. 4).
// One byte per cell. The four types are exclusive; the transient bits exist only between the
// conversion marking and the end of a step (they are never seen by the stream-collide kernel),
// except kSolid, which exists only while the kernel runs (partially saturated cells).
#include <cstdint>

namespace lbm::fs {

enum CellFlag : std::uint8_t {
  kGas = 1,        // empty: atmosphere at rho_G, no populations, no mass
  kLiquid = 2,     // full: fill 1, mass = rho
  kInterface = 4,  // partially filled: 0 <= fill <= 1, mass = fill * rho (+ held excess, see solver)
  kWall = 8,       // obstacle: half-way bounce-back, no mass exchange, never converts
  kTypeMask = 15,
  kToFill = 16,    // interface marked to become liquid in this step
  kToEmpty = 32,   // interface marked to become gas in this step
  kNew = 64,       // interface created from gas in this step (Thuerey 2007, sec. 4.4.2)
  kSolid = 128,    // liquid/interface cell covered by particles (PSM), set only during the kernel
};

// Rule for the gas-side reconstruction of populations (Koerner et al. 2005, eq. 10 and below).
enum class Reconstruction {
  gas_links,    // only the populations that would stream in from gas cells
  gas_and_normal,  // also those arriving from the gas side of the surface (c_i . n < 0, n = -grad fill)
};

}  // namespace lbm::fs
