#pragma once
// Selection of the relaxation provider for the fluid core, once per scene (called from
// FluidSolver::select_kernel): Newtonian by select_newtonian.hpp, a law from select_law.hpp
// composed with LES and per-cell fields by compose_relaxation.hpp. Each law's kernels are
// instantiated in their own translation unit (bind_*.cpp) to keep compile times parallel.
#include "lbm/fluid_solver.hpp"
#include "lbm/rheology/compose_relaxation.hpp"
#include "lbm/rheology/select_law.hpp"
#include "lbm/rheology/select_newtonian.hpp"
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
void bind_law(FluidSolver<T>& s, const BindArgs<T>& a) {
  const CellFieldPointers<T> f{a.p.per_cell_fields ? a.multiplier : nullptr, a.density, nullptr, a.state};
  compose_relaxation<PerCellFields<T>, T>(make_law<Law>(a.p, a.tau), a.p, f.multiplier != nullptr,
                                          [&](const auto& make) { s.bind_relaxation(make(f)); });
}

}  // namespace lbm::rheology
