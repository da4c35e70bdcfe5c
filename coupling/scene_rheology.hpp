#pragma once
// Scene keys of the rheology and turbulence effects (DESIGN 5.5, 8; docs/scene_rheology.md), read
// through the validated reader (coupling/scene_reader.hpp) in SI and converted to lattice units
// by lbm::UnitConverter only (never by hand).
//
//   effects.rheology   = "newtonian" | "bingham" | "power_law" | "herschel_bulkley"   (lead's loader)
//   effects.turbulence = "none" | "smagorinsky"                                        (lead's loader)
//   [rheology]    yield_stress [Pa], plastic_viscosity [Pa s], consistency [Pa s^n], flow_index [-],
//                 regularisation = "cap" | "papanastasiou" | "none", viscosity_cap [Pa s],
//                 papanastasiou_m [s], tau_min [-], tau_max [-]
//   [turbulence]  constant [-]  (Smagorinsky C_s, filter width dx)
#include <optional>
#include <string>

#include "coupling/scene_reader.hpp"
#include "lbm/rheology/rheology_params.hpp"
#include "lbm/units.hpp"

namespace scene {

// The rheology of a scene in SI units, as read and validated.
struct RheologySI {
  lbm::RheologyModel model = lbm::RheologyModel::newtonian;
  double yield_stress = 0.0;       // Pa
  double plastic_viscosity = 0.0;  // Pa s
  double consistency = 0.0;        // Pa s^n
  double flow_index = 1.0;         // -
  lbm::Regularisation regularisation = lbm::Regularisation::cap;
  double viscosity_cap = 0.0;      // Pa s (0 until defaulted)
  double papanastasiou_m = 0.0;    // s
  double tau_min = 0.5 + 1e-6, tau_max = 1e3;
  bool smagorinsky = false;
  double smagorinsky_constant = 0.17;
};

// `model` and `turbulence` are the effects.rheology / effects.turbulence choices (already
// validated by the loader; re-checked here). `rheology` is the optional [rheology] table, required
// for every model but newtonian; `turb` the optional [turbulence] table. Calls finish() on both.
RheologySI read_rheology(const std::optional<Table>& rheology, const std::optional<Table>& turb, const std::string& model,
                         const std::string& turbulence);

// Lattice parameters through the converter (stress: pressure_to_lattice; viscosity:
// viscosity_to_lattice(mu/rho_ref); K: the stress at the lattice shear rate 1/dt; m: time_to_steps).
// Throws SceneError (naming the key) when the lattice values leave the range the solver accepts,
// e.g. a viscosity cap whose tau exceeds rheology.tau_max.
lbm::RheologyParams to_lattice(const RheologySI& si, const lbm::UnitConverter& uc, const std::string& file = "");

// read_rheology + to_lattice.
lbm::RheologyParams parse_rheology(const std::optional<Table>& rheology, const std::optional<Table>& turb,
                                   const std::string& model, const std::string& turbulence, const lbm::UnitConverter& uc);

}  // namespace scene
