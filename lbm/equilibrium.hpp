#pragma once
// Moments and second-order equilibrium of D3Q19 on weight-shifted populations s_i = f_i - w_i
// (DESIGN 5.1). With drho = rho - 1:  drho = sum s_i,  j = sum s_i c_i  (sum w_i c_i = 0),
// s_i^eq = w_i [drho + rho (3 c.u + 4.5 (c.u)^2 - 1.5 u.u)]   (Qian et al. 1992).
// T is a scalar, or a simd::Vec of cells (lbm/stream_collide_simd.hpp).
#include "lbm/d3q19.hpp"
#include "lbm/lattice_sums.hpp"

namespace lbm {

template <class T>
[[gnu::always_inline]] inline void moments(const T* s, T& drho, T* j) {
  using namespace d3q19;
  T r = 0;
#pragma GCC unroll 19
  for (int i = 0; i < Q; ++i) r += s[i];
  drho = r;
  j[0] = moment<0>(s);  // the zero terms of sum_i c_i s_i skipped (lbm/lattice_sums.hpp)
  j[1] = moment<1>(s);
  j[2] = moment<2>(s);
}

template <class T>
[[gnu::always_inline]] inline void equilibrium_shifted(T drho, T rho, const T* u, T* seq) {
  using namespace d3q19;
  const T usq = T(1.5) * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  seq[0] = T(w[0]) * (drho - rho * usq);
  // Opposite pairs share the even part and flip the odd one: c_ibar . u = -c_i . u.
  for_q<9>([&](auto k) __attribute__((always_inline)) {
    constexpr int i = k + 1;
    const T cu = cdot<i>(u);
    const T even = T(w[i]) * (drho + rho * (T(4.5) * cu * cu - usq));
    const T odd = T(w[i]) * rho * T(3) * cu;
    seq[i] = even + odd;
    seq[i + 9] = even - odd;
  });
}

}  // namespace lbm
