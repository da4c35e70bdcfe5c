#pragma once
// Copy of a row buffer to memory with non-temporal (streaming) stores: the written populations
// are not read again before they leave the cache, so bypassing it saves the read-for-ownership
// traffic (about 1/3 of a D3Q19 update's bytes; notes/dependencies.md). Scalar head/tail.
#include <cstddef>
#include <cstdint>
#include <immintrin.h>

namespace lbm {

inline void stream_store(double* dst, const double* src, std::size_t n) {
  std::size_t k = 0;
#if defined(__AVX__)
  constexpr std::size_t align = 32, lanes = 4;
#else
  constexpr std::size_t align = 16, lanes = 2;
#endif
  while (k < n && (reinterpret_cast<std::uintptr_t>(dst + k) % align) != 0) { dst[k] = src[k]; ++k; }
  for (; k + lanes <= n; k += lanes) {
#if defined(__AVX__)
    _mm256_stream_pd(dst + k, _mm256_loadu_pd(src + k));
#else
    _mm_stream_pd(dst + k, _mm_loadu_pd(src + k));
#endif
  }
  for (; k < n; ++k) dst[k] = src[k];
}

inline void stream_store(float* dst, const float* src, std::size_t n) {
  std::size_t k = 0;
#if defined(__AVX__)
  constexpr std::size_t align = 32, lanes = 8;
#else
  constexpr std::size_t align = 16, lanes = 4;
#endif
  while (k < n && (reinterpret_cast<std::uintptr_t>(dst + k) % align) != 0) { dst[k] = src[k]; ++k; }
  for (; k + lanes <= n; k += lanes) {
#if defined(__AVX__)
    _mm256_stream_ps(dst + k, _mm256_loadu_ps(src + k));
#else
    _mm_stream_ps(dst + k, _mm_loadu_ps(src + k));
#endif
  }
  for (; k < n; ++k) dst[k] = src[k];
}

inline void stream_fence() { _mm_sfence(); }

}  // namespace lbm
