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
// Two kernels, both through the cell update of lbm/cell_update.hpp with the solid term of
// lbm/psm/solid_term.hpp: the generic one (any collision, relaxation and force policy, one cell at
// a time) and, for providers with a register form (BGK/TRT, no force or a uniform acceleration),
// the same update on registers of cells (simd::Vec) with the plain SIMD kernel's row loads,
// prefetch and streaming stores (lbm/stream_collide_simd.hpp). Traffic per covered cell: the 38
// population rows of the plain core plus 4 solid moments and a flag in (double: 6 more where
// several contributions share the cell; float: always) and 4 numbers out.
#include <cstddef>
#include <type_traits>

#include <omp.h>

#include "lbm/cell_update.hpp"
#include "lbm/collision.hpp"
#include "lbm/d3q19.hpp"
#include "lbm/forcing.hpp"
#include "lbm/grid.hpp"
#include "lbm/populations.hpp"
#include "lbm/psm/solid_coverage.hpp"
#include "lbm/psm/solid_term.hpp"
#include "lbm/relaxation.hpp"
#include "lbm/simd.hpp"
#include "lbm/stream_collide_simd.hpp"

namespace lbm::psm {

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
  const CellMoments<T> m{drho, rho, {u[0], u[1], u[2]}, {F[0], F[1], F[2]}};
  SolidTerm<T> term{sol, nt_weighting};
  solid_collide<true>(out, m, omega, omega_m, T(1) / omega - T(0.5), term);
  return term.beta;
}

// The generic pull stream-collide over the covered spans: same streaming, moments, force,
// relaxation and collision policies as lbm::stream_collide, plus the solid term. Writes q, m per slot.
template <class T, class Collision, class Relax, class Force>
void stream_collide_psm_generic(const Grid& g, const Populations<T>& src, Populations<T>& dst, SolidCoverageOf<T>& cov,
                                const Collision& col, const Relax& relax, const Force& force) {
  using namespace d3q19;
  const std::size_t nspans = cov.covered.size();
  const CoveredSpan* spans = cov.covered.data();
  const SlotArrays<T> slots(cov);
#pragma omp parallel if (cov.slots > cov.parallel_slots)
  {
    // thread-private copies (as in lbm::stream_collide: lets the compiler keep them in registers)
    const SlotArrays<T> slots_t = slots;
    const Collision col_t = col;
    const auto rates = bind_rates<T>(col_t, relax);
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
        T s[Q];
#pragma GCC unroll 19
        for (int i = 0; i < Q; ++i) s[i] = row_in[i][k];
        SolidTerm<T> solid = slots_t.template load<T>(sl);
        const CellMoments<T> cm = update_cell(s, cell, col_t, rates, force_t, solid);
#pragma GCC unroll 19
        for (int i = 0; i < Q; ++i) row_out[i][k] = s[i];
        slots_t.store(sl, solid.beta, cm.rho, cm.u, cm.F);
      }
    }
  }
}

// Pull, PSM-update and store the cells k (one, or a register's width) of a covered span: rows as in
// lbm::pull_update, the slots from `slot` on (the span's slots are consecutive).
template <Store mode, class T, class Collision, class Rates, class Force>
[[gnu::flatten]] inline void pull_update_psm(const T* const* rin, T* const* rout, const SlotArrays<T>& sa,
                                             std::size_t slot, std::size_t k, std::size_t cell, const Collision& col,
                                             const Rates& r, const Force& force) {
  using namespace d3q19;
  using U = std::conditional_t<mode == Store::scalar, T, simd::Vec<T>>;
  U s[Q];
  for_q<Q>([&](auto i) __attribute__((always_inline)) {
    if constexpr (mode == Store::scalar) s[i] = rin[i][k];
    else s[i] = U::load(rin[i] + k);
  });
  SolidTerm<U> solid = sa.template load<U>(slot);
  const CellMoments<U> cm = update_cell(s, cell, col, r, force, solid);
  for_q<Q>([&](auto i) __attribute__((always_inline)) {
    if constexpr (mode == Store::scalar) rout[i][k] = s[i];
    else if constexpr (mode == Store::vector) s[i].store(rout[i] + k);
    else if constexpr (mode == Store::stream) s[i].stream(rout[i] + k);
    else s[i].stream_halves(rout[i] + k);
  });
  sa.store(slot, solid.beta, cm.rho, cm.u, cm.F);
}

