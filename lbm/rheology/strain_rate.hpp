#pragma once
// Local strain rate from the non-equilibrium momentum flux, with the Guo forcing correction
// (DESIGN 5.5). With Guo forcing the Chapman-Enskog viscous stress is (Guo, Zheng & Shi 2002;
// Krueger et al. 2017, "The Lattice Boltzmann Method", ch. 6, stress tensor in the presence of forces)
//   sigma = -(1 - 1/(2 tau)) [Pi^neq + (u F + F u)/2],   Pi^neq = sum_i c_i c_i (f_i - f_i^eq),
// and sigma = 2 rho c_s^2 (tau - 1/2) S, hence
//   S = -(3 / (2 rho tau)) Pc,   Pc = Pi^neq + (u F + F u)/2,
//   gamma_dot = sqrt(2 S:S) = b / tau  with  b = (3 / (2 rho)) sqrt(2 Pc:Pc).
// Check of the sign: in a uniform flow accelerated by a uniform force, the second moment of one
// BGK step gives Pi^neq' = (1 - w) Pi^neq - (w/2)(uF + Fu), whose fixed point is -(uF + Fu)/2, so
// Pc vanishes as it must (no strain); tests/rheology asserts it.
// T is a scalar or a simd::Vec of cells.
// b depends only on the pre-collision state of the cell, not on tau: every provider solves its
// scalar equation for tau given b.
#include <cmath>

#include "lbm/d3q19.hpp"
#include "lbm/simd.hpp"

namespace lbm::rheology {

// The six independent components of Pc (xx, yy, zz, xy, xz, yz).
template <class T>
[[gnu::always_inline]] inline void corrected_neq_flux(const T* s, const T* seq, const T* u, const T* F, T* P) {
  using namespace d3q19;
  T n[Q];
#pragma GCC unroll 19
  for (int i = 0; i < Q; ++i) n[i] = s[i] - seq[i];
  // sum_i c_i c_i n_i without its zero terms (lbm/lattice_sums.hpp)
  const T xx = moment2<0, 0>(n), yy = moment2<1, 1>(n), zz = moment2<2, 2>(n);
  const T xy = moment2<0, 1>(n), xz = moment2<0, 2>(n), yz = moment2<1, 2>(n);
  P[0] = xx + u[0] * F[0];
  P[1] = yy + u[1] * F[1];
  P[2] = zz + u[2] * F[2];
  P[3] = xy + T(0.5) * (u[0] * F[1] + u[1] * F[0]);
  P[4] = xz + T(0.5) * (u[0] * F[2] + u[2] * F[0]);
  P[5] = yz + T(0.5) * (u[1] * F[2] + u[2] * F[1]);
}

// b = tau * gamma_dot = (3/(2 rho)) sqrt(2 Pc:Pc), lattice units.
template <class T>
inline T strain_rate_times_tau(const T* s, const T* seq, T rho, const T* u, const T* F) {
  T P[6];
  corrected_neq_flux(s, seq, u, F, P);
  const T pp = P[0] * P[0] + P[1] * P[1] + P[2] * P[2] + T(2) * (P[3] * P[3] + P[4] * P[4] + P[5] * P[5]);
  return T(1.5) / rho * simd::sqrt(T(2) * pp);
}

}  // namespace lbm::rheology
