#include "lbm/units.hpp"

#include <cmath>
#include <sstream>

namespace lbm {

UnitConverter::UnitConverter(double dx, double dt, double rho_ref) : dx_(dx), dt_(dt), rho_(rho_ref) {
  if (!(dx > 0) || !std::isfinite(dx)) throw UnitsError("units: dx must be a positive number of metres, got " + std::to_string(dx));
  if (!(dt > 0) || !std::isfinite(dt)) throw UnitsError("units: dt must be a positive number of seconds, got " + std::to_string(dt));
  if (!(rho_ref > 0) || !std::isfinite(rho_ref))
    throw UnitsError("units: reference density must be positive (kg/m^3), got " + std::to_string(rho_ref));
}

UnitConverter UnitConverter::from_lattice_velocity(double dx, double u_max, double u_lb_max, double rho_ref) {
  if (!(u_max > 0)) throw UnitsError("units: the expected maximum velocity must be positive (m/s), got " + std::to_string(u_max));
  if (!(u_lb_max > 0)) throw UnitsError("units: the target lattice velocity must be positive, got " + std::to_string(u_lb_max));
  return UnitConverter(dx, u_lb_max * dx / u_max, rho_ref);
}

double UnitConverter::mach(double u) const { return velocity_to_lattice(u) * std::sqrt(3.0); }

std::string StabilityReport::summary() const {
  std::ostringstream o;
  o << "tau = " << tau << ", tau - 1/2 = " << (tau - 0.5) << ", u_lb,max = " << u_lb_max << ", Ma = " << mach;
  if (dem_steps_per_fluid_step > 0) o << ", DEM steps per fluid step = " << dem_steps_per_fluid_step;
  return o.str();
}

StabilityReport check_stability(const UnitConverter& uc, double nu, double u_max, CollisionModel model,
                                bool smagorinsky, double dt_dem, const StabilityLimits& lim) {
  StabilityReport r;
  r.tau = uc.tau_for_viscosity(nu);
  r.u_lb_max = uc.velocity_to_lattice(u_max);
  r.mach = uc.mach(u_max);
  if (dt_dem > 0) r.dem_steps_per_fluid_step = uc.dt() / dt_dem;
  const char* name = model == CollisionModel::bgk ? "BGK" : "TRT";
  std::ostringstream e;
  if (!(nu > 0) || !std::isfinite(nu)) {
    e << "kinematic viscosity must be positive, got " << nu << " m^2/s";
  } else if (r.u_lb_max > lim.max_lattice_velocity) {
    e << "lattice velocity " << r.u_lb_max << " (Ma " << r.mach << ") at u_max = " << u_max
      << " m/s exceeds the limit " << lim.max_lattice_velocity << " of the weakly compressible LBM; "
      << "reduce dt to below " << lim.max_lattice_velocity * uc.dx() / u_max << " s (or set a smaller target lattice velocity)";
  } else if (r.tau > lim.max_tau) {
    e << "tau = " << r.tau << " exceeds " << lim.max_tau << " (fluid too viscous for this dt/dx^2); reduce dt to below "
      << (lim.max_tau - 0.5) / 3.0 * uc.dx() * uc.dx() / nu << " s";
  } else if (!smagorinsky && r.tau - 0.5 < StabilityLimits::min_tau_minus_half(model)) {
    e << "tau - 1/2 = " << (r.tau - 0.5) << " is below " << StabilityLimits::min_tau_minus_half(model) << ", the limit of "
      << name << " without a turbulence model (under-resolved shear would blow up); set effects.turbulence = \"smagorinsky\""
      << (model == CollisionModel::bgk ? " with collision.model = \"trt\"" : "")
      << ", or raise tau by a larger dt or a coarser dx";
  }
  if (!e.str().empty()) throw UnitsError("unstable scene: " + e.str() + " [" + r.summary() + "]");
  return r;
}

}  // namespace lbm
