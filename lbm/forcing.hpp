#pragma once
// Body-force providers for the Guo forcing term, chosen once per scene. The value type V is T,
// or a simd::Vec<T> of cells in the specialised kernel.
#include <cstddef>

namespace lbm {

template <class T>
struct NoForce {
  static constexpr bool active = false;
  template <class V>
  inline void operator()(std::size_t, V, V* F) const { F[0] = F[1] = F[2] = V(0); }
};

// Uniform acceleration (gravity in lattice units): force density F = rho g.
template <class T>
struct UniformAcceleration {
  static constexpr bool active = true;
  T g[3];
  template <class V>
  inline void operator()(std::size_t, V rho, V* F) const {
    F[0] = rho * V(g[0]); F[1] = rho * V(g[1]); F[2] = rho * V(g[2]);
  }
};

}  // namespace lbm
