#pragma once
// Constitutive laws and the scalar equation for tau they imply (DESIGN 5.5, seed Eq. 4).
//
// A cell delivers b = tau * gamma_dot (lbm/rheology/strain_rate.hpp), its scale a = M/rho_f and,
// with LES, the Smagorinsky c2 = C_s^2 (Delta = 1). The relaxation time must reproduce the
// viscosity of the law at the strain rate it produces itself:
//   G(tau) = tau - 1/2 - 3 [ a mu(b/tau) + c2 b/tau ] = 0,            tau in [tau_min, tau_max],
// solved for x = tau - 1/2 in [x_min, x_max] = [tau_min - 1/2, tau_max - 1/2],
// with mu(gamma_dot) capped at mu_max when the scene regularises by a cap. No stale tau is used.
//   Newtonian            mu = mu_0                                   closed form (quadratic with LES)
//   Bingham              mu = tau_0/gd + mu_p  (Bingham 1922)        closed form (linear / quadratic)
//   power law            mu = K gd^(n-1)  (Ostwald-de Waele)         bracketed Newton
//   Herschel-Bulkley     mu = tau_0/gd + K gd^(n-1)  (HB 1926; seed Eq. 4)    bracketed Newton
//   HB + Papanastasiou   mu = tau_0 (1 - exp(-m gd))/gd + K gd^(n-1) (Papanastasiou 1987, J. Rheol.
//                        31:385, eq. 5; Bingham when n = 1)          bracketed Newton
// For a root beyond the clamp the clamp value is returned and the state says so (counted cells).
#include <cmath>
#include <cstdint>
#include <limits>

#include "lbm/rheology/cell_policies.hpp"

