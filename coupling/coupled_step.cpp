#include "coupling/coupled_step.hpp"

#include <algorithm>

namespace coupling {

namespace {
using clock = std::chrono::steady_clock;
double since(clock::time_point t0) { return std::chrono::duration<double>(clock::now() - t0).count(); }
}  // namespace

int dem_substeps(double dt_fluid, double dt_dem_max, int fixed) {
  if (fixed > 0) return fixed;
  if (!(dt_dem_max > 0.0) || !std::isfinite(dt_dem_max)) return 1;
  // the fewest sub-steps with dt_fluid/n <= dt_dem_max (1e-9 guards exact ratios against rounding)
  return std::max(1, int(std::ceil(dt_fluid / dt_dem_max * (1.0 - 1e-9))));
}

template <class T>
CoupledStep<T>::CoupledStep(lbm::FluidSolver<T>& fluid, dem::System& dem, const lbm::UnitConverter& units,
                            const CouplingParams& p)
    : fluid_(fluid), dem_(dem), units_(units), p_(p), psm_(fluid.geometry(), fluid.fluid_spans(), units, p.psm),
      fines_(fluid.geometry(), fluid.fluid_spans(), units, p.fines) {
  if (p_.fines.mode != fines::Mode::off && !fluid_.has_rheology_fields())
    throw std::invalid_argument("coupling: fines need the fluid's per-cell density and viscosity fields");
  fluid_.attach_coverage(&psm_.coverage());
  choose_substeps();
}

template <class T>
void CoupledStep<T>::choose_substeps() {
  n_particles_checked_ = dem_.particles().size();
  double dtmax = p_.dem_dt_max;
  if (!(dtmax > 0.0) && p_.dem_substeps <= 0 && dem_.particles().size() > 0) dtmax = dem_.time_step_limits().dt_max;
  n_sub_ = dem_substeps(units_.dt(), dtmax, p_.dem_substeps);
}

template <class T>
void CoupledStep<T>::update_coverage() {
  const auto t0 = clock::now();
  psm_.build(dem_.particles());
  times_.coverage += since(t0);
}

template <class T>
void CoupledStep<T>::fluid_step() {
  const auto t0 = clock::now();
  fluid_.step();
  times_.fluid += since(t0);
}

template <class T>
void CoupledStep<T>::update_forces() {
  const auto t0 = clock::now();
  auto& P = dem_.particles();
  psm_.forces(P, [this](std::size_t c) { return fluid_.fluid_density(c); }, force_, torque_);
  for (std::size_t i = 0; i < P.size(); ++i) {
    P.ext_force[i] = force_[i];
    P.ext_torque[i] = torque_[i];
  }
  times_.forces += since(t0);
}

template <class T>
void CoupledStep<T>::advance_dem() {
  if (!p_.move_particles) return;
  const auto t0 = clock::now();
  if (dem_.particles().size() != n_particles_checked_) choose_substeps();
  dem_.advance(n_sub_, units_.dt() / n_sub_);
  times_.dem += since(t0);
}

template <class T>
void CoupledStep<T>::update_fines() {
  if (p_.fines.mode == fines::Mode::off) {
    // breakage events are the Simulation's to read when no fines model consumes them
    return;
  }
  const auto t0 = clock::now();
  for (const auto& e : dem_.take_breakage_events()) fines_.add_broken(e.volume, e.position);
  fines_.update(psm_.coverage(), fluid_);
  times_.fines += since(t0);
}

template <class T>
void CoupledStep<T>::step() {
  update_coverage();
  fluid_step();
  update_forces();
  advance_dem();
  update_fines();
  ++times_.steps;
}

template class CoupledStep<float>;
template class CoupledStep<double>;

}  // namespace coupling