template <Store mode, class T, class Collision, class Relax, class Force>
void stream_collide_psm_spans(const Grid& g, const Populations<T>& src, Populations<T>& dst, SolidCoverageOf<T>& cov,
                              const Collision& col, const Relax& relax, const Force& force) {
  using namespace d3q19;
  constexpr std::size_t W = std::size_t(simd::Vec<T>::width);
  constexpr bool streaming = mode == Store::stream || mode == Store::stream_halves;
  constexpr std::size_t align = mode == Store::stream_halves ? simd::bytes / 2 : simd::bytes;
  const std::size_t nspans = cov.covered.size();
  const CoveredSpan* spans = cov.covered.data();
  const SlotArrays<T> slots(cov);
#pragma omp parallel if (cov.slots > cov.parallel_slots)
  {
    const SlotArrays<T> sa = slots;
    const Collision col_t = col;
    const auto rates = bind_rates<T>(col_t, relax);
    const Force force_t = force;
    std::ptrdiff_t pull[Q];
    const T* rin[Q];
    T* rout[Q];
    for (int i = 0; i < Q; ++i) pull[i] = -g.offset(c[i][0], c[i][1], c[i][2]);
#pragma omp for schedule(static)
    for (std::size_t sp = 0; sp < nspans; ++sp) {
      const std::size_t base = spans[sp].start, n = spans[sp].length, slot0 = spans[sp].slot;
      for (int i = 0; i < Q; ++i) {
        rin[i] = src[i] + (std::ptrdiff_t(base) + pull[i]);
        rout[i] = dst[i] + base;
      }
      const T* rpf[Q];  // prefetch of the source rows kAhead spans on (as lbm::stream_collide_spans)
      const std::size_t ahead = sp + kAhead < nspans ? spans[sp + kAhead].start : base;
      for (int i = 0; i < Q; ++i) rpf[i] = src[i] + (std::ptrdiff_t(ahead) + pull[i]);
      std::size_t k = 0;
      if constexpr (streaming)  // scalar head up to alignment
        for (; k < n && !simd::aligned(rout[0] + k, align); ++k)
          pull_update_psm<Store::scalar>(rin, rout, sa, slot0 + k, k, base + k, col_t, rates, force_t);
      for (; k + W <= n; k += W) {
        for_q<Q>([&](auto i) __attribute__((always_inline)) { __builtin_prefetch(rpf[i] + k, 0, 3); });
        pull_update_psm<mode>(rin, rout, sa, slot0 + k, k, base + k, col_t, rates, force_t);
      }
      for (; k < n; ++k) pull_update_psm<Store::scalar>(rin, rout, sa, slot0 + k, k, base + k, col_t, rates, force_t);
    }
    if constexpr (streaming) stream_fence();
  }
}

// The PSM pass over the covered spans; the specialised register kernel where the scene allows it.
template <class T, class Collision, class Relax, class Force>
void stream_collide_psm(const Grid& g, const Populations<T>& src, Populations<T>& dst, SolidCoverageOf<T>& cov,
                        const Collision& col, const Relax& relax, const Force& force, bool streaming_stores) {
  if (cov.covered.empty()) return;
  if constexpr (has_register_form<Relax>::value &&
                (std::is_same_v<Collision, BGK> || std::is_same_v<Collision, TRT>) &&
                (std::is_same_v<Force, NoForce<T>> || std::is_same_v<Force, UniformAcceleration<T>>)) {
    switch (register_store_mode(g, dst, streaming_stores)) {
      case Store::stream: stream_collide_psm_spans<Store::stream>(g, src, dst, cov, col, relax, force); break;
      case Store::stream_halves: stream_collide_psm_spans<Store::stream_halves>(g, src, dst, cov, col, relax, force); break;
      default: stream_collide_psm_spans<Store::vector>(g, src, dst, cov, col, relax, force);
    }
  } else {
    stream_collide_psm_generic(g, src, dst, cov, col, relax, force);
  }
}

}  // namespace lbm::psm