namespace lbm::rheology {

// The solve works in x = tau - 1/2 = 3 nu, not tau: for water-like viscosities (tau - 1/2 ~ 1e-5)
// tau itself would carry only ~11 significant digits of nu in double (and ~2 in float).
template <class T>
struct Solved {
  T x;  // tau - 1/2
  std::uint8_t state;
  T tau() const { return x + T(0.5); }
};

template <class T>
inline Solved<T> clamp_x(T x, std::uint8_t state, T x_min, T x_max) {
  if (!(x <= x_max)) return {x_max, std::uint8_t(state | kClampedHigh)};  // also catches +inf
  if (x < x_min) return {x_min, std::uint8_t(state | kClampedLow)};
  return {x, state};
}

// Non-negative root of  p x^2 + q x + r = 0  with p > 0, r <= 0, without cancellation.
template <class T>
inline T quadratic_root(T p, T q, T r) {
  const T d = std::sqrt(q * q - T(4) * p * r);
  return q <= T(0) ? (d - q) / (T(2) * p) : T(-2) * r / (q + d);
}

template <class T>
struct Newtonian {
  static constexpr bool uses_strain = false;
  T mu0;
  // G = t - 1/2 - 3 a mu0 - 3 c2 b / t. With t = x + 1/2, x0 = 3 a mu0, D = 3 c2 b:
  //   x^2 + (1/2 - x0) x - (x0/2 + D) = 0   (the Smagorinsky quadratic of Hou et al. 1996 in x).
  template <bool LES>
  inline Solved<T> solve(T b, T a, T c2, T x_min, T x_max) const {
    const T x0 = T(3) * a * mu0;
    const T x = LES ? quadratic_root(T(1), T(0.5) - x0, -(T(0.5) * x0 + T(3) * c2 * b)) : x0;
    return clamp_x(x, kYielded, x_min, x_max);
  }
};

// Bingham with the bi-viscous cap (mu_max = +inf for no cap). With e = b - 3 a tau_0, p = e/b:
//   yielded branch  G1 = t p - A - 3 c2 b/t,  A = 1/2 + 3 a mu_p; no root when e <= 0 (unyielded);
//                   no LES: x1 = (3 a mu_p b + 3/2 a tau_0)/e;  LES: p x^2 + (p - A) x + (p/4 - A/2 - D) = 0;
//   capped branch   G2 = t - Ac - 3 c2 b/t,  Ac = 1/2 + 3 a mu_max:  x2 = 3 a mu_max, or the quadratic.
// Both branches increase in t and G = max(G1, G2) (the cap is a min on mu), so x = min(x1, x2).
template <class T>
struct Bingham {
  static constexpr bool uses_strain = true;
  T tau0, mu_p, mu_max;
  template <bool LES>
  inline Solved<T> solve(T b, T a, T c2, T x_min, T x_max) const {
    const T inf = std::numeric_limits<T>::infinity();
    const T e = b - T(3) * a * tau0;
    const T xp = T(3) * a * mu_p, xc = T(3) * a * mu_max, D = T(3) * c2 * b;
    T x1 = inf, x2;
    if (LES) {
      if (e > T(0)) {
        const T p = e / b, A = T(0.5) + xp;
        x1 = quadratic_root(p, p - A, T(0.25) * p - T(0.5) * A - D);
      }
      x2 = quadratic_root(T(1), T(0.5) - xc, -(T(0.5) * xc + D));
    } else {
      if (e > T(0)) x1 = (xp * b + T(1.5) * a * tau0) / e;
      x2 = xc;
    }
    const bool capped = !(x1 < x2);
    return clamp_x(capped ? x2 : x1, capped ? std::uint8_t(kCapped) : std::uint8_t(kYielded), x_min, x_max);
  }
};

// Bracketed (safeguarded) Newton on G(x) = x - 3 nu(b/(x + 1/2)) over [x_min, x_max] (rtsafe,
// Press et al., Numerical Recipes 3rd ed., sec. 9.4): a Newton step that leaves the current
// sign-change bracket, or a non-positive slope, is replaced by bisection; stops at |dx| <= 4 eps x.
// `law.mu(gd, dmu)` returns the uncapped apparent viscosity and d mu / d gd.
template <bool LES, class Law, class T>
inline Solved<T> solve_bracketed(const Law& law, T b, T a, T c2, T x_min, T x_max) {
  constexpr T gd_floor = T(1e-20);
  std::uint8_t st = kYielded;
  // G and dG/dx at x; dgd/dx = -gd/t.
  auto G = [&](T x, T& dG) {
    const T t = x + T(0.5);
    T gd = b / t;
    const bool floored = !(gd > gd_floor);
    if (floored) gd = gd_floor;
    T dmu;
    T mu = law.mu(gd, dmu);
    st = law.unyielded(gd, mu) ? std::uint8_t(kCapped) : std::uint8_t(kYielded);
    if (!(mu < law.mu_max)) { mu = law.mu_max; dmu = T(0); st = kCapped; }
    T nu = a * mu, dnu = a * dmu;
    if (LES) { nu += c2 * gd; dnu += c2; }
    dG = floored ? T(1) : T(1) + T(3) * dnu * gd / t;
    return x - T(3) * nu;
  };
  T dhi, dlo;
  const T ghi = G(x_max, dhi);
  if (!(ghi > T(0))) return {x_max, std::uint8_t(st | kClampedHigh)};
  const std::uint8_t st_hi = st;
  const T glo = G(x_min, dlo);
  if (!(glo < T(0))) return {x_min, std::uint8_t(st | kClampedLow)};
  T lo = x_min, hi = x_max;
  // Start from the end where Newton converges monotonically: the high end for a convex G
  // (shear thinning, yield stress), the low end for a concave one (shear thickening).
  T x, g, dg;
  if (law.start_high()) { x = hi; g = ghi; dg = dhi; st = st_hi; }
  else { x = lo; g = glo; dg = dlo; }
  constexpr T tol = T(4) * std::numeric_limits<T>::epsilon();
  for (int it = 0; it < 200; ++it) {
    T xn = x - g / dg;
    if (!(dg > T(0)) || !(xn > lo && xn < hi)) xn = T(0.5) * (lo + hi);
    const T step = xn - x;
    x = xn;
    g = G(x, dg);
    if (g == T(0) || std::fabs(step) <= tol * x) break;
    if (g < T(0)) lo = x; else hi = x;
    if (hi - lo <= tol * x) break;
  }
  return {x, st};
}

template <class T>
struct PowerLaw {
  static constexpr bool uses_strain = true;
  T K, n, mu_max;
  inline T mu(T gd, T& dmu) const {
    const T m = K * std::pow(gd, n - T(1));
    dmu = (n - T(1)) * m / gd;
    return m;
  }
  inline bool unyielded(T, T) const { return false; }
  inline bool start_high() const { return n <= T(1); }
  template <bool LES>
  inline Solved<T> solve(T b, T a, T c2, T x_min, T x_max) const {
    return solve_bracketed<LES>(*this, b, a, c2, x_min, x_max);
  }
};

template <class T>
struct HerschelBulkley {
  static constexpr bool uses_strain = true;
  T tau0, K, n, mu_max;
  inline T mu(T gd, T& dmu) const {
    const T pl = K * std::pow(gd, n - T(1));
    const T y = tau0 / gd;
    dmu = -y / gd + (n - T(1)) * pl / gd;
    return y + pl;
  }
  inline bool unyielded(T, T) const { return false; }  // only through the cap
  inline bool start_high() const { return true; }
  template <bool LES>
  inline Solved<T> solve(T b, T a, T c2, T x_min, T x_max) const {
    return solve_bracketed<LES>(*this, b, a, c2, x_min, x_max);
  }
};

template <class T>
struct HerschelBulkleyPapanastasiou {
  static constexpr bool uses_strain = true;
  T tau0, K, n, m, mu_max;  // m: regularisation time (lattice steps)
  inline T mu(T gd, T& dmu) const {
    const T x = m * gd;
    const T one_minus_e = -std::expm1(-x);  // 1 - exp(-m gd), accurate for small x
    const T pl = K * std::pow(gd, n - T(1));
    const T y = tau0 * one_minus_e / gd;
    // d/dgd [tau0 (1 - e^{-m gd})/gd] = tau0 [m gd e^{-m gd} - (1 - e^{-m gd})] / gd^2
    dmu = tau0 * (x * std::exp(-x) - one_minus_e) / (gd * gd) + (n - T(1)) * pl / gd;
    return y + pl;
  }
  // The regularised stress mu gd stays below the yield stress: the cell is (nominally) unyielded.
  inline bool unyielded(T gd, T mu) const { return mu * gd < tau0; }
  inline bool start_high() const { return n <= T(1); }
  template <bool LES>
  inline Solved<T> solve(T b, T a, T c2, T x_min, T x_max) const {
    return solve_bracketed<LES>(*this, b, a, c2, x_min, x_max);
  }
};

}  // namespace lbm::rheology
