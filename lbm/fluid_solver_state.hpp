#pragma once
// Checkpoint state of the plain fluid (issue 9): FluidSolver<T>::save_state / restore_state over
// any archive with put(name, ptr, n) / get(name, ptr, n) / value<T>(name) (io::StateWriter /
// io::StateReader; lbm/ does not depend on io/). Saved: the 19 current population arrays (every
// cell, ghosts included: the next step reads nothing else that a step wrote), the per-cell tau,
// the rheology fields (state bits, viscosity multiplier, density) and the step count. The second
// buffer is fully rewritten before it is read; wall forces are recomputed by the next step, the
// walls' impulses so far are saved.
#include <cstdio>
#include <string>

#include "lbm/fluid_solver.hpp"

namespace lbm {

namespace state_detail {
inline std::string population_name(const std::string& prefix, int i) {
  char b[8];
  std::snprintf(b, sizeof b, "%02d", i);
  return prefix + "/f/" + b;
}
}  // namespace state_detail

template <class T>
template <class Archive>
void FluidSolver<T>::save_state(Archive& a, const std::string& prefix) const {
  for (int i = 0; i < d3q19::Q; ++i) a.put(state_detail::population_name(prefix, i), f_[i], f_.size());
  a.put(prefix + "/omega", omega_);
  a.put(prefix + "/rheology_state", rheo_.state);
  a.put(prefix + "/viscosity_multiplier", rheo_.multiplier);
  a.put(prefix + "/fluid_density", rheo_.density);
  a.put_value(prefix + "/steps", std::int64_t(steps_));
  const auto& imp = bounce_back_.impulses();
  if (!imp.empty()) a.put(prefix + "/wall_impulse", imp.front().data(), 3 * imp.size());
}

template <class T>
template <class Archive>
void FluidSolver<T>::restore_state(const Archive& a, const std::string& prefix) {
  // exact sizes, read into the existing storage: the bound kernel holds pointers to these fields
  for (int i = 0; i < d3q19::Q; ++i) a.get(state_detail::population_name(prefix, i), f_[i], f_.size());
  a.get(prefix + "/omega", omega_.data(), omega_.size());
  a.get(prefix + "/rheology_state", rheo_.state.data(), rheo_.state.size());
  a.get(prefix + "/viscosity_multiplier", rheo_.multiplier.data(), rheo_.multiplier.size());
  a.get(prefix + "/fluid_density", rheo_.density.data(), rheo_.density.size());
  steps_ = long(a.template value<std::int64_t>(prefix + "/steps"));
  auto& imp = bounce_back_.impulses();
  if (!imp.empty()) a.get(prefix + "/wall_impulse", imp.front().data(), 3 * imp.size());
}

}  // namespace lbm
