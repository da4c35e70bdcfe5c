#pragma once
// Partially saturated cells: the collision of Noble & Torczynski (1998), several contributions per
// cell after Owen, Leonardi & Feng (2011, eq. 28-33), over generic per-cell solid moments
// (lbm/psm/solid_coverage.hpp). DESIGN 7.1.
//
// Per covered cell, with the cell's own tau (from the same relaxation provider as the plain core,
// so rheology and LES apply), B = E (default) or B = E x/((1 - E) + x), x = tau - 1/2 (NT), B_s = B eps_s/E:
//   f_i <- f_i + (1 - B) [Omega^fluid_i + S_i] + sum_s B_s Omega^s_i,
//   Omega^s_i = f_ibar - f_ibar^eq(rho, u) + f_i^eq(rho, u_s) - f_i          (NT 1998, eq. 9)
// where Omega^fluid + S is the scene's collision (BGK/TRT with Guo forcing S_i) and u the
// Guo-shifted velocity u = (j + F/2)/rho. Because f^eq is quadratic in u_s,
//   sum_s B_s f_i^eq(rho, u_s) = w_i [B drho + rho (3 c.BU + 4.5 c c : BUU - 1.5 tr BUU)]
// needs only the moments BU = (B/E) EU, BUU = (B/E) EUU.
//
// Body force: every cell, covered or not, receives the full force F of the provider (the fluid that
// fills the particle is in hydrostatic balance like any other: no spurious flux through particles),
// and the force F eps_s on the fluid displaced by contribution s is handed to s (buoyancy: with
// gravity, -rho_f V g). A (1 - E)-weighted force instead leaves the interior fluid's pressure
// gradient unbalanced; the solid term then resets its momentum every step, but the pulled
// populations carry a steady mass flux ~ rho g/2 up through the particle that returns around it
// and drags it down: -5 to -7% on buoyancy at d = 8-12 (measured; docs/psm.md).
// Momentum: sum_i c_i Omega^s_i = rho u_s - rho u + F (with rho u = j + F/2), and the Guo source,
// weighted by (1 - B) like the fluid collision, gives (1 - B) F; so the cell's momentum changes by
//   F + sum_s B_s rho (u_s - u)
// in the collision: exactly F plus what the solid contributions give. The fluid gives contribution
// s the momentum sum_cells B_s rho (u - u_s) - eps_s F = eps_s (m - q u_s), with the kernel's
// outputs q = (B/E) rho, m = (B/E) rho u - F (the buoyancy term folded in). Fluid + particles then
// receive sum_cells (1 - E) F from the body force, as if it acted on the real fluid only.
// Mass: sum_i Omega^s_i = 0, sum_i S_i = 0.
//
// Two kernels: the generic one (any collision, relaxation and force policy, one cell at a time)
// and, for the common Newtonian case (BGK/TRT, constant rate, no force or a uniform acceleration),
// the same formulas on registers of cells (simd::Vec) with the plain SIMD kernel's row loads,
// prefetch and streaming stores (lbm/stream_collide_simd.hpp). Traffic per covered cell: the 38
// population rows of the plain core plus 4 solid moments and a flag in (double: 6 more where
// several contributions share the cell; float: always) and 4 numbers out.
#include <cstddef>
#include <type_traits>

#include <omp.h>

#include "lbm/collision.hpp"
#include "lbm/d3q19.hpp"
#include "lbm/equilibrium.hpp"
#include "lbm/forcing.hpp"
#include "lbm/grid.hpp"
#include "lbm/pair_collide.hpp"
#include "lbm/populations.hpp"
#include "lbm/psm/solid_coverage.hpp"
#include "lbm/relaxation.hpp"
#include "lbm/simd.hpp"
#include "lbm/stream_collide_simd.hpp"

