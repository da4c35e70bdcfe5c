#pragma once
// Smagorinsky LES relaxation provider, closed form (DESIGN 5.2, 5.5).
// Smagorinsky (1963) eddy viscosity nu_t = (C_s Delta)^2 |S|, |S| = sqrt(2 S:S), Delta = dx = 1.
// In LBM the total relaxation time tau = tau_0 + tau_t, tau_t = 3 nu_t, and |S| = b / tau
// (lbm/rheology/strain_rate.hpp) depends on tau itself; substituting gives the quadratic
//   tau^2 - tau_0 tau - 3 C_s^2 b = 0   =>   tau = (tau_0 + sqrt(tau_0^2 + 12 C_s^2 b)) / 2,
// which is the closed form of Hou, Sterling, Chen & Doolen (1996), "A lattice Boltzmann subgrid
// model for high Reynolds number flows", Fields Inst. Comm. 6:151: tau = [tau_0 + sqrt(tau_0^2 +
// 18 sqrt(2) C^2 sqrt(Pi:Pi)/rho)]/2 (here with the Guo-corrected Pc: 12 C^2 b = 18 sqrt2 C^2 |Pc|/rho).
// Same closure in Malaspinas & Sagaut (2012), J. Fluid Mech. 700:514.
//
// With per-cell fields tau_0(cell) = 1/2 + 3 a(cell) mu_0, a = M / rho_f (lbm/rheology/cell_policies.hpp).
// The result is clamped to [tau_min, tau_max] and the cell's state byte records a clamp.
//
// Usage in any kernel that calls the relaxation provider once per cell after the equilibrium:
//   lbm::SmagorinskyOmega<double> les{mu0, 3 * Cs * Cs, tau_min, tau_max, {}, {}};
//   double omega = les(cell, s, seq, rho, u, F);   // = 1 / tau_eff
// or lbm::make_smagorinsky<T>(tau0, Cs, tau_min, tau_max).
#include <algorithm>
#include <cstddef>
#include <cmath>
#include <type_traits>

#include "lbm/rheology/cell_policies.hpp"
#include "lbm/rheology/strain_rate.hpp"

namespace lbm {

template <class T, class Cells = rheology::UniformCells<T>, class Flags = rheology::NoFlags>
struct SmagorinskyOmega {
  T mu0;       // molecular viscosity (lattice), tau_0 = 1/2 + 3 a mu0
  T c2x3;      // 3 C_s^2
  T tau_min, tau_max;
  Cells cells{};
  Flags flags{};

  // Also on a register of cells (simd::Vec<T>). With state bytes (CellFlags) the register form
  // writes the bytes of its lanes below flags.end (records_state): a kernel bounds them by its work
  // unit's end (lbm::bound_state_writes), and lanes past a partial register's cells within the unit
  // are cells it updates later.
  static constexpr bool register_form = true;
  static constexpr bool records_state = !std::is_same_v<Flags, rheology::NoFlags>;

  // tau for a given b = tau |S| and cell scale a (exposed for tests); U = T or simd::Vec<T>.
  template <class U>
  inline U tau_of(U b, U a) const {
    const U tau0 = U(0.5) + U(3) * a * U(mu0);
    return U(0.5) * (tau0 + simd::sqrt(tau0 * tau0 + U(4) * U(c2x3) * b));
  }

  inline T operator()(std::size_t cell, const T* s, const T* seq, T rho, const T* u, const T* F) const {
    const T b = rheology::strain_rate_times_tau(s, seq, rho, u, F);
    const T t = tau_of(b, cells(cell));
    // branch-free clamp (selects), so the cell loop stays vectorised
    const T tau = simd::clamp(t, tau_min, tau_max);
    const std::uint8_t st = t > tau_max ? rheology::kClampedHigh : (t < tau_min ? rheology::kClampedLow : rheology::kYielded);
    flags(cell, st);
    return T(1) / tau;
  }
  // the cells cell .. cell + width of a register
  using V = simd::Vec<T>;
  inline V operator()(std::size_t cell, const V* s, const V* seq, V rho, const V* u, const V* F) const {
    const V b = rheology::strain_rate_times_tau(s, seq, rho, u, F);
    const V t = tau_of(b, cells.template at<V>(cell));
    if constexpr (records_state)
      for (int k = 0; k < V::width; ++k)
        flags.lane(cell + std::size_t(k), t.v[k] > tau_max ? rheology::kClampedHigh
                                                      : (t.v[k] < tau_min ? rheology::kClampedLow : rheology::kYielded));
    return V(1) / simd::clamp(t, V(tau_min), V(tau_max));
  }
};

template <class T>
SmagorinskyOmega<T> make_smagorinsky(double tau0, double cs, double tau_min = 0.5 + 1e-9, double tau_max = 1e3) {
  return SmagorinskyOmega<T>{T((tau0 - 0.5) / 3.0), T(3.0 * cs * cs), T(tau_min), T(tau_max), {}, {}};
}

}  // namespace lbm
