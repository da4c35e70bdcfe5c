#pragma once
// The cell update, written once for every fluid kernel (DESIGN 5.8): one cell (U = T) or a register
// of consecutive cells (U = simd::Vec<T>), in place on its pulled weight-shifted populations s:
//   1. moments drho = sum s_i, j = sum s_i c_i (lbm/equilibrium.hpp);
//   2. the body force F of the scene's force policy (lbm/forcing.hpp) and Guo's velocity
//      u = (j + F/2) / rho (Guo, Zheng & Shi 2002);
//   3. the relaxation rate: fixed for the scene (FixedRates: w+ and w- formed once per thread), or
//      the provider's rate for this cell from its non-equilibrium (lbm/relaxation.hpp; the
//      rheology and LES providers of lbm/rheology/compose_relaxation.hpp);
//   4. the collision: BGK or TRT with Guo forcing (lbm/collision.hpp), in the pair form without a
//      separate equilibrium when the rate is fixed (lbm/pair_collide.hpp, equal up to round-off);
//      with a solid term (lbm/psm/solid_term.hpp) the partially saturated collision of Noble &
//      Torczynski (1998) in its pair form.
// Policies are template parameters, chosen once per scene (bind_rates, the solid term by the
// kernel's work list): no branch per cell. Each kernel keeps only its own part: streaming (rows or
// registers), boundary links (bounce-back, the free-slip mirror), the free surface's mass exchange
// and gas-side reconstruction, and the stores (lbm/stream_collide*.hpp, lbm/psm/psm_kernel.hpp,
// lbm/free_surface/*).
#include <cstddef>
#include <type_traits>

#include "lbm/collision.hpp"
#include "lbm/d3q19.hpp"
#include "lbm/equilibrium.hpp"
#include "lbm/pair_collide.hpp"
#include "lbm/psm/solid_term.hpp"
#include "lbm/relaxation.hpp"

namespace lbm {

// Relaxation rates fixed for the whole scene (a ConstantOmega provider): w+, w- (TRT; w+ for BGK)
// and x = tau - 1/2 (the solid weight of Noble & Torczynski), formed once.
template <class T, class Collision>
struct FixedRates {
  T omega, omega_m, x;
  FixedRates(const Collision& col, T omega_p) : omega(omega_p), omega_m(omega_p), x(T(1) / omega_p - T(0.5)) {
    if constexpr (std::is_same_v<Collision, TRT>) omega_m = col.omega_minus(omega_p);
  }
};

template <class R>
struct is_fixed_rates : std::false_type {};
template <class T, class C>
struct is_fixed_rates<FixedRates<T, C>> : std::true_type {};

// The scene's relaxation as the update takes it: a constant rate becomes FixedRates, any other
// provider is used as it is (called per cell).
template <class T, class Collision, class Relax>
inline auto bind_rates(const Collision& col, const Relax& relax) {
  if constexpr (std::is_same_v<Relax, ConstantOmega<T>>) return FixedRates<T, Collision>(col, relax.omega);
  else return relax;
}

// No solid term: the plain fluid collision.
struct NoSolid {
  static constexpr bool active = false;
};

// What the update leaves for the kernel's stores: density, Guo velocity, body force.
template <class U>
struct CellMoments {
  U drho, rho, u[3], F[3];
};

// The partially saturated collision with rates w+, w- and x = tau - 1/2; beta = B/E into the term.
template <bool forced, class U>
[[gnu::always_inline]] inline void solid_collide(U* s, const CellMoments<U>& m, U omega, U omega_m, U x,
                                                 psm::SolidTerm<U>& solid) {
  solid.beta = psm::solid_beta(solid.sol.E, x, solid.nt_weighting);
  psm::psm_collide<forced>(s, m.drho, m.rho, m.u, m.F, omega, omega_m, solid.beta, solid.sol.EU, solid.sol.EUU,
                           solid.sol.E);
}

template <class U, class Collision, class Rates, class Force, class Solid>
[[gnu::always_inline]] inline CellMoments<U> update_cell(U* s, std::size_t cell, const Collision& col, const Rates& rates,
                                                         const Force& force, Solid& solid) {
  CellMoments<U> m;
  U j[3];
  moments(s, m.drho, j);
  m.rho = U(1) + m.drho;
  const U inv_rho = U(1) / m.rho;
  if constexpr (Force::active) {
    force(cell, m.rho, m.F);
    for (int a = 0; a < 3; ++a) m.u[a] = (j[a] + U(0.5) * m.F[a]) * inv_rho;
  } else {
    m.F[0] = m.F[1] = m.F[2] = U(0);
    for (int a = 0; a < 3; ++a) m.u[a] = j[a] * inv_rho;
  }
  if constexpr (is_fixed_rates<Rates>::value) {
    if constexpr (Solid::active) solid_collide<Force::active>(s, m, U(rates.omega), U(rates.omega_m), U(rates.x), solid);
    else pair_collide<Force::active, false>(s, m.drho, m.rho, m.u, m.F, U(rates.omega), U(rates.omega_m));
  } else {
    U seq[d3q19::Q];
    equilibrium_shifted(m.drho, m.rho, m.u, seq);
    const U omega = rates(cell, s, seq, m.rho, m.u, m.F);
    if constexpr (Solid::active) {
      U omega_m = omega;
      if constexpr (std::is_same_v<Collision, TRT>) omega_m = col.omega_minus(omega);
      solid_collide<Force::active>(s, m, omega, omega_m, U(1) / omega - U(0.5), solid);
    } else {
      col.collide(s, seq, omega, m.u, m.F);
    }
  }
  return m;
}

template <class U, class Collision, class Rates, class Force>
[[gnu::always_inline]] inline CellMoments<U> update_cell(U* s, std::size_t cell, const Collision& col, const Rates& rates,
                                                         const Force& force) {
  NoSolid none;
  return update_cell(s, cell, col, rates, force, none);
}

}  // namespace lbm
