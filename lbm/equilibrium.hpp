#pragma once
// Moments and second-order equilibrium of D3Q19 on weight-shifted populations s_i = f_i - w_i
// (DESIGN 5.1). With drho = rho - 1:  drho = sum s_i,  j = sum s_i c_i  (sum w_i c_i = 0),
// s_i^eq = w_i [drho + rho (3 c.u + 4.5 (c.u)^2 - 1.5 u.u)]   (Qian et al. 1992).
// The q loops run at compile time (lbm/simd.hpp): the c_i products reduce to signed sums, and T
// may be a scalar or a simd::Vec of cells; the functions are always inlined into the cell loops.
#include "lbm/d3q19.hpp"
#include "lbm/simd.hpp"

namespace lbm {

// c_i . v for a compile-time direction i.
template <int i, class T>
[[gnu::always_inline]] inline T dot_c(const T* v) {
  return dot_int<d3q19::c[i][0], d3q19::c[i][1], d3q19::c[i][2]>(v);
}

template <class T>
[[gnu::always_inline]] inline void moments(const T* s, T& drho, T* j) {
  using namespace d3q19;
  T r = s[0], jx = 0, jy = 0, jz = 0;
  for_q<Q - 1>([&](auto k) __attribute__((always_inline)) {
    constexpr int i = k + 1;
    r += s[i];
    jx = add_times<c[i][0]>(jx, s[i]);
    jy = add_times<c[i][1]>(jy, s[i]);
    jz = add_times<c[i][2]>(jz, s[i]);
  });
  drho = r;
  j[0] = jx; j[1] = jy; j[2] = jz;
}

template <class T>
[[gnu::always_inline]] inline void equilibrium_shifted(T drho, T rho, const T* u, T* seq) {
  using namespace d3q19;
  const T usq = T(1.5) * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  seq[0] = T(w[0]) * (drho - rho * usq);
  // Opposite pairs share the even part and flip the odd one: c_ibar . u = -c_i . u.
  for_q<9>([&](auto k) __attribute__((always_inline)) {
    constexpr int i = k + 1;
    const T cu = dot_c<i>(u);
    const T even = T(w[i]) * (drho + rho * (T(4.5) * cu * cu - usq));
    const T odd = T(w[i]) * rho * T(3) * cu;
    seq[i] = even + odd;
    seq[i + 9] = even - odd;
  });
}

}  // namespace lbm
