#pragma once
// The solid term of the partially saturated collision (Noble & Torczynski 1998; several
// contributions per cell after Owen, Leonardi & Feng 2011, eq. 28-33): the per-cell solid moments
// as the cell update reads them (lbm/cell_update.hpp), the weight beta = B/E, the fused collision
// and the per-slot outputs q, m. The formulas and their derivation: lbm/psm/psm_kernel.hpp (the
// kernels), lbm/pair_collide.hpp (the pair form), docs/psm.md.
// U is T (one cell) or simd::Vec<T> (a register of cells whose slots are consecutive).
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "lbm/pair_collide.hpp"
#include "lbm/psm/solid_coverage.hpp"
#include "lbm/simd.hpp"

namespace lbm::psm {

// Solid moments of one cell (lattice units).
template <class T>
struct CellSolid {
  T E;       // total solid fraction, <= 1
  T EU[3];   // sum eps_s u_s
  T EUU[6];  // sum eps_s u_s u_s: xx, yy, zz, xy, xz, yz
};

// beta = B/E with x = tau - 1/2: 1 for B = E, x / ((1 - E) + x) for Noble & Torczynski; 0 where E = 0.
template <class U>
[[gnu::always_inline]] inline U solid_beta(U E, U x, bool nt_weighting) {
  using simd::if_positive;
  return if_positive(E, nt_weighting ? x / ((U(1) - E) + x) : U(1));
}

// Slot data in and out of a cell (U = T) or a register of cells (U = simd::Vec<T>).
template <class U, class S>
[[gnu::always_inline]] inline U load_slots(const S* p) {
  if constexpr (std::is_floating_point_v<U>) return U(*p);
  else return U::load(p);
}
template <class U, class S>
[[gnu::always_inline]] inline void store_slots(S* p, U x) {
  if constexpr (std::is_floating_point_v<U>) *p = S(x);
  else x.store(p);
}

// The second solid moments EUU (xx, yy, zz, xy, xz, yz) of a cell (U = T) or a register of cells
// (U = simd::Vec<T>), given its E and EU; `euu` the 6 slot arrays and `mixed` the flags at its
// slot. One contribution: EUU = eps u u = EU EU / E, formed here; two or more (mixed = 1): EUU as
// stored, where it differs from EU EU / E by sum eps (u - ubar)^2. The coupler writes EUU at every
// slot within W - 1 of a mixed one (W = simd::Vec<T>::width), so a register with a mixed lane
// reads all its lanes, and the others read none of the 6 streams. Float slots: read everywhere
// (forms_single_second_moments, lbm/psm/solid_coverage.hpp).
template <class U, class S>
[[gnu::always_inline]] inline void second_moments(const S* const* euu, std::size_t k, const std::uint8_t* mixed, U E,
                                                  const U* EU, U* EUU) {
  bool stored;
  if constexpr (!forms_single_second_moments<S>) stored = true;
  else if constexpr (std::is_floating_point_v<U>) stored = mixed[k] != 0;
  else stored = simd::any_lane_byte<typename U::value_type>(mixed + k);
  if (stored) {
    for (int a = 0; a < 6; ++a) EUU[a] = load_slots<U>(euu[a] + k);
    return;
  }
  using simd::if_positive;
  const U inv = if_positive(E, U(1) / E);
  const U ub[3] = {EU[0] * inv, EU[1] * inv, EU[2] * inv};
  EUU[0] = EU[0] * ub[0];
  EUU[1] = EU[1] * ub[1];
  EUU[2] = EU[2] * ub[2];
  EUU[3] = EU[0] * ub[1];
  EUU[4] = EU[0] * ub[2];
  EUU[5] = EU[1] * ub[2];
}

// The PSM update of one cell (U = T) or a register of cells (U = simd::Vec<T>), in place on the
// pulled shifted populations s. With d_i the change the scene's fluid collision makes (BGK or TRT
// with Guo forcing: the formulas of lbm/collision.hpp, forced = false for F = 0), B = beta E,
// BU = beta EU, BUU = beta EUU:
//   s_i <- s_i + (1 - B) d_i + B (s_ibar - s_i - seq_ibar) + sum_s B_s seq_i(u_s),
//   sum_s B_s seq_i(u_s) = w_i [B drho + rho (3 c.BU + 4.5 c c : BUU - 1.5 tr BUU)],
// computed per opposite pair with per-cell factors (lbm/pair_collide.hpp, where the pair form is
// derived). BGK is TRT with omega- = omega+ (the callers pass omega_m = omega_p for BGK).
template <bool forced, class U>
[[gnu::always_inline]] inline void psm_collide(U* s, U drho, U rho, const U* u, const U* F, U omega_p, U omega_m, U beta,
                                               const U* EU, const U* EUU, U E) {
  const U bu[3] = {beta * EU[0], beta * EU[1], beta * EU[2]};
  const U buu[6] = {beta * EUU[0], beta * EUU[1], beta * EUU[2], beta * EUU[3], beta * EUU[4], beta * EUU[5]};
  pair_collide<forced, true>(s, drho, rho, u, F, omega_p, omega_m, beta * E, bu, buu);
}

// The solid term as the cell update takes it (lbm/cell_update.hpp): the moments of the cell(s) in,
// beta = B/E out.
template <class U>
struct SolidTerm {
  static constexpr bool active = true;
  CellSolid<U> sol;
  bool nt_weighting = false;
  U beta = U(0);  // written by the update
};

// The slot arrays of a coverage as the kernels read and write them: in (E, EU[3], EUU[6]), the
// mixed flags, out (q, m[3]).
template <class S>
struct SlotArrays {
  const S* in10[10];
  const std::uint8_t* mixed;
  S* out4[4];
  bool nt_weighting;
  explicit SlotArrays(SolidCoverageOf<S>& cov)
      : in10{cov.weighted ? cov.B.data() : cov.E.data(),      cov.EU[0].data(),  cov.EU[1].data(),  cov.EU[2].data(),  cov.EUU[0].data(),
             cov.EUU[1].data(), cov.EUU[2].data(), cov.EUU[3].data(), cov.EUU[4].data(), cov.EUU[5].data()},
        mixed(cov.mixed.data()),
        out4{cov.q.data(), cov.m[0].data(), cov.m[1].data(), cov.m[2].data()},
        nt_weighting(cov.weighting == Weighting::noble_torczynski) {}
  SlotArrays() = default;

