#pragma once
// Collision operators with Guo forcing (DESIGN 5.2), acting in place on shifted populations.
// Guo et al. (2002): u = (j + F/2)/rho and the source
//   S_i = w_i [3 (c_i - u).F + 9 (c_i.u)(c_i.F)],
// split for TRT into its even part S_i^+ = w_i [9 (c_i.u)(c_i.F) - 3 u.F] and odd part S_i^- = 3 w_i c_i.F.
// BGK:  s_i <- s_i - w (s_i - s_i^eq) + (1 - w/2) S_i.
// TRT (Ginzburg 2008): even/odd parts relax with w+ and w-, tied by the magic parameter
//   Lambda = (1/w+ - 1/2)(1/w- - 1/2); Lambda = 3/16 puts half-way bounce-back walls exactly
//   for Poiseuille flow.
// T is a scalar, or a simd::Vec of cells (lbm/stream_collide_simd.hpp). The `unforced` forms are
// the same updates with F = 0 (S_i = 0), for kernels without a body force.
#include "lbm/d3q19.hpp"
#include "lbm/lattice_sums.hpp"

namespace lbm {

enum class CollisionModel { bgk, trt };

struct BGK {
  template <class T>
  [[gnu::always_inline]] static inline void collide(T* s, const T* seq, T omega, const T* u, const T* F) {
    using namespace d3q19;
    const T uF = u[0] * F[0] + u[1] * F[1] + u[2] * F[2];
    const T kf = T(1) - T(0.5) * omega;
    for_q<Q>([&](auto i) __attribute__((always_inline)) {
      const T cu = cdot<i>(u), cF = cdot<i>(F);
      const T S = T(w[i]) * (T(3) * (cF - uF) + T(9) * cu * cF);
      s[i] = s[i] - omega * (s[i] - seq[i]) + kf * S;
    });
  }
  template <class T>
  static inline void collide_unforced(T* s, const T* seq, T omega) {
#pragma GCC unroll 19
    for (int i = 0; i < d3q19::Q; ++i) s[i] = s[i] - omega * (s[i] - seq[i]);
  }
};

struct TRT {
  double magic = 3.0 / 16.0;
  // w- from w+ and Lambda.
  template <class T>
  inline T omega_minus(T omega_p) const {
    return T(1) / (T(0.5) + T(magic) / (T(1) / omega_p - T(0.5)));
  }
  template <class T>
  [[gnu::always_inline]] inline void collide(T* s, const T* seq, T omega_p, const T* u, const T* F) const {
    collide(s, seq, omega_p, omega_minus(omega_p), u, F);
  }
  template <class T>
  [[gnu::always_inline]] static inline void collide(T* s, const T* seq, T omega_p, T omega_m, const T* u, const T* F) {
    using namespace d3q19;
    const T uF = u[0] * F[0] + u[1] * F[1] + u[2] * F[2];
    const T kp = T(1) - T(0.5) * omega_p, km = T(1) - T(0.5) * omega_m;
    s[0] = s[0] - omega_p * (s[0] - seq[0]) + kp * T(w[0]) * T(-3) * uF;
    for_q<9>([&](auto k) __attribute__((always_inline)) {
      constexpr int i = k + 1, o = i + 9;
      const T cu = cdot<i>(u), cF = cdot<i>(F);
      const T Sp = T(w[i]) * (T(9) * cu * cF - T(3) * uF);
      const T Sm = T(w[i]) * T(3) * cF;
      const T np = T(0.5) * ((s[i] + s[o]) - (seq[i] + seq[o]));
      const T nm = T(0.5) * ((s[i] - s[o]) - (seq[i] - seq[o]));
      const T dp = -omega_p * np + kp * Sp, dm = -omega_m * nm + km * Sm;
      s[i] = s[i] + dp + dm;
      s[o] = s[o] + dp - dm;
    });
  }
  template <class T>
  static inline void collide_unforced(T* s, const T* seq, T omega_p, T omega_m) {
    s[0] = s[0] - omega_p * (s[0] - seq[0]);
#pragma GCC unroll 9
    for (int i = 1; i <= 9; ++i) {
      const int o = i + 9;
      const T np = T(0.5) * ((s[i] + s[o]) - (seq[i] + seq[o]));
      const T nm = T(0.5) * ((s[i] - s[o]) - (seq[i] - seq[o]));
      const T dp = -omega_p * np, dm = -omega_m * nm;
      s[i] = s[i] + dp + dm;
      s[o] = s[o] + dp - dm;
    }
  }
};

}  // namespace lbm
