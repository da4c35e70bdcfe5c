#pragma once
// The free surface's pressure and stress-free condition at the surface's position along a gas link
// (issue 23): linearly interpolated anti-bounce-back. Koerner et al. (2005) impose the condition at
// the link midpoint, wherever the surface lies in the cell, which is first order (Bogner, Ammer &
// Ruede 2015, J. Comput. Phys. 297: 1-12): a film whose top cell is half full flows as if it reached
// that cell's gas face (tests/free_surface/test_film.cpp). Here the condition sits where the fill
// puts the surface, as Bouzidi, Firdaouss & Lallemand (2001, Phys. Fluids 13: 3452) place a wall for
// bounce-back, with the sign of the reflected part reversed (anti-bounce-back keeps the even part,
// the pressure and the zero stress, and reflects the odd part).
//
// Notation, for a link i whose source x - c_i is gas, in the solver's shifted populations h = f - w:
//   h_a = h_ibar*(x)        the post-collision population of x heading into the gas,
//   h_b = h_ibar*(x + c_i)  that of the fluid node behind x, heading towards x,
//   h_c = h_i*(x)           that of x heading away from the gas,
//   D   = f_i^eq,+(rho_G, u) - w_i, the even part of the gas equilibrium at the surface,
//   q   the surface's distance from x along -c_i, in link lengths.
//   q <  1/2: h_i = -2q h_a - (1 - 2q) h_b + 2 D,
//   q >= 1/2: h_i = -h_a / (2q) + (2q - 1) / (2q) h_c + D / q;
// at q = 1/2 both are Koerner's h_i = 2 D - h_a. The q < 1/2 branch is taken only where the node
// behind x is a liquid cell: with interface cells behind too, the top of the collapsing Martin &
// Moyce column broke into spray at a/dx = 32 and left the back wall (the residual height's RMS
// error 0.26 against 0.08; docs/free_surface.md, "Stress at the surface").
#include "lbm/simd.hpp"

namespace lbm::fs {

// Written once for a cell (U = double) and a register of cells (U = simd::Vec<double>), branch-free.
//
// q for a link towards the gas along -c_i when the surface is the plane x + n (eps - 1/2) (n the
// normal, pointing to the gas, of length nn; lbm/free_surface/free_surface_solver.hpp,
// surface_at_fill): q = (eps - 1/2) / (n/nn . -c_i), clamped to [0, 1]. The midpoint, q = 1/2, where
// the cell has no normal (nn <= 1e-9), where the link does not point out of the surface
// (n . -c_i <= 1e-6 nn), and where q < 1/2 but the node behind x is not liquid (behind_liquid 0).
template <class U>
[[gnu::always_inline]] inline U surface_link_distance(U eps_minus_half, U c_dot_n, U nn, U behind_liquid) {
  using simd::select;
  const U half(0.5), has = nn - U(1e-9);
  const U den = -c_dot_n / select(has, nn, U(1));
  const U q = simd::clamp(eps_minus_half / select(den - U(1e-6), den, U(1)), U(0), U(1));
  const U qs = select(has, select(den - U(1e-6), q, half), half);
  return select(half - qs, select(behind_liquid, qs, half), qs);
}

// The interpolated anti-bounce-back above (hb is used only where q < 1/2).
template <class U>
[[gnu::always_inline]] inline U surface_link_population(U q, U ha, U hb, U hc, U D) {
  using simd::select;
  const U one(1), two(2), half(0.5);
  const U lo = -two * q * ha - (one - two * q) * hb + two * D;
  const U r = one / (two * select(q - half, q, half));
  const U hi = -r * ha + (one - r) * hc + two * r * D;
  return select(half - q, lo, hi);
}

}  // namespace lbm::fs
