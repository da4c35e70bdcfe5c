#pragma once
// Compile-time lattice loops and the lattice sums c_i . v, c_i c_i : M with their zero terms left out.
// - for_q<N>(f) calls f(std::integral_constant<int, i>) for i = 0..N-1 (row loads, stores and the
//   per-direction formulas, unrolled at compile time with i a constant).
// - cdot<i>(v) = c_i . v, ccdot<i>(M) = c_i c_i : M (M symmetric: xx, yy, zz, xy, xz, yz),
//   moment<a>(s) = sum_i c_ia s_i and moment2<a, b>(s) = sum_i c_ia c_ib s_i. Under IEEE rules the compiler may not fold x * 0 (x could be
//   inf, NaN or negative), so T(c_ia) * v_a costs a multiply-add per zero component: 27 of the 57
//   in the three momentum sums of a D3Q19 cell. These forms skip the zero terms and keep the
//   order of the others, so they give the same values bit for bit (up to the sign of a zero).
#include <utility>

#include "lbm/d3q19.hpp"

namespace lbm {

// Callers mark their lambdas __attribute__((always_inline)) (the [[gnu::]] spelling there would
// apply to the lambda type and be ignored): the unrolled bodies must not be left as calls.
template <class F, int... I>
[[gnu::always_inline]] inline void for_q_seq(F& f, std::integer_sequence<int, I...>) {
  (f(std::integral_constant<int, I>{}), ...);
}
template <int N, class F>
[[gnu::always_inline]] inline void for_q(F&& f) {
  for_q_seq(f, std::make_integer_sequence<int, N>{});
}

namespace lattice_sum {

template <class T>
struct Zero {};  // an empty sum so far
template <int... K>
struct Coeffs {};

template <int k, class T>
[[gnu::always_inline]] inline T scaled(T v) {
  if constexpr (k == 1) return v;
  else if constexpr (k == -1) return -v;
  else return T(k) * v;
}
template <int k, class T>
[[gnu::always_inline]] inline auto add_term(Zero<T>, T v) {
  if constexpr (k == 0) return Zero<T>{};
  else return scaled<k>(v);
}
template <int k, class T>
[[gnu::always_inline]] inline T add_term(T acc, T v) {
  if constexpr (k == 0) return acc;
  else if constexpr (k == 1) return acc + v;
  else if constexpr (k == -1) return acc - v;
  else return acc + T(k) * v;
}
template <class T>
[[gnu::always_inline]] inline T value(Zero<T>) { return T(0); }
template <class T>
[[gnu::always_inline]] inline T value(T x) { return x; }

// sum_n K_n v[n] in the order of n, zero coefficients skipped
template <class T, class Acc>
[[gnu::always_inline]] inline T linear(Acc acc, const T*, Coeffs<>) { return value<T>(acc); }
template <class T, class Acc, int k, int... ks>
[[gnu::always_inline]] inline T linear(Acc acc, const T* v, Coeffs<k, ks...>) {
  return linear<T>(add_term<k>(acc, v[0]), v + 1, Coeffs<ks...>{});
}
template <int a, class T, int... I>
[[gnu::always_inline]] inline T moment(const T* s, std::integer_sequence<int, I...>) {
  return linear<T>(Zero<T>{}, s, Coeffs<d3q19::c[I][a]...>{});
}

template <int a, int b, class T, int... I>
[[gnu::always_inline]] inline T moment2(const T* s, std::integer_sequence<int, I...>) {
  return linear<T>(Zero<T>{}, s, Coeffs<d3q19::c[I][a] * d3q19::c[I][b]...>{});
}

}  // namespace lattice_sum

// c_i . v
template <int i, class T>
[[gnu::always_inline]] inline T cdot(const T* v) {
  using d3q19::c;
  return lattice_sum::linear<T>(lattice_sum::Zero<T>{}, v, lattice_sum::Coeffs<c[i][0], c[i][1], c[i][2]>{});
}
// c_i c_i : M, M = (xx, yy, zz, xy, xz, yz)
template <int i, class T>
[[gnu::always_inline]] inline T ccdot(const T* M) {
  using d3q19::c;
  constexpr int x = c[i][0], y = c[i][1], z = c[i][2];
  return lattice_sum::linear<T>(lattice_sum::Zero<T>{}, M,
                                lattice_sum::Coeffs<x * x, y * y, z * z, 2 * x * y, 2 * x * z, 2 * y * z>{});
}
// sum_i c_ia s_i over the Q populations
template <int a, class T>
[[gnu::always_inline]] inline T moment(const T* s) {
  return lattice_sum::moment<a, T>(s, std::make_integer_sequence<int, d3q19::Q>{});
}
// sum_i c_ia c_ib s_i over the Q populations
template <int a, int b, class T>
[[gnu::always_inline]] inline T moment2(const T* s) {
  return lattice_sum::moment2<a, b, T>(s, std::make_integer_sequence<int, d3q19::Q>{});
}

}  // namespace lbm
