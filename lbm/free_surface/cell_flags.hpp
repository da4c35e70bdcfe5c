#pragma once
// Cell types of the free-surface model (DESIGN 5.4; Koerner et al. 2005, sec. 3; Thuerey 2007, ch. 4).
// One byte per cell. The four types are exclusive; the transient bits exist only between the
// conversion marking and the end of a step (they are never seen by the stream-collide kernel),
// except kSolid, which exists only while the kernel runs (partially saturated cells).
#include <cstddef>
#include <cstdint>
#include <cstring>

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

// The first x in [x, end) whose flag has any of `bits` (want = true) or none of them (want =
// false), else end: eight flags a word (the flag array must be readable 7 bytes past end; bits < 128).
inline std::size_t find_flag(const std::uint8_t* flags, std::size_t x, std::size_t end, std::uint8_t bits, bool want) {
  const std::uint64_t pattern = 0x0101010101010101ull * bits;
  while (x < end) {
    std::uint64_t w;
    std::memcpy(&w, flags + x, 8);
    w &= pattern;
    // want none: the bytes of w that are zero (the lowest such byte is found exactly)
    if (!want) w = (w - 0x0101010101010101ull) & ~w & 0x8080808080808080ull;
    if (w) {
      const std::size_t k = x + std::size_t(__builtin_ctzll(w) / 8);
      return k < end ? k : end;
    }
    x += 8;
  }
  return end;
}

// Rule for the gas-side reconstruction of populations (Koerner et al. 2005, eq. 10 and below).
enum class Reconstruction {
  gas_links,    // only the populations that would stream in from gas cells
  gas_and_normal,  // also those arriving from the gas side of the surface (c_i . n < 0, n = -grad fill)
};

}  // namespace lbm::fs
