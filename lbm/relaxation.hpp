#pragma once
// Relaxation-time providers chosen once per scene (DESIGN 2, 5.5): each returns w+ = 1/tau+ for a
// cell. The signature carries the cell's populations and equilibrium so that rheology providers
// (strain rate from the non-equilibrium stress) share the kernel with the Newtonian one.
#include <cstddef>

namespace lbm {

// Newtonian fluid, one tau everywhere: no per-cell field.
template <class T>
struct ConstantOmega {
  T omega;
  inline T operator()(std::size_t, const T*, const T*, T, const T*, const T*) const { return omega; }
};

// Per-cell tau given by a field (e.g. set by a model outside the kernel).
template <class T>
struct FieldOmega {
  const T* omega;
  inline T operator()(std::size_t cell, const T*, const T*, T, const T*, const T*) const { return omega[cell]; }
};

}  // namespace lbm
