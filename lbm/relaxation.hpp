#pragma once
// Relaxation-time providers chosen once per scene (DESIGN 2, 5.5): each returns w+ = 1/tau+ for a
// cell. The signature carries the cell's populations and equilibrium so that rheology providers
// (strain rate from the non-equilibrium stress) share the kernel with the Newtonian one.
#include <cstddef>
#include <type_traits>

#include "lbm/simd.hpp"

namespace lbm {

// Providers that also evaluate on a register of cells (simd::Vec<T>) say register_form = true;
// kernels then update runs of bulk cells a register at a time (lbm/free_surface/liquid_run_simd.hpp).
template <class R, class = void>
struct has_register_form : std::false_type {};
template <class R>
struct has_register_form<R, std::enable_if_t<R::register_form>> : std::true_type {};

// Providers whose register form writes a per-cell state byte for every lane say records_state =
// true; they keep their writes below flags.end, which a kernel whose partial registers can reach
// past its work unit sets to the unit's end with bound_state_writes (the lanes past the unit are
// cells of another thread).
template <class R, class = void>
struct records_state : std::false_type {};
template <class R>
struct records_state<R, std::enable_if_t<R::records_state>> : std::true_type {};
template <class R>
inline void bound_state_writes(R& rates, std::size_t end) {
  if constexpr (records_state<R>::value) rates.flags.end = end;
}

// Newtonian fluid, one tau everywhere: no per-cell field.
template <class T>
struct ConstantOmega {
  static constexpr bool register_form = true;
  T omega;
  inline T operator()(std::size_t, const T*, const T*, T, const T*, const T*) const { return omega; }
  using V = simd::Vec<T>;
  inline V operator()(std::size_t, const V*, const V*, V, const V*, const V*) const { return V(omega); }
};

// Per-cell tau given by a field (e.g. set by a model outside the kernel).
template <class T>
struct FieldOmega {
  const T* omega;
  inline T operator()(std::size_t cell, const T*, const T*, T, const T*, const T*) const { return omega[cell]; }
};

}  // namespace lbm
