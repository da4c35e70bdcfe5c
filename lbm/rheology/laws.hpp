#pragma once
// Constitutive laws and the scalar equation for tau they imply (DESIGN 5.5, seed Eq. 4).
//
// A cell delivers b = tau * gamma_dot (lbm/rheology/strain_rate.hpp), its scale a = M/rho_f and,
// with LES, the Smagorinsky c2 = C_s^2 (Delta = 1). The relaxation time must reproduce the
// viscosity of the law at the strain rate it produces itself:
//   G(tau) = tau - 1/2 - 3 [ a mu(b/tau) + c2 b/tau ] = 0,            tau in [tau_min, tau_max],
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

template <class T>
struct Solved {
  T tau;
  std::uint8_t state;
};

template <class T>
inline Solved<T> clamp_tau(T tau, std::uint8_t state, T tau_min, T tau_max) {
  if (!(tau <= tau_max)) return {tau_max, std::uint8_t(state | kClampedHigh)};  // also catches +inf
  if (tau < tau_min) return {tau_min, std::uint8_t(state | kClampedLow)};
  return {tau, state};
}

// Positive root of  p t^2 - A t - D = 0  (p > 0, A > 0, D >= 0), stable form.
template <class T>
inline T quadratic_root(T p, T A, T D) {
  return (A + std::sqrt(A * A + T(4) * p * D)) / (T(2) * p);
}

template <class T>
struct Newtonian {
  T mu0;
  // G = t - 1/2 - 3 a mu0 - 3 c2 b / t  =>  t^2 - (1/2 + 3 a mu0) t - 3 c2 b = 0.
  template <bool LES>
  inline Solved<T> solve(T b, T a, T c2, T tau_min, T tau_max) const {
    const T A = T(0.5) + T(3) * a * mu0;
    const T tau = LES ? quadratic_root(T(1), A, T(3) * c2 * b) : A;
    return clamp_tau(tau, kYielded, tau_min, tau_max);
  }
};

// Bingham with the bi-viscous cap (mu_max = +inf for no cap). With e = b - 3 a tau_0:
//   yielded branch  G1 = t (e/b) - A - 3 c2 b/t,  A = 1/2 + 3 a mu_p:  t1 = A b/e  (no LES), or the
//                   positive root of (e/b) t^2 - A t - 3 c2 b = 0;  no root when e <= 0 (unyielded);
//   capped branch   G2 = t - Ac - 3 c2 b/t,  Ac = 1/2 + 3 a mu_max:  t2 = Ac, or the quadratic root.
// Both branches increase in t and G = max(G1, G2) (the cap is a min on mu), so tau = min(t1, t2).
template <class T>
struct Bingham {
  T tau0, mu_p, mu_max;
  template <bool LES>
  inline Solved<T> solve(T b, T a, T c2, T tau_min, T tau_max) const {
    const T inf = std::numeric_limits<T>::infinity();
    const T e = b - T(3) * a * tau0;
    const T A = T(0.5) + T(3) * a * mu_p, Ac = T(0.5) + T(3) * a * mu_max;
    T t1 = inf, t2;
    if (LES) {
      if (e > T(0)) t1 = b * (A + std::sqrt(A * A + T(12) * c2 * e)) / (T(2) * e);
      t2 = quadratic_root(T(1), Ac, T(3) * c2 * b);
    } else {
      if (e > T(0)) t1 = A * b / e;
      t2 = Ac;
    }
    const bool capped = !(t1 < t2);
    return clamp_tau(capped ? t2 : t1, capped ? std::uint8_t(kCapped) : std::uint8_t(kYielded), tau_min, tau_max);
  }
};

// Bracketed (safeguarded) Newton on G(tau) over [tau_min, tau_max] (rtsafe, Press et al.,
// Numerical Recipes 3rd ed., sec. 9.4): a Newton step that leaves the current sign-change bracket,
// or a non-positive slope, is replaced by bisection; converges to |dt| <= 4 eps t.
// `law.mu(gd, dmu)` returns the uncapped apparent viscosity and d mu / d gd.
template <bool LES, class Law, class T>
inline Solved<T> solve_bracketed(const Law& law, T b, T a, T c2, T tau_min, T tau_max) {
  constexpr T gd_floor = T(1e-20);
  std::uint8_t st = kYielded;
  // G and dG/dt at t; dgd/dt = -gd/t.
  auto G = [&](T t, T& dG) {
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
    return t - T(0.5) - T(3) * nu;
  };
  T dhi, dlo;
  const T ghi = G(tau_max, dhi);
  if (!(ghi > T(0))) return {tau_max, std::uint8_t(st | kClampedHigh)};
  const std::uint8_t st_hi = st;
  const T glo = G(tau_min, dlo);
  if (!(glo < T(0))) return {tau_min, std::uint8_t(st | kClampedLow)};
  T lo = tau_min, hi = tau_max;
  // Start from the end where Newton converges monotonically: the high end for a convex G
  // (shear thinning, yield stress), the low end for a concave one (shear thickening).
  T t, g, dg;
  if (law.start_high()) { t = hi; g = ghi; dg = dhi; st = st_hi; }
  else { t = lo; g = glo; dg = dlo; }
  constexpr T tol = T(4) * std::numeric_limits<T>::epsilon();
  for (int it = 0; it < 200; ++it) {
    T tn = t - g / dg;
    if (!(dg > T(0)) || !(tn > lo && tn < hi)) tn = T(0.5) * (lo + hi);
    const T step = tn - t;
    t = tn;
    g = G(t, dg);
    if (g == T(0) || std::fabs(step) <= tol * t) break;
    if (g < T(0)) lo = t; else hi = t;
    if (hi - lo <= tol * t) break;
  }
  return {t, st};
}

template <class T>
struct PowerLaw {
  T K, n, mu_max;
  inline T mu(T gd, T& dmu) const {
    const T m = K * std::pow(gd, n - T(1));
    dmu = (n - T(1)) * m / gd;
    return m;
  }
  inline bool unyielded(T, T) const { return false; }
  inline bool start_high() const { return n <= T(1); }
  template <bool LES>
  inline Solved<T> solve(T b, T a, T c2, T tau_min, T tau_max) const {
    return solve_bracketed<LES>(*this, b, a, c2, tau_min, tau_max);
  }
};

template <class T>
struct HerschelBulkley {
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
  inline Solved<T> solve(T b, T a, T c2, T tau_min, T tau_max) const {
    return solve_bracketed<LES>(*this, b, a, c2, tau_min, tau_max);
  }
};

template <class T>
struct HerschelBulkleyPapanastasiou {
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
  inline Solved<T> solve(T b, T a, T c2, T tau_min, T tau_max) const {
    return solve_bracketed<LES>(*this, b, a, c2, tau_min, tau_max);
  }
};

}  // namespace lbm::rheology
