#pragma once
// A sum over n terms in a fixed association, threaded or not: the same bits on any thread count.
//
//   double m = lbm::ordered_sum(spans.size(), [&](std::size_t s) { return span_mass(s); }, threaded);
//
// The terms are cut into kOrderedSumBlocks contiguous blocks (by index, whatever the thread count);
// each block is summed in index order and the block sums are added in block order. A serial loop
// over all terms associates differently, so the two differ at round-off; the blocked sum is the one
// the callers use on every path. No allocation (the block sums live on the stack).
#include <cstddef>

namespace lbm {

inline constexpr int kOrderedSumBlocks = 64;

template <class Term>
double ordered_sum(std::size_t n, Term&& term, bool threaded) {
  double part[kOrderedSumBlocks];
#pragma omp parallel for schedule(static) if (threaded)
  for (int b = 0; b < kOrderedSumBlocks; ++b) {
    const std::size_t k0 = n * std::size_t(b) / kOrderedSumBlocks, k1 = n * std::size_t(b + 1) / kOrderedSumBlocks;
    double s = 0.0;
    for (std::size_t k = k0; k < k1; ++k) s += term(k);
    part[b] = s;
  }
  double s = 0.0;
  for (int b = 0; b < kOrderedSumBlocks; ++b) s += part[b];
  return s;
}

}  // namespace lbm
