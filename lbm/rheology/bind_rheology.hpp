#pragma once
// Selection of the rheology provider for the fluid core, once per scene (called from
// FluidSolver::select_kernel when FluidParams::rheology.active()). Each law's kernels are
// instantiated in their own translation unit (bind_*.cpp) to keep compile times parallel.
#include "lbm/fluid_solver.hpp"
#include "lbm/rheology/rheology_omega.hpp"
#include "lbm/rheology/smagorinsky.hpp"

namespace lbm::rheology {

template <class T>
struct BindArgs {
  const RheologyParams& p;
  double tau;  // FluidParams::tau (Newtonian viscosity mu0 = (tau - 1/2)/3)
  const T* multiplier;  // nullptr unless per_cell_fields
  const T* density;
  std::uint8_t* state;
};

template <class T> void bind_rheology(FluidSolver<T>& s, const BindArgs<T>& a);
template <class T> void bind_newtonian(FluidSolver<T>& s, const BindArgs<T>& a);
template <class T> void bind_bingham(FluidSolver<T>& s, const BindArgs<T>& a);
template <class T> void bind_power_law(FluidSolver<T>& s, const BindArgs<T>& a);
template <class T> void bind_herschel_bulkley(FluidSolver<T>& s, const BindArgs<T>& a);

// Binds RheologyOmega<T, Law, LES, Cells, CellFlags> for the scene's LES and per-cell choices.
template <class T, class Law>
void bind_law(FluidSolver<T>& s, const BindArgs<T>& a, const Law& law) {
  const T c2 = T(a.p.smagorinsky_constant * a.p.smagorinsky_constant);
  const T tmin = T(a.p.tau_min - 0.5), tmax = T(a.p.tau_max - 0.5);  // in x = tau - 1/2
  const CellFlags flags{a.state};
  if (a.p.per_cell_fields) {
    const PerCellFields<T> cells{a.multiplier, a.density};
    if (a.p.smagorinsky) s.bind_relaxation(RheologyOmega<T, Law, true, PerCellFields<T>, CellFlags>{law, c2, tmin, tmax, cells, flags});
    else s.bind_relaxation(RheologyOmega<T, Law, false, PerCellFields<T>, CellFlags>{law, c2, tmin, tmax, cells, flags});
  } else {
    if (a.p.smagorinsky) s.bind_relaxation(RheologyOmega<T, Law, true, UniformCells<T>, CellFlags>{law, c2, tmin, tmax, {}, flags});
    else s.bind_relaxation(RheologyOmega<T, Law, false, UniformCells<T>, CellFlags>{law, c2, tmin, tmax, {}, flags});
  }
}

}  // namespace lbm::rheology
