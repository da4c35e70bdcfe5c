#pragma once
// One coupled LBM-DEM step (DESIGN section 3; issue 6), driven by the Simulation. `Fluid` is
// lbm::FluidSolver<T> or lbm::FreeSurfaceSolver<T, Relax> (both offer attach_coverage, fluid_spans,
// fluid_density, has_rheology_fields and the per-cell setters the fines model calls):
//   coverage  particles -> per-cell solid moments (PSM)                         coupling/psm/
//   fluid     FluidSolver::step(): plain kernel on uncovered spans, PSM kernel on covered ones
//   forces    kernel outputs -> hydrodynamic force/torque per particle (SI) -> Particles::ext_force,
//             ext_torque, held over the sub-steps
//   dem       n_sub DEM steps of dt_fluid / n_sub (n_sub from the two time steps, or fixed)
//   fines     breakage events -> fines volume -> rho_f, mu_f per cell (Eq. 1-3)  coupling/fines/
//   (free surface with `displacement`: after the fluid step, the water the particles displaced is
//   put in flight, so the water volume W is conserved: coupling/water_volume.hpp)
//
//   coupling::CoupledStep<double> cs(fluid, dem, units, params);   // plain core; attaches the coverage
//   coupling::CoupledStepT<lbm::FreeSurfaceSolver<T, R>> cs(...);   // free surface
//   for (...) cs.step();                                          // or the stages one by one
//   cs.times();                                                   // wall time per stage
//
// The fluid and the DEM time lines: before step() both are at t; after it both are at t + dt_fluid.
// The force used over [t, t + dt_fluid] is the one the fluid step computed from the particle state
// at t (explicit coupling; the fluid loses exactly what the particles gain over the step).
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "coupling/fines/fines_model.hpp"
#include "coupling/psm/psm_coupler.hpp"
#include "lbm/free_surface/cell_flags.hpp"
#include "coupling/water_volume.hpp"
#include "coupling/watchdog_error.hpp"
#include "dem/dem_system.hpp"
#include "lbm/fluid_solver.hpp"
#include "lbm/units.hpp"

namespace coupling {

struct CouplingParams {
  psm::PsmParams psm{};
  int dem_substeps = 0;      // > 0: fixed by the scene; 0: ceil(dt_fluid / dt_dem_max)
  double dem_dt_max = 0.0;   // s; 0: the DEM's own limit (dem::System::time_step_limits().dt_max)
  bool move_particles = true;  // false: forces are computed and stored, particles stay (tests)
  // Free surface only: the particles displace the water (coupling/water_volume.hpp); false: the
  // lattice liquid keeps its mass and particles are porous to the surface (the scenes' default is true)
  bool displacement = false;
  // Plain core with the gravity absorbed into the pressure (scene fluid.hydrostatic = "in_pressure"):
  // that gravity [m/s^2, SI]. The fluid then feels no weight along it, so each particle gets its
  // buoyancy -rho_f V g here (V = 4/3 pi r^3, rho_f of the cell of its centre).
  std::array<double, 3> gravity_in_pressure{0.0, 0.0, 0.0};
  fines::FinesParams fines{};
};

struct StageTimes {
  double coverage = 0, fluid = 0, forces = 0, dem = 0, fines = 0;  // s, accumulated
  long steps = 0;
  double total() const { return coverage + fluid + forces + dem + fines; }
};

// Number of DEM sub-steps per fluid step: fixed (> 0) or the fewest that keep dt_dem <= dt_max.
int dem_substeps(double dt_fluid, double dt_dem_max, int fixed);

template <class Fluid>
class CoupledStepT {
 public:
  CoupledStepT(Fluid& fluid, dem::System& dem, const lbm::UnitConverter& units, const CouplingParams& p);
  ~CoupledStepT() { fluid_.attach_coverage(nullptr); }
  CoupledStepT(const CoupledStepT&) = delete;
  CoupledStepT& operator=(const CoupledStepT&) = delete;

  void step();
  // the stages of step(), in order
  void update_coverage();
  void fluid_step();
  void update_forces();
  void advance_dem();
  void update_fines();

  // Displacement (free surface): the water W now and the volume it is held at (lattice mass,
  // coupling/water_volume.hpp): its value at construction plus the volume broken since, both as of
  // the last coverage (a grain broken after it still covers its cells).
  bool displaces_water() const { return p_.displacement; }
  double water_volume() const;
  double water_target() const;
  double water_target_at_start() const { return water0_; }

  int substeps() const { return n_sub_; }
  double dem_dt() const { return units_.dt() / n_sub_; }
  const StageTimes& times() const { return times_; }
  psm::PsmCouplerOf<typename Fluid::value_type>& psm() { return psm_; }
  const psm::PsmCouplerOf<typename Fluid::value_type>& psm() const { return psm_; }
  fines::FinesModel& fines() { return fines_; }
  // Hydrodynamic force/torque of the last step per particle slot (SI).
  const std::vector<dem::Vec3>& hydro_force() const { return force_; }
  const std::vector<dem::Vec3>& hydro_torque() const { return torque_; }

  // Checkpoints (coupling/coupled_step_state.hpp): the sub-step choice and the fines model. The
  // coverage and the hydrodynamic forces are rebuilt from the particles by the next step.
  template <class Archive>
  void save_state(Archive& a, const std::string& prefix) const;
  template <class Archive>
  void restore_state(const Archive& a, const std::string& prefix);

 private:
  void choose_substeps();
  void conserve_water();
  void build_coverage();
  static constexpr bool kFreeSurface = requires(Fluid& f) { f.add_mass_in_flight(0.0); };
  Fluid& fluid_;
  dem::System& dem_;
  lbm::UnitConverter units_;
  CouplingParams p_;
  psm::PsmCouplerOf<typename Fluid::value_type> psm_;
  fines::FinesModel fines_;
  std::vector<dem::Vec3> force_, torque_;
  std::vector<psm::ClosureSample> closure_;  // the fluid at each particle (drag closure only)
  int n_sub_ = 1;
  std::size_t n_particles_checked_ = std::size_t(-1);
  StageTimes times_;
  double water0_ = 0.0, broken0_ = 0.0;  // W and the DEM's broken volume [m^3] when W was taken
  double broken_at_coverage_ = 0.0;      // the DEM's broken volume when the coverage was built [m^3]
  bool water0_pending_ = false;          // W to be taken at the next coverage (old checkpoints)
};

// The plain fluid core coupled to the DEM (instantiated in coupled_step.cpp).
template <class T>
using CoupledStep = CoupledStepT<lbm::FluidSolver<T>>;

extern template class CoupledStepT<lbm::FluidSolver<float>>;
extern template class CoupledStepT<lbm::FluidSolver<double>>;

}  // namespace coupling

#include "coupling/coupled_step_impl.hpp"
