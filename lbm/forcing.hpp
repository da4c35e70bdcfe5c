#pragma once
// Body-force providers for the Guo forcing term, chosen once per scene.
#include <cstddef>

namespace lbm {

template <class T>
struct NoForce {
  static constexpr bool active = false;
  inline void operator()(std::size_t, T, T* F) const { F[0] = F[1] = F[2] = T(0); }
};

// Uniform acceleration (gravity in lattice units): force density F = rho g.
template <class T>
struct UniformAcceleration {
  static constexpr bool active = true;
  T g[3];
  inline void operator()(std::size_t, T rho, T* F) const {
    F[0] = rho * g[0]; F[1] = rho * g[1]; F[2] = rho * g[2];
  }
};

}  // namespace lbm
