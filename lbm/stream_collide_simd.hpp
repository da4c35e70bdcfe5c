#pragma once
// Specialised pull stream-collide for providers with a register form (a constant rate, Smagorinsky):
// BGK or TRT, no force or a uniform acceleration. The cell update (lbm/cell_update.hpp: with a
// fixed rate, moments then BGK/TRT with Guo forcing in the pair form of lbm/pair_collide.hpp) runs
// on simd::Vec<T>, i.e. on a register of
// consecutive cells along x at once: 19 unaligned row loads at x - c_i, the update in registers,
// 19 register stores at x. With streaming stores a store fills a whole aligned register-width
// (one cache line with AVX-512) of each output array, so no row buffer is needed; span ends that
// do not fill a register take the scalar instantiation of the same update.
#include <cstddef>
#include <type_traits>
#include <vector>

#include "lbm/cell_update.hpp"
#include "lbm/collision.hpp"
#include "lbm/d3q19.hpp"
#include "lbm/forcing.hpp"
#include "lbm/grid.hpp"
#include "lbm/populations.hpp"
#include "lbm/simd.hpp"
#include "lbm/span.hpp"
#include "lbm/streaming_store.hpp"

namespace lbm {

// scalar: one cell; vector: unaligned register stores; stream: non-temporal register stores
// (aligned to simd::bytes); stream_halves: two non-temporal half-register stores (aligned to half).
enum class Store { scalar, vector, stream, stream_halves };

// Pull, update and store the cells k (one, or a register's width) of a span whose 19 source rows
// (already shifted by -c_i) and 19 destination rows start at rin[i], rout[i]; `cell` is the index of k.
// flatten: the lattice formulas are inlined here whatever the inliner's budget (T = Vec bodies are
// large before unrolling), so the 19 registers of cells never go through memory.
template <Store mode, class T, class Collision, class Rates, class Force>
[[gnu::flatten]] inline void pull_update(const T* const* rin, T* const* rout, std::size_t k, std::size_t cell,
                                         const Collision& col, const Rates& r, const Force& force) {
  using U = std::conditional_t<mode == Store::scalar, T, simd::Vec<T>>;
  U s[d3q19::Q];
  for_q<d3q19::Q>([&](auto i) __attribute__((always_inline)) {
    if constexpr (mode == Store::scalar) s[i] = rin[i][k];
    else s[i] = U::load(rin[i] + k);
  });
  update_cell(s, cell, col, r, force);
  for_q<d3q19::Q>([&](auto i) __attribute__((always_inline)) {
    if constexpr (mode == Store::scalar) rout[i][k] = s[i];
    else if constexpr (mode == Store::vector) s[i].store(rout[i] + k);
    else if constexpr (mode == Store::stream) s[i].stream(rout[i] + k);
    else s[i].stream_halves(rout[i] + k);
  });
}

inline constexpr std::size_t kAhead = 2;  // prefetch distance in spans

template <Store mode, class T, class Collision, class Relax, class Force>
void stream_collide_spans(const Grid& g, const Populations<T>& src, Populations<T>& dst, const std::vector<Span>& spans,
                          const Collision& col, const Relax& relax, const Force& force) {
  using namespace d3q19;
  constexpr std::size_t W = std::size_t(simd::Vec<T>::width);
  constexpr bool streaming = mode == Store::stream || mode == Store::stream_halves;
  constexpr std::size_t align = mode == Store::stream_halves ? simd::bytes / 2 : simd::bytes;
  const std::size_t nspans = spans.size();
#pragma omp parallel
  {
    // Thread-private copies, so the compiler sees that the stores cannot change them.
    const Collision col_t = col;
    const auto rates = bind_rates<T>(col_t, relax);
    const Force force_t = force;
    std::ptrdiff_t pull[Q];
    const T* rin[Q];
    T* rout[Q];
    for (int i = 0; i < Q; ++i) pull[i] = -g.offset(c[i][0], c[i][1], c[i][2]);
#pragma omp for schedule(static)
    for (std::size_t sp = 0; sp < nspans; ++sp) {
      const std::size_t base = spans[sp].start, n = spans[sp].length;
      for (int i = 0; i < Q; ++i) {
        rin[i] = src[i] + (std::ptrdiff_t(base) + pull[i]);
        rout[i] = dst[i] + base;
      }
      // Software prefetch of the source rows kAhead spans on, one line per array and register:
      // 38 streams per thread outrun the hardware prefetchers (docs/performance.md). The last spans
      // prefetch their own rows (harmless, no branch in the loop).
      const T* rpf[Q];
      const std::size_t ahead = sp + kAhead < nspans ? spans[sp + kAhead].start : base;
      for (int i = 0; i < Q; ++i) rpf[i] = src[i] + (std::ptrdiff_t(ahead) + pull[i]);
      std::size_t k = 0;
      if constexpr (streaming)  // scalar head up to alignment
        for (; k < n && !simd::aligned(rout[0] + k, align); ++k)
          pull_update<Store::scalar>(rin, rout, k, base + k, col_t, rates, force_t);
      for (; k + W <= n; k += W) {
        for_q<d3q19::Q>([&](auto i) __attribute__((always_inline)) { __builtin_prefetch(rpf[i] + k, 0, 3); });
        pull_update<mode>(rin, rout, k, base + k, col_t, rates, force_t);
      }
      for (; k < n; ++k) pull_update<Store::scalar>(rin, rout, k, base + k, col_t, rates, force_t);
    }
    if constexpr (streaming) stream_fence();
  }
}

// How a kernel over these buffers stores its registers: streaming stores need all 19 outputs
// aligned alike; full-register ones where the rows' first cells (x = 1) are register-aligned,
// else half-register ones (no scalar head on every row), else plain vector stores.
template <class T>
Store register_store_mode(const Grid& g, const Populations<T>& dst, bool streaming_stores) {
  std::size_t common = simd::bytes;
  for (int i = 1; i < d3q19::Q; ++i)
    while ((reinterpret_cast<std::uintptr_t>(dst[i]) - reinterpret_cast<std::uintptr_t>(dst[0])) % common != 0) common /= 2;
  const T* row = dst[0] + g.index(1, 1, 1);
  if (streaming_stores && common == simd::bytes && simd::aligned(row)) return Store::stream;
  if (streaming_stores && common >= simd::bytes / 2 && simd::Vec<T>::has_stream_halves) return Store::stream_halves;
  return Store::vector;
}

template <class T, class Collision, class Relax, class Force>
void stream_collide_simd(const Grid& g, const Populations<T>& src, Populations<T>& dst, const std::vector<Span>& spans,
                         const Collision& col, const Relax& relax, const Force& force, bool streaming_stores) {
  switch (register_store_mode(g, dst, streaming_stores)) {
    case Store::stream: stream_collide_spans<Store::stream>(g, src, dst, spans, col, relax, force); break;
    case Store::stream_halves: stream_collide_spans<Store::stream_halves>(g, src, dst, spans, col, relax, force); break;
    default: stream_collide_spans<Store::vector>(g, src, dst, spans, col, relax, force);
  }
}

}  // namespace lbm
