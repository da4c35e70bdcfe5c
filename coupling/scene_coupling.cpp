#include "coupling/scene_coupling.hpp"

#include "coupling/coupled_step.hpp"

namespace scene {

CouplingSI read_coupling(const std::optional<Table>& coupling, const std::optional<Table>& fines,
                         const std::string& fines_mode, bool free_surface) {
  CouplingSI s;
  s.displacement = free_surface;
  if (coupling) {
    s.subcells = int(coupling->integer_or("subcells", 5, 1, 16));
    s.coverage_snap = coupling->number_or("coverage_snap", 0.0, {.min = 0.0, .max = 0.5}, "cells");
    if (s.coverage_snap > 0.0) s.keep_geometry = coupling->boolean_or("keep_geometry", true);
    else if (coupling->has("keep_geometry"))
      coupling->fail("keep_geometry", "is a key of coupling.coverage_snap > 0 only (here 0: every build is the full one)");
    s.drag = coupling->choice_or("drag", "resolved", {"resolved", "di_felice"});
    if (s.drag == "di_felice") {
      s.resolved_diameter = coupling->number_or("resolved_diameter", 8.0, {.min = 0.0, .min_inclusive = false}, "cells");
    } else if (coupling->has("resolved_diameter")) {
      coupling->fail("resolved_diameter", "is a key of coupling.drag = \"di_felice\" only (here \"resolved\")");
    }
    s.dem_substeps = int(coupling->integer_or("dem_substeps", 0, 0, 100000));
    s.dem_dt_max = coupling->number_or("dem_dt_max", 0.0, {.min = 0.0, .min_inclusive = false}, "s");
    if (coupling->has("displacement") && !free_surface)
      coupling->fail("displacement", "is a key of the free surface only (effects.free_surface = false): without a "
                                     "surface the particles cannot displace the liquid");
    if (free_surface) s.displacement = coupling->boolean_or("displacement", true);
    coupling->finish();
  }
  if (fines_mode != "off" && fines_mode != "seed" && fines_mode != "transport")
    throw SceneError("effects.fines: value \"" + fines_mode + "\" is not one of off, seed, transport");
  s.fines = fines_mode;
  if (fines) {
    if (fines_mode == "off") fines->fail("density", "the [fines] table is given but effects.fines = \"off\"; remove it or choose seed/transport");
    s.fines_density = fines->number_or("density", 0.0, {.min = 0.0, .min_inclusive = false}, "kg/m^3");
    if (fines_mode == "seed") s.seed_block = int(fines->integer_or("seed_block", 4, 1, 64));
    else if (fines->has("seed_block")) fines->fail("seed_block", "is a key of fines = \"seed\" only (here \"" + fines_mode + "\")");
    if (fines_mode == "transport") s.transport_interval = int(fines->integer_or("transport_interval", 1, 1, 16));
    else if (fines->has("transport_interval"))
      fines->fail("transport_interval", "is a key of fines = \"transport\" only (here \"" + fines_mode + "\")");
    s.fines_rheology = fines->choice_or("rheology", "viscosity", {"viscosity", "viscosity_and_yield"});
    if (s.fines_rheology == "viscosity_and_yield") {
      s.yield_correlation = fines->string_or("yield_correlation", s.yield_correlation);
      s.yield_sample = fines->string_or("sample", s.yield_sample);
      s.viscosity_cap = fines->number_or("viscosity_cap", 0.0, {.min = 0.0, .min_inclusive = false}, "Pa s");
    } else {
      for (const char* k : {"yield_correlation", "sample", "viscosity_cap"})
        if (fines->has(k)) fines->fail(k, "is a key of fines.rheology = \"viscosity_and_yield\" only (here \"viscosity\")");
    }
    fines->finish();
  }
  return s;
}

coupling::CouplingParams coupling_params(const CouplingSI& s, double rho_fluid, double rho_breakable,
                                         double viscosity) {
  coupling::CouplingParams p;
  p.psm.subcells = s.subcells;
  p.psm.drag.model = s.drag == "di_felice" ? coupling::psm::DragModel::di_felice : coupling::psm::DragModel::resolved;
  p.psm.drag.resolved_diameter = s.resolved_diameter;
  p.psm.viscosity = viscosity;
  p.psm.snap = s.coverage_snap;
  p.psm.keep_geometry = s.keep_geometry;
  p.dem_substeps = s.dem_substeps;
  p.dem_dt_max = s.dem_dt_max;
  p.displacement = s.displacement;
  p.fines.mode = s.fines == "seed" ? coupling::fines::Mode::seed
                 : s.fines == "transport" ? coupling::fines::Mode::transport
                                          : coupling::fines::Mode::off;
  p.fines.rho_ff = rho_fluid;
  p.fines.rho_s = s.fines_density > 0.0 ? s.fines_density : rho_breakable;
  p.fines.seed_block = s.seed_block;
  p.fines.transport_interval = s.transport_interval;
  p.fines.rheology = s.fines_rheology == "viscosity_and_yield" ? coupling::fines::FinesRheology::viscosity_and_yield
                                                                : coupling::fines::FinesRheology::viscosity;
  p.fines.yield_alpha1 = s.yield_alpha1;
  p.fines.yield_beta1 = s.yield_beta1;
  p.fines.yield_v_max = s.yield_v_max;
  p.fines.viscosity_cap = s.viscosity_cap;
  return p;
}

}  // namespace scene
