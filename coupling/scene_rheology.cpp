#include "coupling/scene_rheology.hpp"

#include <cmath>
#include <sstream>

namespace scene {

namespace {

const char* model_name(lbm::RheologyModel m) {
  switch (m) {
    case lbm::RheologyModel::newtonian: return "newtonian";
    case lbm::RheologyModel::bingham: return "bingham";
    case lbm::RheologyModel::power_law: return "power_law";
    case lbm::RheologyModel::herschel_bulkley: return "herschel_bulkley";
  }
  return "?";
}

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

}  // namespace

RheologySI read_rheology(const std::optional<Table>& rheology, const std::optional<Table>& turb, const std::string& model,
                         const std::string& turbulence) {
  RheologySI r;
  if (model == "newtonian") r.model = lbm::RheologyModel::newtonian;
  else if (model == "bingham") r.model = lbm::RheologyModel::bingham;
  else if (model == "power_law") r.model = lbm::RheologyModel::power_law;
  else if (model == "herschel_bulkley") r.model = lbm::RheologyModel::herschel_bulkley;
  else throw SceneError("effects.rheology = \"" + model + "\" is not one of newtonian, bingham, power_law, herschel_bulkley");
  if (turbulence != "none" && turbulence != "smagorinsky")
    throw SceneError("effects.turbulence = \"" + turbulence + "\" is not one of none, smagorinsky");
  r.smagorinsky = turbulence == "smagorinsky";

  const bool yield = r.model == lbm::RheologyModel::bingham || r.model == lbm::RheologyModel::herschel_bulkley;
  const bool has_K = r.model == lbm::RheologyModel::power_law || r.model == lbm::RheologyModel::herschel_bulkley;
  if (r.model != lbm::RheologyModel::newtonian && !rheology)
    throw SceneError(std::string("effects.rheology = \"") + model_name(r.model) +
                     "\" needs a [rheology] table with its parameters (docs/scene_rheology.md)");
  if (rheology) {
    const Table& t = *rheology;
    const std::string m = model_name(r.model);
    auto not_for = [&](const char* key, const char* use) {
      if (t.has(key)) t.fail(key, std::string("is not a parameter of rheology = \"") + m + "\"" + use);
    };
    if (r.model == lbm::RheologyModel::newtonian) {
      // A Newtonian fluid takes its viscosity from [fluid]; only the clamp may be set here.
      for (const char* k : {"yield_stress", "plastic_viscosity", "consistency", "flow_index", "regularisation", "viscosity_cap",
                            "papanastasiou_m"})
        not_for(k, " (its viscosity is [fluid] viscosity)");
    }
    if (yield) {
      r.yield_stress = t.number("yield_stress", {.min = 0.0, .max = 1e9}, "Pa");
    } else {
      not_for("yield_stress", " (use bingham or herschel_bulkley)");
    }
    if (r.model == lbm::RheologyModel::bingham) {
      r.plastic_viscosity = t.number("plastic_viscosity", {.min = 0.0, .max = 1e9, .min_inclusive = false}, "Pa s");
      not_for("consistency", " (use herschel_bulkley, or plastic_viscosity)");
      not_for("flow_index", " (use herschel_bulkley)");
    } else {
      not_for("plastic_viscosity", r.model == lbm::RheologyModel::herschel_bulkley ? " (use consistency with flow_index = 1)" : "");
    }
    if (has_K) {
      r.flow_index = t.number("flow_index", {.min = 0.0, .max = 10.0, .min_inclusive = false});
      r.consistency = t.number("consistency", {.min = 0.0, .max = 1e9, .min_inclusive = false}, "Pa s^n");
    }
    if (r.model != lbm::RheologyModel::newtonian) {
      const std::string reg = t.choice_or("regularisation", "cap", {"cap", "papanastasiou", "none"});
      r.regularisation = reg == "cap" ? lbm::Regularisation::cap
                         : reg == "papanastasiou" ? lbm::Regularisation::papanastasiou
                                                  : lbm::Regularisation::none;
      if (r.regularisation == lbm::Regularisation::papanastasiou && !yield)
        t.fail("regularisation", "\"papanastasiou\" regularises a yield stress; rheology = \"" + m +
                                     "\" has none (use \"cap\")");
      // Reference viscosity the cap is compared with: mu_p, or K at 1/s.
      const double mu_ref = r.model == lbm::RheologyModel::bingham ? r.plastic_viscosity : r.consistency;
      if (r.regularisation == lbm::Regularisation::cap) {
        r.viscosity_cap = t.number_or("viscosity_cap", 100.0 * mu_ref, {.min = 0.0, .max = 1e12, .min_inclusive = false}, "Pa s");
        if (r.model == lbm::RheologyModel::bingham && !(r.viscosity_cap > r.plastic_viscosity))
          t.fail("viscosity_cap", "= " + num(r.viscosity_cap) + " Pa s is not above plastic_viscosity = " +
                                      num(r.plastic_viscosity) + " Pa s; the cap bounds the apparent viscosity from above");
      } else {
        not_for("viscosity_cap", " with this regularisation (set regularisation = \"cap\")");
      }
      if (r.regularisation == lbm::Regularisation::papanastasiou)
        r.papanastasiou_m = t.number("papanastasiou_m", {.min = 0.0, .max = 1e6, .min_inclusive = false}, "s");
      else
        not_for("papanastasiou_m", " unless regularisation = \"papanastasiou\"");
    }
    r.tau_min = t.number_or("tau_min", r.tau_min, {.min = 0.5, .max = 2.0, .min_inclusive = false});
    r.tau_max = t.number_or("tau_max", r.tau_max, {.min = 0.5, .max = 1e6, .min_inclusive = false});
    if (!(r.tau_max > r.tau_min))
      t.fail("tau_max", "= " + num(r.tau_max) + " must exceed tau_min = " + num(r.tau_min));
    t.finish();
  }
  if (turb) {
    if (!r.smagorinsky && turb->has("constant"))
      turb->fail("constant", "is set but effects.turbulence = \"none\" (set it to \"smagorinsky\" or remove the key)");
    r.smagorinsky_constant = turb->number_or("constant", r.smagorinsky_constant, {.min = 0.0, .max = 0.5, .min_inclusive = false});
    turb->finish();
  }
  return r;
}

lbm::RheologyParams to_lattice(const RheologySI& si, const lbm::UnitConverter& uc, const std::string& file) {
  lbm::RheologyParams p;
  const double rho = uc.rho_ref();
  p.model = si.model;
  p.smagorinsky = si.smagorinsky;
  p.smagorinsky_constant = si.smagorinsky_constant;
  p.yield_stress = uc.pressure_to_lattice(si.yield_stress);
  p.plastic_viscosity = uc.viscosity_to_lattice(si.plastic_viscosity / rho);
  p.flow_index = si.flow_index;
  // K gd^n is a stress: K_lb is the lattice stress at the lattice shear rate 1, i.e. gd = 1/dt.
  p.consistency = uc.pressure_to_lattice(si.consistency * std::pow(1.0 / uc.steps_to_time(1.0), si.flow_index));
  p.regularisation = si.regularisation;
  p.viscosity_cap = si.regularisation == lbm::Regularisation::cap ? uc.viscosity_to_lattice(si.viscosity_cap / rho)
                                                                  : std::numeric_limits<double>::infinity();
  p.papanastasiou_m = uc.time_to_steps(si.papanastasiou_m);
  p.tau_min = si.tau_min;
  p.tau_max = si.tau_max;
  const std::string where = file.empty() ? "" : file + ": ";
  if (si.model != lbm::RheologyModel::newtonian && si.regularisation == lbm::Regularisation::cap) {
    const double tau_cap = 0.5 + 3.0 * p.viscosity_cap;
    if (tau_cap > p.tau_max)
      throw SceneError(where + "rheology.viscosity_cap = " + num(si.viscosity_cap) + " Pa s gives tau = " + num(tau_cap) +
                       " above rheology.tau_max = " + num(p.tau_max) + "; lower the cap below " +
                       num(uc.viscosity_to_si((p.tau_max - 0.5) / 3.0) * rho) + " Pa s, raise tau_max, or reduce dt");
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw SceneError(where + e.what());
  }
  return p;
}

lbm::RheologyParams parse_rheology(const std::optional<Table>& rheology, const std::optional<Table>& turb,
                                   const std::string& model, const std::string& turbulence, const lbm::UnitConverter& uc) {
  const std::string file = rheology ? rheology->file() : (turb ? turb->file() : "");
  return to_lattice(read_rheology(rheology, turb, model, turbulence), uc, file);
}

}  // namespace scene
