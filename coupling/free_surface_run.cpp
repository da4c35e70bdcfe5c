#include "coupling/free_surface_run.hpp"

#include "coupling/free_surface_run_impl.hpp"
#include "lbm/rheology/select_newtonian.hpp"
#include "lbm/rheology/select_law.hpp"
#include "lbm/rheology/smagorinsky.hpp"

#include <string>
#include <type_traits>

namespace coupling {

namespace {

namespace rh = lbm::rheology;

// The lattice rheology of the run: the scene's, with per-cell fields when the fines need them;
// with fines that set a yield stress (fines.rheology = "viscosity_and_yield") a Newtonian base
// fluid becomes a Bingham fluid of plastic viscosity mu_0 and no yield stress of its own, capped
// at fines.viscosity_cap (the fines then give each cell its yield stress).
lbm::RheologyParams run_rheology(const FreeSurfaceRunSpec& spec, bool fines, bool fines_yield) {
  lbm::RheologyParams p = spec.rheology;
  p.per_cell_fields = fines;
  if (fines_yield && rh::law_kind(p) == rh::LawKind::power_law)
    throw scene::SceneError(spec.scene->file + ": fines.rheology = \"viscosity_and_yield\" gives the fluid a yield stress, but "
                            "effects.rheology = \"power_law\" has none; use herschel_bulkley (a power law with a yield stress) "
                            "or fines.rheology = \"viscosity\"");
  if (fines_yield && rh::law_kind(p) == rh::LawKind::newtonian) {
    p.model = lbm::RheologyModel::bingham;
    p.plastic_viscosity = (spec.params.tau - 0.5) / 3.0;
    p.yield_stress = 0.0;
    p.regularisation = lbm::Regularisation::cap;
    const double rho = spec.units->rho_ref(), cap_si = spec.coupling.fines.viscosity_cap;
    p.viscosity_cap = spec.units->viscosity_to_lattice(cap_si / rho);
    if (!(0.5 + 3.0 * p.viscosity_cap <= p.tau_max) || !(p.viscosity_cap > p.plastic_viscosity))
      throw scene::SceneError(spec.scene->file + ": fines.viscosity_cap = " + std::to_string(cap_si) +
                              " Pa s must lie above the fluid's viscosity and give tau <= rheology.tau_max = " +
                              std::to_string(p.tau_max) + " (here tau = " + std::to_string(0.5 + 3.0 * p.viscosity_cap) +
                              "); accepted: up to " + std::to_string(spec.units->viscosity_to_si((p.tau_max - 0.5) / 3.0) * rho) + " Pa s");
  }
  p.validate();
  return p;
}

// Newtonian: constant tau, Smagorinsky, or per-cell fields (lbm/rheology/select_newtonian.hpp), in
// their register forms; the Smagorinsky forms record a state byte per cell (clamp counts for the
// tau-clamp watchdog). Tau bounds from the scene.
template <class T>
void build_newtonian(lbm::Geometry geo, const FreeSurfaceRunSpec& spec, const lbm::RheologyParams& p,
                     std::unique_ptr<Simulation::FluidRun>& out) {
  const auto& fp = spec.params;
  const double rho = spec.scene->fluid.density;
  const bool les_or_cells = p.smagorinsky || p.per_cell_fields;  // the constant rate clamps nothing
  const RunFields fields{p.per_cell_fields, false, les_or_cells};
  rh::select_newtonian<T, rh::CellFlags>(p, fp.tau, [&](const auto& make) {
    using R = decltype(make(rh::CellFieldPointers<T>{}));
    finish_free_surface_run(std::make_unique<FreeSurfaceRunT<T, R>>(std::move(geo), fp, fields, make, rho, spec.walls),
                            spec, out);
  });
}

template <class T>
void build(lbm::Geometry geo, const FreeSurfaceRunSpec& spec, std::unique_ptr<Simulation::FluidRun>& out) {
  const bool fines = spec.dem && spec.coupling.fines.mode != fines::Mode::off;
  const bool fines_yield = fines && spec.coupling.fines.rheology == fines::FinesRheology::viscosity_and_yield;
  const lbm::RheologyParams p = run_rheology(spec, fines, fines_yield);
  auto describe = [&] {
    std::string d = p.describe();
    if (fines && rh::has_yield(rh::law_kind(p))) d += fines_yield ? ", yield stress per cell (fines: base + O'Brien-Julien)" : ", yield stress per cell (fines: M x base)";
    return d;
  };
  if constexpr (std::is_same_v<T, float>) {
    if (rh::law_kind(p) != rh::LawKind::newtonian)
      throw scene::SceneError(spec.scene->file + ": collision.precision = \"float\" with the free surface takes only a Newtonian "
                              "fluid; here the relaxation is " + p.describe() +
                              " (a law's per-cell solve runs on double populations: set collision.precision = \"double\")");
    build_newtonian<T>(std::move(geo), spec, p, out);
    out->relaxation = describe();
    return;
  }
  switch (rh::law_kind(p)) {
    case rh::LawKind::newtonian: build_newtonian<T>(std::move(geo), spec, p, out); break;
    case rh::LawKind::bingham: build_law_run<T, rh::Bingham<T>>(std::move(geo), spec, p, out); break;
    case rh::LawKind::power_law: build_law_run<T, rh::PowerLaw<T>>(std::move(geo), spec, p, out); break;
    case rh::LawKind::herschel_bulkley: build_law_run<T, rh::HerschelBulkley<T>>(std::move(geo), spec, p, out); break;
    case rh::LawKind::hb_papanastasiou:
      build_law_run<T, rh::HerschelBulkleyPapanastasiou<T>>(std::move(geo), spec, p, out);
      break;
  }
  out->relaxation = describe();
}

}  // namespace

std::unique_ptr<Simulation::FluidRun> make_free_surface_run(lbm::Geometry geometry, const FreeSurfaceRunSpec& spec) {
  std::unique_ptr<Simulation::FluidRun> out;
  if (spec.scene->collision.precision == "float") build<float>(std::move(geometry), spec, out);
  else build<double>(std::move(geometry), spec, out);
  return out;
}

}  // namespace coupling
