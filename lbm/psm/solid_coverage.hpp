#pragma once
// Generic per-cell solid contributions for the partially saturated collision (DESIGN 7.1; issue 6).
// lbm/ never sees a particle: coupling/ fills, once per fluid step, the list of covered cells and,
// per covered cell ("slot"), the moments of its solid contributions s (lattice units)
//   E   = sum_s eps_s                      (total solid fraction, capped at 1: Owen et al. 2011),
//   EU  = sum_s eps_s u_s                  (3 components),
//   EUU = sum_s eps_s u_s u_s              (6: xx, yy, zz, xy, xz, yz); for a cell with one
//         contribution it is EU EU / E exactly, and double kernels form it so (psm::second_moments:
//         6 of the 10 input streams saved), reading it only near cells with two or more (mixed = 1),
// and splits the static fluid spans into `uncovered` (run by the plain kernel, unchanged) and
// `covered` spans (run by the PSM kernel). The weights B_s of Noble & Torczynski (1998) are formed
// in the kernel from E and the cell's own tau of this step (so rheology/LES stay fresh):
//   B = E (tau - 1/2) / ((1 - E) + (tau - 1/2)),   B_s = B eps_s / E   (see docs/psm.md, "several
// particles per cell": for one contribution this is exactly NT's B(eps_s)).
// The kernel returns per slot q = (B/E) rho and m = (B/E) rho u - F (u with the Guo half-force
// shift, F the cell's body-force density), from which coupling/ forms the force on contribution s:
//   F_s = sum_cells eps_s (m - q u_s) = sum_cells [B_s rho (u - u_s) - eps_s F]   (lattice,
// kinematic): the momentum the fluid gives s in the collision, and the body force on the fluid
// that s displaces handed back to s (buoyancy; lbm/psm/psm_kernel.hpp, docs/psm.md). F is folded
// into m so the kernel writes 4 numbers per slot, not 7 (memory traffic: docs/performance.md).
// All arrays are SoA and sized by the builder; nothing is allocated by the kernel.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "lbm/simd.hpp"
#include "lbm/span.hpp"

namespace lbm::psm {

struct CoveredSpan {
  std::size_t start;    // linear index of the first cell
  std::uint32_t length;
  std::uint32_t slot;   // slot of the first cell; the span's cells have consecutive slots
};

// How the solid fraction E of a cell weights the solid collision (DESIGN 7.1):
//  solid_fraction:   B = E (Rettinger & Ruede 2022 found it the more accurate choice);
//  noble_torczynski: B = E (tau - 1/2) / ((1 - E) + (tau - 1/2))  (Noble & Torczynski 1998, eq. 8).
// Measured here (tests/psm/test_drag.cpp, TRT, tau = 1): Zick & Homsy K within +1.7% at d = 12 and
// -2.1 / -8.8% at d = 8 with B = E, against -5 to -11% (d = 12) and -13 to -23% (d = 8) with NT.
enum class Weighting { solid_fraction, noble_torczynski };

// S: the type of the per-slot numbers, the population type of the solver the coverage is attached
// to (float slots for float populations: a covered cell then moves 56 bytes of solid data instead of
// 112, against 152 of populations; docs/performance.md).
// Whether the kernel forms EUU = EU EU / E for single-contribution cells rather than read it: in
// double it saves 48 of the ~430 bytes a covered cell moves (bench_psm, TRT, 2 threads: 1.56x ->
// 1.44x of the plain core); the float kernel is less bound by memory and gained nothing from it
// (1.28x -> 1.31x, medians of 4 alternating runs), so float reads EUU everywhere.
template <class S>
inline constexpr bool forms_single_second_moments = std::is_same_v<S, double>;

template <class S>
struct SolidCoverageOf {
  using value_type = S;
  Weighting weighting = Weighting::solid_fraction;
  std::vector<Span> uncovered;        // work list of the plain kernel
  std::vector<CoveredSpan> covered;   // work list of the PSM kernel
  std::size_t slots = 0;              // number of covered cells
  std::size_t parallel_slots = 2048;  // the PSM kernels are threaded above this many slots
                                      // (lbm::ParallelThresholds::psm_slots, set by the owner)
  // inputs per slot
  std::vector<S> E;
  std::vector<S> EU[3];
  std::vector<S> EUU[6];               // double: read only near mixed = 1
  // Drag closure (coupling/psm/drag_closure.hpp): the solid weight B = sum_s k_s eps_s the kernel
  // reads in place of E, and EU, EUU weighted by k_s alike; E stays the solid fraction (fines,
  // displacement, output). Allocated only when `weighted`.
  bool weighted = false;
  std::vector<S> B;
  std::vector<std::uint8_t> mixed;     // 1: read EUU (two or more contributions share the cell, or
                                       // every cell where many are shared: psm_coupler.cpp)
  // outputs per slot, written by the PSM kernel
  std::vector<S> q;
  std::vector<S> m[3];   // (B/E) rho u - F: F the cell's body-force density (the buoyancy term)

  // With `mixed` set for the shared cells: where more than half of the groups of W consecutive
  // slots (a register's width of S) hold one, sets every flag, so the kernel reads EUU everywhere
  // and its branch between reading and forming is always taken, not mispredicted at random
  // (docs/performance.md, session 8). Float reads everywhere anyway.
  void read_everywhere_if_dense() {
    if constexpr (forms_single_second_moments<S>) {
      constexpr std::size_t W = std::size_t(simd::Vec<S>::width);
      std::size_t groups = 0, shared_groups = 0;
      for (std::size_t s = 0; s < slots; s += W) {
        bool any = false;
        for (std::size_t t = s; t < std::min(s + W, slots) && !any; ++t) any = mixed[t] != 0;
        ++groups;
        shared_groups += any;
      }
      if (2 * shared_groups > groups) std::fill(mixed.begin(), mixed.begin() + std::ptrdiff_t(slots), std::uint8_t(1));
    }
  }

  // Grows the per-slot arrays to hold n slots (amortised: capacity is kept between steps), with at
  // least kPad slots past the last: a kernel's partial register loads a register's width of slots.
  static constexpr std::size_t kPad = 64;
  void resize(std::size_t n) {
    slots = n;
    if (E.size() >= n + kPad) return;
    const std::size_t cap = n + n / 2 + kPad;
    E.resize(cap);
    if (weighted) B.resize(cap);
    q.resize(cap);
    for (auto& a : EU) a.resize(cap);
    for (auto& a : EUU) a.resize(cap);
    mixed.resize(cap);
    for (auto& a : m) a.resize(cap);
  }
};
using SolidCoverage = SolidCoverageOf<double>;

}  // namespace lbm::psm
