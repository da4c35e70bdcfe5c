#pragma once
// The fused pull stream-collide kernel of the plain fluid core (DESIGN 3, 5.1-5.2).
// Buffers hold post-collision populations at their cell of origin; a cell pulls
// s_i(x) = src_i(x - c_i), forms moments with the Guo half-force shift, relaxes and writes dst_i(x).
// Boundaries were applied beforehand by filling the ghost/solid source entries (periodic copy,
// bounce-back), so the loop body has no flags and no branches. Cells are visited as spans of
// consecutive fluid cells along x; every policy (collision, relaxation, force) is a template
// parameter chosen once per scene, and the cell update is lbm/cell_update.hpp. Providers with a
// register form (a constant rate, Smagorinsky) with BGK/TRT and no force or a uniform acceleration
// go to the register kernel of lbm/stream_collide_simd.hpp.
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include <omp.h>

#include "lbm/cell_update.hpp"
#include "lbm/collision.hpp"
#include "lbm/d3q19.hpp"
#include "lbm/forcing.hpp"
#include "lbm/grid.hpp"
#include "lbm/populations.hpp"
#include "lbm/relaxation.hpp"
#include "lbm/span.hpp"
#include "lbm/stream_collide_simd.hpp"
#include "lbm/streaming_store.hpp"

namespace lbm {

// One [Q][max_len] row buffer per thread, allocated once by the solver.
template <class T>
struct RowScratch {
  std::size_t max_len = 0;
  std::vector<T> data;  // threads * Q * max_len
  std::size_t stride = 0;
  void allocate(int threads, std::size_t len) {
    max_len = len;
    // rows staggered by 3 cache lines so the 19 row streams do not alias in the L1 sets
    stride = ((len * sizeof(T) + 63) / 64 * 64 + 192) / sizeof(T);
    data.assign(std::size_t(threads) * d3q19::Q * stride + 4096 / sizeof(T), T(0));
  }
  T* row(int thread, int i) {
    return data.data() + 4096 / sizeof(T) * std::size_t(thread) + (std::size_t(thread) * d3q19::Q + std::size_t(i)) * stride;
  }
};

template <class T, class Collision, class Relax, class Force>
void stream_collide_generic(const Grid& g, const Populations<T>& src, Populations<T>& dst, const std::vector<Span>& spans,
                            const Collision& col, const Relax& relax, const Force& force, RowScratch<T>& scratch,
                            bool streaming_stores) {
  using namespace d3q19;
  const std::size_t nspans = spans.size();
#pragma omp parallel
  {
    // Thread-private copies: the compiler must see that stores cannot change these pointers,
    // or it falls back to gathers.
    const int tid = omp_get_thread_num();
    const Collision col_t = col;
    const auto rates = bind_rates<T>(col_t, relax);
    const Force force_t = force;
    std::ptrdiff_t pull[Q];
    const T* in[Q];
    T* buf[Q];
    T* out[Q];
    for (int i = 0; i < Q; ++i) {
      pull[i] = -g.offset(c[i][0], c[i][1], c[i][2]);
      in[i] = src[i];
      buf[i] = scratch.row(tid, i);
      out[i] = dst[i];
    }
#pragma omp for schedule(static)
    for (std::size_t sp = 0; sp < nspans; ++sp) {
      const std::size_t base = spans[sp].start;
      const std::size_t n = spans[sp].length;
      const T* row_in[Q];
      T* row_out[Q];
      for (int i = 0; i < Q; ++i) {
        row_in[i] = in[i] + (std::ptrdiff_t(base) + pull[i]);
        row_out[i] = streaming_stores ? buf[i] : out[i] + base;  // direct stores without streaming
      }
      // Software prefetch of the next span's 19 source rows: with 38 streams per thread the
      // hardware prefetchers lose track; this keeps the loads ahead of the arithmetic.
      if (sp + 1 < nspans) {
        const std::size_t nb = spans[sp + 1].start, nn = spans[sp + 1].length;
        for (int i = 0; i < Q; ++i) {
          const T* p = in[i] + (std::ptrdiff_t(nb) + pull[i]);
          for (std::size_t k = 0; k < nn; k += 64 / sizeof(T)) __builtin_prefetch(p + k, 0, 0);
        }
      }
#pragma GCC ivdep
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t cell = base + k;
        T s[Q];
#pragma GCC unroll 19
        for (int i = 0; i < Q; ++i) s[i] = row_in[i][k];
        update_cell(s, cell, col_t, rates, force_t);
#pragma GCC unroll 19
        for (int i = 0; i < Q; ++i) row_out[i][k] = s[i];
      }
      if (streaming_stores)
        for (int i = 0; i < Q; ++i) stream_store(out[i] + base, buf[i], n);
    }
    stream_fence();
  }
}

template <class T, class Collision, class Relax, class Force>
void stream_collide(const Grid& g, const Populations<T>& src, Populations<T>& dst, const std::vector<Span>& spans,
                    const Collision& col, const Relax& relax, const Force& force, RowScratch<T>& scratch,
                    bool streaming_stores) {
  if constexpr (has_register_form<Relax>::value &&
                (std::is_same_v<Collision, BGK> || std::is_same_v<Collision, TRT>) &&
                (std::is_same_v<Force, NoForce<T>> || std::is_same_v<Force, UniformAcceleration<T>>))
    stream_collide_simd(g, src, dst, spans, col, relax, force, streaming_stores);
  else
    stream_collide_generic(g, src, dst, spans, col, relax, force, scratch, streaming_stores);
}

}  // namespace lbm
