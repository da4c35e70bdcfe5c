#pragma once
// The BGK/TRT collision with Guo forcing, optionally with the partially saturated solid term
// (lbm/psm/psm_kernel.hpp), without a separate equilibrium: per opposite pair (i, ibar = i + 9) on
// the half sum and half difference sig = (s_i + s_ibar)/2, del = (s_i - s_ibar)/2 of the pulled
// shifted populations, in place (then s_i = sig + del, s_ibar = sig - del). For the kernels whose
// relaxation rate is fixed (the providers of lbm/relaxation.hpp need the equilibrium; they use
// lbm/equilibrium.hpp and lbm/collision.hpp, which this reproduces up to round-off).
//
// With seq_i = e + d, seq_ibar = e - d (e = w [drho + rho (4.5 (c.u)^2 - 1.5 u.u)], d = 3 w rho c.u),
// the Guo parts S+ = w (9 (c.u)(c.F) - 3 u.F), S- = 3 w c.F (lbm/collision.hpp), the solid weight
// B = beta E, BU = beta EU, BUU = beta EUU, a+ = (1 - B) w+, a- = (1 - B) w-, f+ = (1 - B)(1 - w+/2),
// f- = (1 - B)(1 - w-/2), the update
//   s_i <- s_i + (1 - B) d_i + B (s_ibar - s_i - seq_ibar) + w_i [B drho + rho (3 c.BU + 4.5 c c : BUU - 1.5 tr BUU)]
// (d_i the fluid collision's change) reads, summed and differenced over the pair,
//   sig' = sig (1 - a+) + e (a+ - B) + f+ S+ + w [B drho + rho (4.5 c c : BUU - 1.5 tr BUU)]
//   del' = del (1 - a- - 2B) + d (a- + B) + f- S- + 3 w rho c.BU
// which collects into per-cell factors: a pair costs ~11 operations without the solid, ~18 with it,
// against ~22 and ~40 for equilibrium + collision. BGK is TRT with w- = w+. Without the solid
// (solid = false) B = 0 and the solid arguments are not read.
#include "lbm/d3q19.hpp"
#include "lbm/lattice_sums.hpp"

namespace lbm {

template <bool forced, bool solid, class U>
[[gnu::always_inline]] inline void pair_collide(U* s, U drho, U rho, const U* u, const U* F, U omega_p, U omega_m,
                                                U B = U(0), const U* bu = nullptr, const U* buu = nullptr) {
  using namespace d3q19;
  const U usq = U(1.5) * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  const U uF = forced ? u[0] * F[0] + u[1] * F[1] + u[2] * F[2] : U(0);
  const U kp = U(1) - U(0.5) * omega_p, km = U(1) - U(0.5) * omega_m;
  const U keep = solid ? U(1) - B : U(1);
  const U tr = solid ? U(1.5) * (buu[0] + buu[1] + buu[2]) : U(0);
  {  // rest population: c = 0, opposite of itself
    const U seq0 = U(w[0]) * (drho - rho * usq);
    U d0 = -omega_p * (s[0] - seq0);
    if constexpr (forced) d0 += kp * U(w[0]) * U(-3) * uF;
    if constexpr (solid) s[0] = s[0] + keep * d0 + (B * (-seq0) + U(w[0]) * (B * drho - rho * tr));
    else s[0] = s[0] + d0;
  }
  const U ap = solid ? keep * omega_p : omega_p, am = solid ? keep * omega_m : omega_m;
  const U fp = solid ? keep * kp : kp, fm = solid ? keep * km : km;
  const U gp = U(0.5) * (U(1) - ap), gm = solid ? U(0.5) * (U(1) - am) - B : U(0.5) * (U(1) - am);
  const U hp = solid ? ap - B : ap, hm = solid ? am + B : am;
  // sig' = sig gp + K_w + L_w (hp (c.u)^2 + c c : BUU) [+ P_w (c.u)(c.F)],
  // del' = del gm + R_w (hm c.u + c.BU) [+ Qf_w c.F], for the two weights w1 (axes), w2 (diagonals)
  U base = solid ? (hp + B) * drho - rho * (hp * usq + tr) : hp * (drho - rho * usq);
  if constexpr (forced) base = base - U(3) * fp * uF;
  const U K[2] = {U(w[1]) * base, U(w[4]) * base};
  const U L[2] = {U(4.5 * w[1]) * rho, U(4.5 * w[4]) * rho};
  const U R[2] = {U(3 * w[1]) * rho, U(3 * w[4]) * rho};
  const U Lh[2] = {L[0] * hp, L[1] * hp}, Rh[2] = {R[0] * hm, R[1] * hm};  // without the solid
  const U P[2] = {U(9 * w[1]) * fp, U(9 * w[4]) * fp};
  const U Qf[2] = {U(3 * w[1]) * fm, U(3 * w[4]) * fm};
  for_q<9>([&](auto k) __attribute__((always_inline)) {
    constexpr int i = k + 1, o = i + 9, cls = i <= 3 ? 0 : 1;
    static_assert(w[i] == (cls == 0 ? w[1] : w[4]));
    const U cu = cdot<i>(u);
    U even, odd;
    if constexpr (solid) {
      even = K[cls] + L[cls] * (hp * (cu * cu) + ccdot<i>(buu));
      odd = R[cls] * (hm * cu + cdot<i>(bu));
    } else {
      even = K[cls] + Lh[cls] * (cu * cu);
      odd = Rh[cls] * cu;
    }
    if constexpr (forced) {
      const U cF = cdot<i>(F);
      even = even + P[cls] * (cu * cF);
      odd = odd + Qf[cls] * cF;
    }
    const U sig = (s[i] + s[o]) * gp + even;
    const U del = (s[i] - s[o]) * gm + odd;
    s[i] = sig + del;
    s[o] = sig - del;
  });
}

}  // namespace lbm
