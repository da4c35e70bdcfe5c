#pragma once
// The one place where SI and lattice units meet (DESIGN section 4). Built from dx [m], dt [s]
// and a reference density rho_ref [kg/m^3]:
//   u_lb = u dt/dx,  nu_lb = nu dt/dx^2,  g_lb = g dt^2/dx,  F_lb = F dt^2/(rho_ref dx^4),
//   p_lb = p dt^2/(rho_ref dx^2),  tau = 3 nu_lb + 1/2,  Ma = u_lb / c_s  (c_s^2 = 1/3).
#include <array>
#include <stdexcept>
#include <string>

#include "lbm/collision.hpp"

namespace lbm {

class UnitsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class UnitConverter {
 public:
  UnitConverter(double dx, double dt, double rho_ref);
  // dt chosen so that the largest expected velocity u_max [m/s] maps to u_lb_max.
  static UnitConverter from_lattice_velocity(double dx, double u_max, double u_lb_max, double rho_ref);

  double dx() const { return dx_; }
  double dt() const { return dt_; }
  double rho_ref() const { return rho_; }

  double length_to_lattice(double l) const { return l / dx_; }
  double length_to_si(double l) const { return l * dx_; }
  double time_to_steps(double t) const { return t / dt_; }
  double steps_to_time(double n) const { return n * dt_; }
  double velocity_to_lattice(double u) const { return u * dt_ / dx_; }
  double velocity_to_si(double u) const { return u * dx_ / dt_; }
  double viscosity_to_lattice(double nu) const { return nu * dt_ / (dx_ * dx_); }
  double viscosity_to_si(double nu) const { return nu * dx_ * dx_ / dt_; }
  double acceleration_to_lattice(double a) const { return a * dt_ * dt_ / dx_; }
  double acceleration_to_si(double a) const { return a * dx_ / (dt_ * dt_); }
  double force_to_lattice(double f) const { return f * dt_ * dt_ / (rho_ * dx_ * dx_ * dx_ * dx_); }
  double force_to_si(double f) const { return f * rho_ * dx_ * dx_ * dx_ * dx_ / (dt_ * dt_); }
  double pressure_to_lattice(double p) const { return p * dt_ * dt_ / (rho_ * dx_ * dx_); }
  double pressure_to_si(double p) const { return p * rho_ * dx_ * dx_ / (dt_ * dt_); }
  double density_to_lattice(double r) const { return r / rho_; }
  double density_to_si(double r) const { return r * rho_; }
  std::array<double, 3> acceleration_to_lattice(const std::array<double, 3>& a) const {
    return {acceleration_to_lattice(a[0]), acceleration_to_lattice(a[1]), acceleration_to_lattice(a[2])};
  }

  double tau_for_viscosity(double nu) const { return 3.0 * viscosity_to_lattice(nu) + 0.5; }
  double mach(double u) const;

 private:
  double dx_, dt_, rho_;
};

// What the converter reports for a scene, and whether the collision model can run it.
struct StabilityReport {
  double tau = 0, mach = 0, u_lb_max = 0, dem_steps_per_fluid_step = 0;
  std::string summary() const;
};

struct StabilityLimits {
  double max_lattice_velocity = 0.3;  // Ma ~ 0.52: beyond it the weakly compressible model fails
  double max_tau = 20.0;              // beyond it the solution loses accuracy and walls slip
  // tau - 1/2 below this needs the Smagorinsky model (under-resolved shear goes unstable)
  static double min_tau_minus_half(CollisionModel m) { return m == CollisionModel::bgk ? 0.01 : 0.001; }
};

// Throws UnitsError naming the figure, the limit and what to change when the scene is unstable.
StabilityReport check_stability(const UnitConverter& uc, double nu, double u_max, CollisionModel model,
                                bool smagorinsky, double dt_dem = 0.0, const StabilityLimits& lim = {});

}  // namespace lbm
