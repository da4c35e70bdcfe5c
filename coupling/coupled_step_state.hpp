#pragma once
// Checkpoint state of the coupled step (issue 9): CoupledStepT::save_state / restore_state. The
// step starts from the particles (coverage, then the fluid step, then the forces), so between
// steps its only own state is the sub-step count with the particle count it was chosen for, the
// fines model's, and with displacement the water volume it holds (with the broken volumes it refers
// to). The hydrodynamic force held over the DEM sub-steps is the particles' ext_force, saved with
// the DEM. Wall times per stage are not state (they restart at a resume).
#include <cstdint>
#include <string>

#include "coupling/coupled_step.hpp"
#include "coupling/fines/fines_state.hpp"

namespace coupling {

template <class Fluid>
template <class Archive>
void CoupledStepT<Fluid>::save_state(Archive& a, const std::string& prefix) const {
  a.put_value(prefix + "/dem_substeps", std::int32_t(n_sub_));
  a.put_value(prefix + "/substeps_particles", std::uint64_t(n_particles_checked_));
  fines_.save_state(a, prefix + "/fines");
  if (p_.displacement) {
    a.put_value(prefix + "/water0", water0_);
    a.put_value(prefix + "/water0_broken_volume", broken0_);
    a.put_value(prefix + "/coverage_broken_volume", broken_at_coverage_);
  }
}

template <class Fluid>
template <class Archive>
void CoupledStepT<Fluid>::restore_state(const Archive& a, const std::string& prefix) {
  n_sub_ = int(a.template value<std::int32_t>(prefix + "/dem_substeps"));
  if (n_sub_ < 1) throw io::StateError("checkpoint: " + prefix + "/dem_substeps < 1 (damaged checkpoint)");
  n_particles_checked_ = std::size_t(a.template value<std::uint64_t>(prefix + "/substeps_particles"));
  fines_.restore_state(a, prefix + "/fines");
  water0_pending_ = false;
  if (p_.displacement) {
    if (a.has(prefix + "/water0")) {
      water0_ = a.template value<double>(prefix + "/water0");
      broken0_ = a.template value<double>(prefix + "/water0_broken_volume");
      broken_at_coverage_ = a.template value<double>(prefix + "/coverage_broken_volume");
    } else {
      water0_pending_ = true;  // written without displacement: the water is held from the resume on
    }
  }
}

}  // namespace coupling
