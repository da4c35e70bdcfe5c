#pragma once
// Compile-time lattice loops and a fixed-width SIMD value, for the specialised stream-collide
// kernel (lbm/stream_collide_simd.hpp).
// - for_q<N>(f) calls f(std::integral_constant<int, i>) for i = 0..N-1 (the 19 row loads and
//   stores of a register of cells, each with its own pointer, unrolled at compile time).
// - Vec<T> holds simd::bytes/sizeof(T) lanes over the GCC/Clang vector extensions; it has the
//   arithmetic operators and a broadcast constructor, so that the formulas written for one cell
//   (moments, equilibrium_shifted, BGK/TRT::collide) instantiate on a whole register of cells.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <immintrin.h>
#include <type_traits>
#include <utility>

namespace lbm {

// Callers mark their lambdas __attribute__((always_inline)) (the [[gnu::]] spelling there would
// apply to the lambda type and be ignored): the unrolled bodies must not be left as calls.
template <class F, int... I>
[[gnu::always_inline]] inline void for_q_seq(F& f, std::integer_sequence<int, I...>) {
  (f(std::integral_constant<int, I>{}), ...);
}
template <int N, class F>
[[gnu::always_inline]] inline void for_q(F&& f) {
  for_q_seq(f, std::make_integer_sequence<int, N>{});
}

namespace simd {

#if defined(__AVX512F__)
inline constexpr std::size_t bytes = 64;
#elif defined(__AVX__)
inline constexpr std::size_t bytes = 32;
#else
inline constexpr std::size_t bytes = 16;
#endif

template <class T>
struct Vec {
  static_assert(std::is_same_v<T, float> || std::is_same_v<T, double>);
  static constexpr int width = int(bytes / sizeof(T));
  typedef T native __attribute__((vector_size(bytes)));
  native v;

  Vec() = default;
  [[gnu::always_inline]] Vec(T x) { for (int k = 0; k < width; ++k) v[k] = x; }  // broadcast (implicit, as for a scalar)

  [[gnu::always_inline]] static Vec load(const T* p) {  // unaligned
    Vec r;
    std::memcpy(&r.v, p, bytes);
    return r;
  }
  [[gnu::always_inline]] void store(T* p) const { std::memcpy(p, &v, bytes); }  // unaligned
  // Non-temporal store of a whole register; p must be aligned to `bytes`.
  [[gnu::always_inline]] void stream(T* p) const {
#if defined(__AVX512F__)
    if constexpr (std::is_same_v<T, double>) _mm512_stream_pd(p, (__m512d)v);
    else _mm512_stream_ps(p, (__m512)v);
#elif defined(__AVX__)
    if constexpr (std::is_same_v<T, double>) _mm256_stream_pd(p, (__m256d)v);
    else _mm256_stream_ps(p, (__m256)v);
#else
    if constexpr (std::is_same_v<T, double>) _mm_stream_pd(p, (__m128d)v);
    else _mm_stream_ps(p, (__m128)v);
#endif
  }
#if defined(__AVX__)
  // The same as two non-temporal half-register stores; p must be aligned to `bytes / 2`.
  static constexpr bool has_stream_halves = true;
  [[gnu::always_inline]] void stream_halves(T* p) const {
    typedef T half __attribute__((vector_size(bytes / 2)));
    half lo, hi;
    std::memcpy(&lo, &v, bytes / 2);
    std::memcpy(&hi, reinterpret_cast<const char*>(&v) + bytes / 2, bytes / 2);
#if defined(__AVX512F__)
    if constexpr (std::is_same_v<T, double>) { _mm256_stream_pd(p, (__m256d)lo); _mm256_stream_pd(p + width / 2, (__m256d)hi); }
    else { _mm256_stream_ps(p, (__m256)lo); _mm256_stream_ps(p + width / 2, (__m256)hi); }
#else
    if constexpr (std::is_same_v<T, double>) { _mm_stream_pd(p, (__m128d)lo); _mm_stream_pd(p + width / 2, (__m128d)hi); }
    else { _mm_stream_ps(p, (__m128)lo); _mm_stream_ps(p + width / 2, (__m128)hi); }
#endif
  }
#else
  static constexpr bool has_stream_halves = false;
  void stream_halves(T* p) const { stream(p); }
#endif

  [[gnu::always_inline]] friend Vec operator+(Vec a, Vec b) { a.v += b.v; return a; }
  [[gnu::always_inline]] friend Vec operator-(Vec a, Vec b) { a.v -= b.v; return a; }
  [[gnu::always_inline]] friend Vec operator*(Vec a, Vec b) { a.v *= b.v; return a; }
  [[gnu::always_inline]] friend Vec operator/(Vec a, Vec b) { a.v /= b.v; return a; }
  [[gnu::always_inline]] friend Vec operator-(Vec a) { a.v = -a.v; return a; }
  [[gnu::always_inline]] Vec& operator+=(Vec b) { v += b.v; return *this; }
  [[gnu::always_inline]] Vec& operator-=(Vec b) { v -= b.v; return *this; }
  [[gnu::always_inline]] Vec& operator*=(Vec b) { v *= b.v; return *this; }
  // lane by lane: a where c > 0, else 0
  [[gnu::always_inline]] friend Vec if_positive(Vec c, Vec a) {
    Vec r;
    r.v = c.v > native{} ? a.v : native{};
    return r;
  }
};

// The scalar form of Vec's if_positive (kernels written once for a cell and a register of cells).
template <class T, class = std::enable_if_t<std::is_floating_point_v<T>>>
[[gnu::always_inline]] inline T if_positive(T c, T a) {
  return c > T(0) ? a : T(0);
}

inline bool aligned(const void* p, std::size_t to = bytes) { return reinterpret_cast<std::uintptr_t>(p) % to == 0; }

}  // namespace simd
}  // namespace lbm
