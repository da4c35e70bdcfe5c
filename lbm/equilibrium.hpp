#pragma once
// Moments and second-order equilibrium of D3Q19 on weight-shifted populations s_i = f_i - w_i
// (DESIGN 5.1). With drho = rho - 1:  drho = sum s_i,  j = sum s_i c_i  (sum w_i c_i = 0),
// s_i^eq = w_i [drho + rho (3 c.u + 4.5 (c.u)^2 - 1.5 u.u)]   (Qian et al. 1992).
// T is a scalar, or a simd::Vec of cells (lbm/stream_collide_simd.hpp).
#include "lbm/d3q19.hpp"

namespace lbm {

template <class T>
inline void moments(const T* s, T& drho, T* j) {
  using namespace d3q19;
  T r = 0, jx = 0, jy = 0, jz = 0;
#pragma GCC unroll 19
  for (int i = 0; i < Q; ++i) {
    r += s[i];
    jx += T(c[i][0]) * s[i];
    jy += T(c[i][1]) * s[i];
    jz += T(c[i][2]) * s[i];
  }
  drho = r;
  j[0] = jx; j[1] = jy; j[2] = jz;
}

template <class T>
inline void equilibrium_shifted(T drho, T rho, const T* u, T* seq) {
  using namespace d3q19;
  const T usq = T(1.5) * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  seq[0] = T(w[0]) * (drho - rho * usq);
  // Opposite pairs share the even part and flip the odd one: c_ibar . u = -c_i . u.
#pragma GCC unroll 9
  for (int i = 1; i <= 9; ++i) {
    const T cu = T(c[i][0]) * u[0] + T(c[i][1]) * u[1] + T(c[i][2]) * u[2];
    const T even = T(w[i]) * (drho + rho * (T(4.5) * cu * cu - usq));
    const T odd = T(w[i]) * rho * T(3) * cu;
    seq[i] = even + odd;
    seq[i + 9] = even - odd;
  }
}

}  // namespace lbm
