#pragma once
// D3Q19 lattice: the single source of truth for velocities, weights and opposites (DESIGN 5.1).
// Ordering: 0 = rest; 1..9 and 10..18 are opposite pairs, opposite(i) = i + 9 for i in 1..9.
#include <array>
#include <cstddef>

namespace lbm::d3q19 {

inline constexpr int Q = 19;
inline constexpr double cs2 = 1.0 / 3.0;

inline constexpr std::array<std::array<int, 3>, Q> c = {{
    {0, 0, 0},
    {1, 0, 0}, {0, 1, 0}, {0, 0, 1},
    {1, 1, 0}, {1, -1, 0}, {1, 0, 1}, {1, 0, -1}, {0, 1, 1}, {0, 1, -1},
    {-1, 0, 0}, {0, -1, 0}, {0, 0, -1},
    {-1, -1, 0}, {-1, 1, 0}, {-1, 0, -1}, {-1, 0, 1}, {0, -1, -1}, {0, -1, 1},
}};

inline constexpr double w0 = 1.0 / 3.0, w1 = 1.0 / 18.0, w2 = 1.0 / 36.0;
inline constexpr std::array<double, Q> w = {w0, w1, w1, w1, w2, w2, w2, w2, w2, w2,
                                            w1, w1, w1, w2, w2, w2, w2, w2, w2};

constexpr int opposite(int i) { return i == 0 ? 0 : (i <= 9 ? i + 9 : i - 9); }

inline constexpr std::array<int, Q> opp = [] {
  std::array<int, Q> o{};
  for (int i = 0; i < Q; ++i) o[i] = opposite(i);
  return o;
}();

}  // namespace lbm::d3q19
