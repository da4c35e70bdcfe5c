#pragma once
// A run of consecutive fluid cells along x: the work unit of the stream-collide kernels.
#include <cstddef>
#include <cstdint>

namespace lbm {

struct Span {
  std::size_t start;   // linear index of the first cell
  std::uint32_t length;
};

}  // namespace lbm
