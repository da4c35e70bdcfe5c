#pragma once
// Contact laws as stateless functions of plain numbers (DESIGN section 2 and 6), one slot each:
// normal (Hertz + restitution damping), tangential (spring with history + Coulomb limit),
// rolling resistance (EPSD2 or constant directional torque). The CPU kernels, the tests and a
// future GPU port call exactly these.
//
// Conventions (as LIGGGHTS): n is the unit normal pointing from j to i (n = (x_i - x_j)/|x_i - x_j|,
// for a wall from the wall to the particle), dn > 0 the overlap, vn = (v_i - v_j).n (negative when
// approaching). Forces are those acting on i; j receives the opposite.
//
// Sources: LIGGGHTS-PUBLIC 3.8 normal_model_hertz.h, tangential_model_history.h,
// rolling_model_epsd2.h, rolling_model_cdt.h (DCS Computing / JKU Linz); damping after Tsuji,
// Tanaka & Ishida (1992) Powder Technol. 71:239; EPSD2 after Wensrich & Katterfeld (2012)
// Powder Technol. 217:409; CDT after Zhou et al. (1999) Physica A 269:536.
#include <cmath>

#include "dem/vec3.hpp"

namespace dem {

// Normal contact quantities of one contact.
struct NormalContact {
  double fn = 0.0;          // total normal force on i along n (elastic + damping; may be < 0 at the
                            // end of a damped rebound, as in LIGGGHTS without limitForce)
  double fn_elastic = 0.0;  // kn * dn
  double kn = 0.0;          // (4/3) Y* sqrt(R* dn)
  double kt = 0.0;          // S_t = 8 G* sqrt(R* dn)
  double gamma_t = 0.0;     // -2 sqrt(5/6) beta sqrt(S_t m*)
};

// Hertz normal force with restitution damping (LIGGGHTS hertz, Tsuji et al. 1992):
//   kn = (4/3) Y* sqrt(R* dn),  S_n = 2 Y* sqrt(R* dn),  gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*),
//   Fn = kn dn - gamma_n vn;    S_t = 8 G* sqrt(R* dn),  gamma_t = -2 sqrt(5/6) beta sqrt(S_t m*).
// gn_coef = -2 sqrt(5/6) beta sqrt(2 Y*), gt_coef = -2 sqrt(5/6) beta sqrt(8 G*) are the pair's
// precomputed prefactors (PairProperties), so gamma = coef * sqrt(m* sqrt(R* dn)).
// With this damping the coefficient of restitution equals e exactly (velocity independent)
// as long as the attractive tail of Fn is kept.
inline NormalContact hertz_normal(double y_eff, double g_eff, double gn_coef, double gt_coef, double r_eff,
                                  double m_eff, double dn, double vn) {
  const double s = std::sqrt(r_eff * dn);
  const double sq = std::sqrt(m_eff * s);
  NormalContact c;
  c.kn = (4.0 / 3.0) * y_eff * s;
  c.fn_elastic = c.kn * dn;
  c.fn = c.fn_elastic - gn_coef * sq * vn;
  c.kt = 8.0 * g_eff * s;
  c.gamma_t = gt_coef * sq;
  return c;
}

// Tangential spring with history and Coulomb limit (LIGGGHTS tangential_model_history):
//   shear += vtr dt, then projected onto the tangent plane (rotation of the contact);
//   Ft = -kt shear; if |Ft| > mu |Fn|: Ft scaled to mu |Fn| and shear = -Ft/kt (sliding, no damping);
//   else Ft -= gamma_t vtr (sticking, damped).
// `vtr` is the tangential relative velocity of the contact points. Updates `shear`, returns Ft on i.
inline Vec3 tangential_history(Vec3& shear, Vec3 vtr, Vec3 n, double dt, double kt, double gamma_t, double mu,
                               double fn) {
  shear += vtr * dt;
  shear -= dot(shear, n) * n;
  Vec3 ft = -kt * shear;
  const double ft_shear2 = norm2(ft);
  const double ft_friction = mu * std::fabs(fn);
  if (ft_shear2 > ft_friction * ft_friction) {
    const double ratio = ft_friction / std::sqrt(ft_shear2);
    ft *= ratio;
    shear = ft * (-1.0 / kt);
  } else {
    ft -= gamma_t * vtr;
  }
  return ft;
}

// Rolling resistance EPSD2 (LIGGGHTS rolling_model_epsd2, Wensrich & Katterfeld 2012): an elastic
// spring on the tangential part of the relative rotation, kr = kt R*^2, plastic limit mu_r R* |Fn|.
// w_rel = omega_i - omega_j (omega_i for a wall). Updates the stored spring torque `r_torque` and
// returns the torque on i (j receives the opposite).
// LIGGGHTS' EPSD2 has no dashpot (c_r = 0). The viscous part of the EPSD model is available as
// an option: M_d = -c_r w_t while the spring is below its limit, c_r = eta_r 2 sqrt(I_r kr),
// I_r = 1 / (1/(1.4 m_i r_i^2) + 1/(1.4 m_j r_j^2)) (Wensrich & Katterfeld 2012, eq. 9-10;
// LIGGGHTS rolling_model_epsd). The argument is eta_r 2 sqrt(I_r); pass 0 for LIGGGHTS' EPSD2.
inline Vec3 rolling_epsd2(Vec3& r_torque, Vec3 w_rel, Vec3 n, double dt, double kt, double r_eff, double mu_r,
                          double fn, double c_r_over_sqrt_kr = 0.0) {
  const Vec3 wt = w_rel - dot(w_rel, n) * n;
  const double kr = kt * r_eff * r_eff;
  r_torque += wt * (dt * kr);
  const double mag2 = norm2(r_torque);
  const double lim = std::fabs(fn) * r_eff * mu_r;
  if (mag2 > lim * lim) {
    r_torque *= lim / std::sqrt(mag2);
    return -r_torque;
  }
  return -r_torque - (c_r_over_sqrt_kr * std::sqrt(kr)) * wt;
}

// Rolling resistance CDT, constant directional torque (LIGGGHTS rolling_model_cdt, Zhou et al.
// 1999): M = -mu_r R* kn dn w_rel/|w_rel|, its torsional (normal) part removed.
inline Vec3 rolling_cdt(Vec3 w_rel, Vec3 n, double r_eff, double mu_r, double fn_elastic) {
  const double wmag2 = norm2(w_rel);
  if (!(wmag2 > 0.0)) return {};
  Vec3 m = w_rel * (mu_r * fn_elastic * r_eff / std::sqrt(wmag2));
  m -= dot(m, n) * n;
  return -m;
}

// Analytic references used by the time-step check and the tests.
// Hertz contact duration of a head-on elastic impact at relative speed v (Johnson 1985, eq. 11.24):
//   t_c = 2.868 (m*^2 / (R* Y*^2 v))^(1/5), with 2.868 = 2 * 1.4716 * (15/16)^(2/5).
// Peak force: F_max = (4/3) Y* sqrt(R*) delta_max^(3/2), delta_max = (15 m* v^2 / (16 Y* sqrt(R*)))^(2/5).
inline double hertz_contact_time(double m_eff, double r_eff, double y_eff, double v) {
  const double dmax = std::pow(15.0 * m_eff * v * v / (16.0 * y_eff * std::sqrt(r_eff)), 0.4);
  return 2.0 * 1.4716 * dmax / v;
}
inline double hertz_peak_force(double m_eff, double r_eff, double y_eff, double v) {
  const double dmax = std::pow(15.0 * m_eff * v * v / (16.0 * y_eff * std::sqrt(r_eff)), 0.4);
  return (4.0 / 3.0) * y_eff * std::sqrt(r_eff) * std::pow(dmax, 1.5);
}

}  // namespace dem