namespace lbm::psm {

// Solid moments of one cell (lattice units), as the kernel needs them.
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

// Slot data in and out of a cell (U = T) or a register of cells (U = simd::Vec<T>) of one span.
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

// The PSM collision of one cell, callable from any kernel (the generic PSM pass, and the
// free-surface kernel). `s` holds the pulled (pre-collision) shifted populations, `F` the cell's
// body-force density, `omega` = 1/tau+ of this cell; u is the Guo-shifted velocity. Writes the
// post-collision populations to `out` and returns beta = B/E (0 when E = 0).
template <class T, class Col>
inline T collide_cell(const T* s, T drho, T rho, const T* u, const T* F, T omega, const Col& col,
                      const CellSolid<T>& sol, T* out, bool nt_weighting = false) {
  T omega_m = omega;
  if constexpr (std::is_same_v<Col, TRT>) omega_m = col.omega_minus(omega);
#pragma GCC unroll 19
  for (int i = 0; i < d3q19::Q; ++i) out[i] = s[i];
  const T beta = solid_beta(sol.E, T(1) / omega - T(0.5), nt_weighting);
  psm_collide<true>(out, drho, rho, u, F, omega, omega_m, beta, sol.EU, sol.EUU, sol.E);
  return beta;
}

// The generic pull stream-collide over the covered spans: same streaming, moments, force,
// relaxation and collision policies as lbm::stream_collide, plus the solid term. Writes q, m per slot.
template <class T, class Collision, class Relax, class Force>
void stream_collide_psm_generic(const Grid& g, const Populations<T>& src, Populations<T>& dst, SolidCoverageOf<T>& cov,
                                const Collision& col, const Relax& relax, const Force& force) {
  using namespace d3q19;
  const std::size_t nspans = cov.covered.size();
  const CoveredSpan* spans = cov.covered.data();
  const T* E = cov.E.data();
  const T* EU[3] = {cov.EU[0].data(), cov.EU[1].data(), cov.EU[2].data()};
  const T* EUU[6];
  for (int a = 0; a < 6; ++a) EUU[a] = cov.EUU[a].data();
  const std::uint8_t* mixed = cov.mixed.data();
  T* q = cov.q.data();
  T* m[3] = {cov.m[0].data(), cov.m[1].data(), cov.m[2].data()};
  const bool nt_weighting = cov.weighting == Weighting::noble_torczynski;
#pragma omp parallel if (cov.slots > cov.parallel_slots)
  {
    const bool nt = nt_weighting;
    // thread-private copies (as in lbm::stream_collide: lets the compiler keep them in registers)
    const Collision col_t = col;
    const Relax relax_t = relax;
    const Force force_t = force;
    std::ptrdiff_t pull[Q];
    const T* in[Q];
    T* out[Q];
    for (int i = 0; i < Q; ++i) {
      pull[i] = -g.offset(c[i][0], c[i][1], c[i][2]);
      in[i] = src[i];
      out[i] = dst[i];
    }
#pragma omp for schedule(static)
    for (std::size_t sp = 0; sp < nspans; ++sp) {
      const std::size_t base = spans[sp].start;
      const std::size_t n = spans[sp].length;
      const std::size_t slot0 = spans[sp].slot;
      const T* row_in[Q];
      T* row_out[Q];
      for (int i = 0; i < Q; ++i) {
        row_in[i] = in[i] + (std::ptrdiff_t(base) + pull[i]);
        row_out[i] = out[i] + base;
      }
#pragma GCC ivdep
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t cell = base + k, sl = slot0 + k;
        T s[Q], seq[Q], j[3], u[3], F[3], drho, post[Q];
#pragma GCC unroll 19
        for (int i = 0; i < Q; ++i) s[i] = row_in[i][k];
        moments(s, drho, j);
        const T rho = T(1) + drho;
        CellSolid<T> sol;
        sol.E = T(E[sl]);
        for (int a = 0; a < 3; ++a) sol.EU[a] = T(EU[a][sl]);
        second_moments(EUU, sl, mixed, sol.E, sol.EU, sol.EUU);
        force_t(cell, rho, F);
        const T inv_rho = T(1) / rho;
        u[0] = (j[0] + T(0.5) * F[0]) * inv_rho;
        u[1] = (j[1] + T(0.5) * F[1]) * inv_rho;
        u[2] = (j[2] + T(0.5) * F[2]) * inv_rho;
        equilibrium_shifted(drho, rho, u, seq);
        const T omega = relax_t(cell, s, seq, rho, u, F);
        const T beta = collide_cell(s, drho, rho, u, F, omega, col_t, sol, post, nt);
#pragma GCC unroll 19
        for (int i = 0; i < Q; ++i) row_out[i][k] = post[i];
        q[sl] = beta * rho;
        for (int a = 0; a < 3; ++a) m[a][sl] = beta * rho * u[a] - F[a];
      }
    }
  }
}

