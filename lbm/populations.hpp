#pragma once
// SoA storage of the 19 populations of every cell (DESIGN 5.1). Stored shifted by their weight,
// s_i = f_i - w_i, so that float storage keeps its mantissa for the deviations from rest.
// The 19 arrays live in one aligned block; each starts `stagger` bytes later in the 4 KiB page
// than the previous one, to avoid cache-set / 4K aliasing between the streams (notes/dependencies.md).
// Element 1 of every array is 64-byte aligned (see Grid: interior rows start at x = 1).
#include <array>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <new>

#include <sys/mman.h>

#include "lbm/d3q19.hpp"

namespace lbm {

template <class T>
class Populations {
 public:
  Populations() = default;
  // `extra_stagger` shifts the whole block so two buffers do not alias each other either.
  explicit Populations(std::size_t n, std::size_t extra_stagger = 0) { allocate(n, extra_stagger); }
  Populations(const Populations&) = delete;
  Populations& operator=(const Populations&) = delete;
  Populations(Populations&& o) noexcept { swap(o); }
  Populations& operator=(Populations&& o) noexcept { swap(o); return *this; }
  ~Populations() { std::free(block_); }

  void allocate(std::size_t n, std::size_t extra_stagger = 0) {
    std::free(block_);
    n_ = n;
    constexpr std::size_t page = 4096, stagger = 192;  // 3 cache lines between array starts
    const std::size_t bytes = ((n * sizeof(T) + page - 1) / page) * page + stagger;
    const std::size_t total = bytes * d3q19::Q + page + extra_stagger + 64;
    // Large blocks on 2 MiB boundaries, advised to transparent huge pages before the first touch:
    // 38 streams over 4 KiB pages cost TLB misses and restart the hardware prefetchers at every
    // page (measured 1.3-1.5x on the kernel, docs/performance.md). The advice is only a hint.
    const std::size_t align = total >= (std::size_t(8) << 20) ? (std::size_t(2) << 20) : page;
    const std::size_t alloc = (total + align - 1) / align * align;
    block_ = static_cast<unsigned char*>(std::aligned_alloc(align, alloc));
    if (!block_) throw std::bad_alloc();
    if (align > page) madvise(block_, alloc, MADV_HUGEPAGE);
    for (int i = 0; i < d3q19::Q; ++i)
      a_[i] = reinterpret_cast<T*>(block_ + extra_stagger + std::size_t(i) * bytes + 64 - sizeof(T));
    for (int i = 0; i < d3q19::Q; ++i) std::memset(a_[i], 0, n * sizeof(T));
  }

  std::size_t size() const { return n_; }
  T* operator[](int i) { return a_[i]; }
  const T* operator[](int i) const { return a_[i]; }
  const std::array<T*, d3q19::Q>& arrays() const { return a_; }
  // Bytes of population storage (for memory reports).
  std::size_t bytes() const { return n_ * sizeof(T) * d3q19::Q; }

  void swap(Populations& o) noexcept {
    std::swap(block_, o.block_);
    std::swap(n_, o.n_);
    std::swap(a_, o.a_);
  }

 private:
  unsigned char* block_ = nullptr;
  std::size_t n_ = 0;
  std::array<T*, d3q19::Q> a_{};
};

}  // namespace lbm
