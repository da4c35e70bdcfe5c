#pragma once
// The Newtonian relaxation of a scene, chosen once per run for any solver: FluidSolver
// (lbm/rheology/bind_rheology.cpp), the free surface of simulate and slope_impact
// (coupling/free_surface_run.cpp) and the dam break (lbm/free_surface/dam_break.cpp). The laws
// with a yield stress or a power law go through compose_relaxation.hpp instead.
//   constant       no LES, uniform cells:    ConstantOmega, w = 1/tau (register form);
//   Smagorinsky    LES, uniform cells:       SmagorinskyOmega, closed form of Hou et al. (1996);
//   per-cell       the fines' fields M, rho_f (with or without LES: C_s = 0 gives the per-cell
//                  Newtonian viscosity a mu_0, a = M / rho_f).
// Tau bounds are the scene's [tau_min, tau_max] (RheologyParams) in every form. Flags: NoFlags
// keeps the register form (no clamp counts); CellFlags records a state byte per cell (clamp
// counts, the tau-clamp watchdog) and runs cell by cell. sink(make) is called once; make(fields)
// returns the provider over the per-cell arrays (allocated by the owner after the type is known).
#include <stdexcept>
#include <type_traits>

#include "lbm/relaxation.hpp"
#include "lbm/rheology/compose_relaxation.hpp"
#include "lbm/rheology/rheology_params.hpp"
#include "lbm/rheology/smagorinsky.hpp"

namespace lbm::rheology {

// with_per_cell = false: for owners that never hold per-cell fields (the dam break); the per-cell
// form is then not instantiated.
template <class T, class Flags, bool with_per_cell = true, class Sink>
void select_newtonian(const RheologyParams& p, double tau, Sink&& sink) {
  const T mu0 = T((tau - 0.5) / 3.0);
  const T c2x3 = T(p.smagorinsky ? 3.0 * p.smagorinsky_constant * p.smagorinsky_constant : 0.0);
  const T tmin = T(p.tau_min), tmax = T(p.tau_max);
  auto flags = [](const CellFieldPointers<T>& f) {
    if constexpr (std::is_same_v<Flags, CellFlags>) return CellFlags{f.state};
    else return Flags{};
  };
  if (p.per_cell_fields) {
    if constexpr (!with_per_cell) throw std::invalid_argument("select_newtonian: per-cell fields in an owner without them");
    else sink([=](const CellFieldPointers<T>& f) {
      return SmagorinskyOmega<T, PerCellFields<T>, Flags>{mu0, c2x3, tmin, tmax, {f.multiplier, f.density}, flags(f)};
    });
  } else if (p.smagorinsky) {
    sink([=](const CellFieldPointers<T>& f) {
      return SmagorinskyOmega<T, UniformCells<T>, Flags>{mu0, c2x3, tmin, tmax, {}, flags(f)};
    });
  } else {
    sink([=](const CellFieldPointers<T>&) { return ConstantOmega<T>{T(1.0 / tau)}; });
  }
}

}  // namespace lbm::rheology