// Pull, PSM-update and store the cells k (one, or a register's width) of a covered span: rows as in
// lbm::pull_update, the slot arrays of the span's first cell in `in10` (E, EU, EUU), `mixed` and
// `out4` (q, m).
template <Store mode, class T, class Collision, class Force>
[[gnu::flatten]] inline void pull_update_psm(const T* const* rin, T* const* rout, const T* const* in10,
                                             const std::uint8_t* mixed, T* const* out4, std::size_t k, std::size_t cell,
                                             const FixedRates<T, Collision>& r, T x, bool nt, const Force& force) {
  using namespace d3q19;
  using U = std::conditional_t<mode == Store::scalar, T, simd::Vec<T>>;
  U s[Q], j[3], u[3], F[3], drho, sol[10];
  for_q<Q>([&](auto i) __attribute__((always_inline)) {
    if constexpr (mode == Store::scalar) s[i] = rin[i][k];
    else s[i] = U::load(rin[i] + k);
  });
  for_q<4>([&](auto a) __attribute__((always_inline)) { sol[a] = load_slots<U>(in10[a] + k); });
  second_moments(in10 + 4, k, mixed, sol[0], sol + 1, sol + 4);
  moments(s, drho, j);
  const U rho = U(1) + drho;
  const U inv_rho = U(1) / rho;
  if constexpr (Force::active) force(cell, rho, F);
  else F[0] = F[1] = F[2] = U(0);
  for (int a = 0; a < 3; ++a) u[a] = Force::active ? (j[a] + U(0.5) * F[a]) * inv_rho : j[a] * inv_rho;
  const U beta = solid_beta(sol[0], U(x), nt);
  psm_collide<Force::active>(s, drho, rho, u, F, U(r.omega), U(r.omega_m), beta, sol + 1, sol + 4, sol[0]);
  for_q<Q>([&](auto i) __attribute__((always_inline)) {
    if constexpr (mode == Store::scalar) rout[i][k] = s[i];
    else if constexpr (mode == Store::vector) s[i].store(rout[i] + k);
    else if constexpr (mode == Store::stream) s[i].stream(rout[i] + k);
    else s[i].stream_halves(rout[i] + k);
  });
  const U q = beta * rho;
  store_slots(out4[0] + k, q);
  for (int a = 0; a < 3; ++a) store_slots(out4[1 + a] + k, q * u[a] - F[a]);
}

