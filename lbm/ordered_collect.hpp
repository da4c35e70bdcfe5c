#pragma once
// A filter of an index range that runs on the OpenMP team and yields exactly what the serial loop
// yields, in its order: each thread collects its contiguous block of [0, n), then the blocks are
// concatenated by their offsets. The scratch is the caller's and keeps its capacity, so a filter
// run every step allocates nothing once warm.
#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace lbm {

template <class T>
struct OrderedCollect {
  std::vector<std::vector<T>> parts;
  std::vector<std::size_t> offsets;

  // out = [value(k) for k in 0..n-1 if keep(k)], in k order; keep(k) is called once per k (so it
  // may reset per-index state as it goes); threaded when `parallel`.
  template <class Keep, class Value>
  void run(std::size_t n, Keep&& keep, Value&& value, std::vector<T>& out, bool parallel) {
    if (!parallel) {
      out.clear();
      for (std::size_t k = 0; k < n; ++k)
        if (keep(k)) out.push_back(value(k));
      return;
    }
    const int maxt = omp_get_max_threads();
    if (int(parts.size()) < maxt) parts.resize(std::size_t(maxt));
    offsets.resize(std::size_t(maxt) + 1);
#pragma omp parallel num_threads(maxt)
    {
      const int t = omp_get_thread_num(), nt = omp_get_num_threads();
      // grown as a local vector, moved back before the barrier: the vectors in `parts` share cache
      // lines, and growing them in place has both threads write one line on every push
      std::vector<T> grow = std::move(parts[std::size_t(t)]);
      grow.clear();
      const std::size_t k0 = n * std::size_t(t) / std::size_t(nt), k1 = n * std::size_t(t + 1) / std::size_t(nt);
      for (std::size_t k = k0; k < k1; ++k)
        if (keep(k)) grow.push_back(value(k));
      parts[std::size_t(t)] = std::move(grow);
      const auto& mine = parts[std::size_t(t)];
#pragma omp barrier
#pragma omp single
      {
        offsets[0] = 0;
        for (int s = 0; s < nt; ++s) offsets[std::size_t(s) + 1] = offsets[std::size_t(s)] + parts[std::size_t(s)].size();
        out.resize(offsets[std::size_t(nt)]);
      }  // implicit barrier: out is sized for every thread
      std::copy(mine.begin(), mine.end(), out.begin() + std::ptrdiff_t(offsets[std::size_t(t)]));
    }
  }
};

}  // namespace lbm
