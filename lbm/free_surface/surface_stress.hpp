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
// at q = 1/2 both are Koerner's h_i = 2 D - h_a.
#include <algorithm>

namespace lbm::fs {

// q for a link towards the gas along -c_i when the surface is the plane x + n (eps - 1/2) (n the unit
// normal, pointing to the gas; lbm/free_surface/free_surface_solver.hpp, surface_at_fill):
// q = (eps - 1/2) / (n . -c_i), clamped to [0, 1]; a link that does not point out of the surface
// (n . -c_i <= 0) keeps the midpoint, q = 1/2.
inline double surface_link_distance(double eps_minus_half, double n_towards_gas) {
  if (!(n_towards_gas > 1e-6)) return 0.5;
  return std::clamp(eps_minus_half / n_towards_gas, 0.0, 1.0);
}

// The interpolated anti-bounce-back above (hb is read only for q < 1/2). The solver takes q < 1/2
// only where the node behind x is a liquid cell, the midpoint (Koerner's rule) elsewhere. With
// interface cells behind too, the top of the collapsing Martin & Moyce column broke into spray at
// a/dx = 32 and left the back wall (the residual height's RMS error 0.26 against 0.08; docs/free_surface.md, "Stress at the
// surface").
template <class T>
inline T surface_link_population(T q, T ha, T hb, T hc, T D) {
  if (q < T(0.5)) return -T(2) * q * ha - (T(1) - T(2) * q) * hb + T(2) * D;
  const T r = T(1) / (T(2) * q);
  return -r * ha + (T(1) - r) * hc + T(2) * r * D;
}

}  // namespace lbm::fs