  // The solid term of the cell(s) at `slot` (a register's lanes: consecutive slots).
  template <class U>
  [[gnu::always_inline]] inline SolidTerm<U> load(std::size_t slot) const {
    SolidTerm<U> t;
    t.sol.E = load_slots<U>(in10[0] + slot);
    for (int a = 0; a < 3; ++a) t.sol.EU[a] = load_slots<U>(in10[1 + a] + slot);
    second_moments(in10 + 4, slot, mixed, t.sol.E, t.sol.EU, t.sol.EUU);
    t.nt_weighting = nt_weighting;
    return t;
  }
  // q = beta rho and m = beta rho u - F at `slot` (coupling/ forms the force on each contribution
  // from them: lbm/psm/solid_coverage.hpp).
  template <class U>
  [[gnu::always_inline]] inline void store(std::size_t slot, U beta, U rho, const U* u, const U* F) const {
    const U q = beta * rho;
    store_slots(out4[0] + slot, q);
    for (int a = 0; a < 3; ++a) store_slots(out4[1 + a] + slot, q * u[a] - F[a]);
  }
  // The same for the first n lanes of a register only (a partial register: the slots past n are
  // other cells').
  template <class U>
  [[gnu::always_inline]] inline void store_lanes(std::size_t slot, int n, U beta, U rho, const U* u, const U* F) const {
    if (n == U::width) return store(slot, beta, rho, u, F);
    const U q = beta * rho;
    q.store_first(out4[0] + slot, n);
    for (int a = 0; a < 3; ++a) (q * u[a] - F[a]).store_first(out4[1 + a] + slot, n);
  }
  // The same weighted by the cell's fluid share phi (free-surface interface cells).
  template <class U>
  [[gnu::always_inline]] inline void store(std::size_t slot, U beta, U rho, const U* u, const U* F, U phi) const {
    const U q = beta * rho;
    store_slots(out4[0] + slot, phi * q);
    for (int a = 0; a < 3; ++a) store_slots(out4[1 + a] + slot, phi * (q * u[a] - F[a]));
  }
  template <class U>
  [[gnu::always_inline]] inline void store_lanes(std::size_t slot, int n, U beta, U rho, const U* u, const U* F, U phi) const {
    if (n == U::width) return store(slot, beta, rho, u, F, phi);
    const U q = beta * rho;
    (phi * q).store_first(out4[0] + slot, n);
    for (int a = 0; a < 3; ++a) (phi * (q * u[a] - F[a])).store_first(out4[1 + a] + slot, n);
  }
};

}  // namespace lbm::psm
