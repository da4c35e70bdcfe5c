#pragma once
// A fixed-width SIMD value, for the specialised stream-collide kernel (lbm/stream_collide_simd.hpp;
// for_q, the compile-time lattice loop, is in lbm/lattice_sums.hpp).
// - Vec<T> holds simd::bytes/sizeof(T) lanes over the GCC/Clang vector extensions; it has the
//   arithmetic operators and a broadcast constructor, so that the formulas written for one cell
//   (moments, equilibrium_shifted, BGK/TRT::collide) instantiate on a whole register of cells.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <immintrin.h>
#include <type_traits>
#include <utility>

#include "lbm/lattice_sums.hpp"

namespace lbm {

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
  using value_type = T;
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
  // lane by lane: a where c > 0, else b
  [[gnu::always_inline]] friend Vec select(Vec c, Vec a, Vec b) {
    Vec r;
    r.v = c.v > native{} ? a.v : b.v;
    return r;
  }
  // the first n lanes to p[0 .. n) (a masked store; a plain loop here becomes a call to memcpy)
  [[gnu::always_inline]] void store_first(T* p, int n) const {
#if defined(__AVX512F__)
    if constexpr (std::is_same_v<T, double>) _mm512_mask_storeu_pd(p, __mmask8((1u << n) - 1), (__m512d)v);
    else _mm512_mask_storeu_ps(p, __mmask16((1u << n) - 1), (__m512)v);
#else
    for (int k = 0; k < width; ++k)
      if (k < n) p[k] = v[k];
#endif
  }
};

// The scalar form of Vec's if_positive (kernels written once for a cell and a register of cells).
template <class T, class = std::enable_if_t<std::is_floating_point_v<T>>>
[[gnu::always_inline]] inline T if_positive(T c, T a) {
  return c > T(0) ? a : T(0);
}

// The scalar form of Vec's select: a where c > 0, else b.
template <class T, class = std::enable_if_t<std::is_floating_point_v<T>>>
[[gnu::always_inline]] inline T select(T c, T a, T b) {
  return c > T(0) ? a : b;
}

inline bool aligned(const void* p, std::size_t to = bytes) { return reinterpret_cast<std::uintptr_t>(p) % to == 0; }

// Formulas written once for a cell (U = T) and for a register of cells (U = Vec<T>): load, sqrt and
// clamp with the same spelling for both.
template <class U, class T>
[[gnu::always_inline]] inline U load(const T* p) {
  if constexpr (std::is_same_v<U, T>) return *p;
  else return U::load(p);
}
template <class T, class = std::enable_if_t<std::is_floating_point_v<T>>>
[[gnu::always_inline]] inline T sqrt(T x) {
  return std::sqrt(x);
}
template <class T>
[[gnu::always_inline]] inline Vec<T> sqrt(Vec<T> x) {
#if defined(__AVX512F__)
  // the zero-masked forms: GCC 12 warns on the merge source the unmasked ones leave undefined
  if constexpr (std::is_same_v<T, double>) x.v = (typename Vec<T>::native)_mm512_maskz_sqrt_pd(__mmask8(0xff), (__m512d)x.v);
  else x.v = (typename Vec<T>::native)_mm512_maskz_sqrt_ps(__mmask16(0xffff), (__m512)x.v);
#elif defined(__AVX__)
  if constexpr (std::is_same_v<T, double>) x.v = (typename Vec<T>::native)_mm256_sqrt_pd((__m256d)x.v);
  else x.v = (typename Vec<T>::native)_mm256_sqrt_ps((__m256)x.v);
#else
  if constexpr (std::is_same_v<T, double>) x.v = (typename Vec<T>::native)_mm_sqrt_pd((__m128d)x.v);
  else x.v = (typename Vec<T>::native)_mm_sqrt_ps((__m128)x.v);
#endif
  return x;
}
template <class T, class = std::enable_if_t<std::is_floating_point_v<T>>>
[[gnu::always_inline]] inline T clamp(T x, T lo, T hi) {
  return x < lo ? lo : (x > hi ? hi : x);
}
template <class T>
[[gnu::always_inline]] inline Vec<T> clamp(Vec<T> x, Vec<T> lo, Vec<T> hi) {
  x.v = x.v < lo.v ? lo.v : x.v;
  x.v = x.v > hi.v ? hi.v : x.v;
  return x;
}

// 1 in the lanes whose byte p[lane] has no bit of `bits`, else 0 (a register's width of bytes read).
template <class T>
[[gnu::always_inline]] inline Vec<T> lanes_without(const std::uint8_t* p, std::uint8_t bits) {
  constexpr int w = Vec<T>::width;
  typedef std::uint8_t lane_bytes __attribute__((vector_size(w)));
  typedef std::conditional_t<sizeof(T) == 8, std::int64_t, std::int32_t> I;
  typedef I lane_ints __attribute__((vector_size(bytes)));
  lane_bytes b;
  std::memcpy(&b, p, w);
  b &= bits;
  const lane_ints iv = __builtin_convertvector(b, lane_ints);
  Vec<T> r;
  r.v = iv == 0 ? typename Vec<T>::native{} + T(1) : typename Vec<T>::native{};
  return r;
}

// Whether any of the register's width of bytes from p is non-zero (one or two 8-byte tests).
template <class T>
[[gnu::always_inline]] inline bool any_lane_byte(const std::uint8_t* p) {
  constexpr int w = Vec<T>::width;
  static_assert(w % 8 == 0 || w < 8);
  if constexpr (w < 8) {
    std::uint32_t b = 0;
    std::memcpy(&b, p, w);
    return b != 0;
  } else {
    std::uint64_t b[w / 8];
    std::memcpy(b, p, w);
    std::uint64_t any = 0;
    for (int k = 0; k < w / 8; ++k) any |= b[k];
    return any != 0;
  }
}

// Sums of lattice quantities kept in double whatever T is (the free surface's mass exchange):
// a register of T cells as double lanes (one register for T = double, two halves for float).
template <class T>
struct WideSum {
  static constexpr int parts = int(sizeof(double) / sizeof(T));
  Vec<double> part[parts];
  [[gnu::always_inline]] WideSum() {
    for (auto& p : part) p = Vec<double>(0.0);
  }
  [[gnu::always_inline]] static Vec<double> widen(const Vec<T>& a, int k) {
    if constexpr (std::is_same_v<T, double>) return a;
    else {
      typedef float half __attribute__((vector_size(bytes / 2)));
      half h;
      std::memcpy(&h, reinterpret_cast<const char*>(&a.v) + k * (bytes / 2), bytes / 2);
      Vec<double> r;
      r.v = __builtin_convertvector(h, typename Vec<double>::native);
      return r;
    }
  }
  // += a - b, lane by lane in double
  [[gnu::always_inline]] void add_difference(const Vec<T>& a, const Vec<T>& b) {
    for (int k = 0; k < parts; ++k) part[k] += widen(a, k) - widen(b, k);
  }
  // p[0 .. n) += the sums of the first n lanes (n = the register's width: whole-register loads)
  [[gnu::always_inline]] void add_to(double* p, int n) const {
    constexpr int w = Vec<double>::width;
    if (n == parts * w) {
      for (int k = 0; k < parts; ++k) (Vec<double>::load(p + k * w) + part[k]).store(p + k * w);
    } else {
      for (int l = 0; l < parts * w; ++l)
        if (l < n) p[l] += part[l / w].v[l % w];
    }
  }
};

}  // namespace simd
}  // namespace lbm