template <Store mode, class T, class Collision, class Force>
void stream_collide_psm_spans(const Grid& g, const Populations<T>& src, Populations<T>& dst, SolidCoverageOf<T>& cov,
                              const Collision& col, T omega, const Force& force) {
  using namespace d3q19;
  constexpr std::size_t W = std::size_t(simd::Vec<T>::width);
  constexpr bool streaming = mode == Store::stream || mode == Store::stream_halves;
  constexpr std::size_t align = mode == Store::stream_halves ? simd::bytes / 2 : simd::bytes;
  const std::size_t nspans = cov.covered.size();
  const CoveredSpan* spans = cov.covered.data();
  const bool nt_weighting = cov.weighting == Weighting::noble_torczynski;
  const T* in10[10] = {cov.E.data(),      cov.EU[0].data(),  cov.EU[1].data(),  cov.EU[2].data(),  cov.EUU[0].data(),
                            cov.EUU[1].data(), cov.EUU[2].data(), cov.EUU[3].data(), cov.EUU[4].data(), cov.EUU[5].data()};
  T* out4[4] = {cov.q.data(), cov.m[0].data(), cov.m[1].data(), cov.m[2].data()};
  const std::uint8_t* mixed = cov.mixed.data();
#pragma omp parallel if (cov.slots > cov.parallel_slots)
  {
    const FixedRates<T, Collision> rates(col, omega);
    const T x = T(1) / omega - T(0.5);
    const bool nt = nt_weighting;
    const Force force_t = force;
    std::ptrdiff_t pull[Q];
    const T* rin[Q];
    T* rout[Q];
    const T* rsin[10];
    T* rsout[4];
    for (int i = 0; i < Q; ++i) pull[i] = -g.offset(c[i][0], c[i][1], c[i][2]);
#pragma omp for schedule(static)
    for (std::size_t sp = 0; sp < nspans; ++sp) {
      const std::size_t base = spans[sp].start, n = spans[sp].length, slot0 = spans[sp].slot;
      for (int i = 0; i < Q; ++i) {
        rin[i] = src[i] + (std::ptrdiff_t(base) + pull[i]);
        rout[i] = dst[i] + base;
      }
      for (int a = 0; a < 10; ++a) rsin[a] = in10[a] + slot0;
      for (int a = 0; a < 4; ++a) rsout[a] = out4[a] + slot0;
      const std::uint8_t* rmixed = mixed + slot0;
      const T* rpf[Q];  // prefetch of the source rows kAhead spans on (as lbm::stream_collide_spans)
      const std::size_t ahead = sp + kAhead < nspans ? spans[sp + kAhead].start : base;
      for (int i = 0; i < Q; ++i) rpf[i] = src[i] + (std::ptrdiff_t(ahead) + pull[i]);
      std::size_t k = 0;
      if constexpr (streaming)  // scalar head up to alignment
        for (; k < n && !simd::aligned(rout[0] + k, align); ++k)
          pull_update_psm<Store::scalar>(rin, rout, rsin, rmixed, rsout, k, base + k, rates, x, nt, force_t);
      for (; k + W <= n; k += W) {
        for_q<Q>([&](auto i) __attribute__((always_inline)) { __builtin_prefetch(rpf[i] + k, 0, 3); });
        pull_update_psm<mode>(rin, rout, rsin, rmixed, rsout, k, base + k, rates, x, nt, force_t);
      }
      for (; k < n; ++k) pull_update_psm<Store::scalar>(rin, rout, rsin, rmixed, rsout, k, base + k, rates, x, nt, force_t);
    }
    if constexpr (streaming) stream_fence();
  }
}

// The PSM pass over the covered spans; the specialised register kernel where the scene allows it.
template <class T, class Collision, class Relax, class Force>
void stream_collide_psm(const Grid& g, const Populations<T>& src, Populations<T>& dst, SolidCoverageOf<T>& cov,
                        const Collision& col, const Relax& relax, const Force& force, bool streaming_stores) {
  if (cov.covered.empty()) return;
  if constexpr (std::is_same_v<Relax, ConstantOmega<T>> &&
                (std::is_same_v<Collision, BGK> || std::is_same_v<Collision, TRT>) &&
                (std::is_same_v<Force, NoForce<T>> || std::is_same_v<Force, UniformAcceleration<T>>)) {
    switch (register_store_mode(g, dst, streaming_stores)) {
      case Store::stream: stream_collide_psm_spans<Store::stream>(g, src, dst, cov, col, relax.omega, force); break;
      case Store::stream_halves: stream_collide_psm_spans<Store::stream_halves>(g, src, dst, cov, col, relax.omega, force); break;
      default: stream_collide_psm_spans<Store::vector>(g, src, dst, cov, col, relax.omega, force);
    }
  } else {
    stream_collide_psm_generic(g, src, dst, cov, col, relax, force);
  }
}

}  // namespace lbm::psm
