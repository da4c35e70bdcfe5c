#pragma once
// Checkpoint state of the free surface (issue 9): FreeSurfaceSolver::save_state / restore_state
// over any archive with put(name, ptr, n) / get(name, ptr, n) / value<T>(name) (io::StateWriter /
// io::StateReader). Saved: both population buffers (gas cells keep what the kernel left in the
// other buffer, so both are state), flags, mass, fill, density, velocity, the active rows and the
// periodic rows' activity, the excess mass in flight, the last conversion counts and the step
// count, and the wall impulse of the tracked walls. The work lists (spans) are rebuilt from the flags; the rest is per-step scratch.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "lbm/free_surface/free_surface_solver.hpp"

namespace lbm {

namespace state_detail {
inline std::string buffer_name(const std::string& prefix, const char* buffer, int i) {
  char b[8];
  std::snprintf(b, sizeof b, "%02d", i);
  return prefix + "/" + buffer + "/" + b;
}
}  // namespace state_detail

template <class T, class Relax>
template <class Archive>
void FreeSurfaceSolver<T, Relax>::save_state(Archive& a, const std::string& prefix) const {
  for (int i = 0; i < d3q19::Q; ++i) {
    a.put(state_detail::buffer_name(prefix, "f", i), f_[i], f_.size());
    a.put(state_detail::buffer_name(prefix, "g", i), g_[i], g_.size());
  }
  a.put(prefix + "/flags", flags_.data(), grid().cells());  // without the padding
  a.put(prefix + "/mass", mass_);
  a.put(prefix + "/fill", fill_);
  a.put(prefix + "/rho", rho_);
  for (int d = 0; d < 3; ++d) a.put(prefix + "/u" + char('x' + d), u_[d]);
  a.put(prefix + "/row_active", row_active_);
  std::vector<std::uint8_t> was_active;
  for (const auto& r : periodic_runs_) was_active.push_back(r.was_active ? 1 : 0);
  a.put(prefix + "/periodic_was_active", was_active);
  a.put_value(prefix + "/pool", pool_);
  const std::vector<std::uint64_t> conv{conv_.filled, conv_.emptied, conv_.created, conv_.cancelled, conv_.forced};
  a.put(prefix + "/conversions", conv);
  a.put_value(prefix + "/steps", std::int64_t(steps_));
  a.put_value(prefix + "/speed_limited", std::int64_t(speed_limited_));
  if (!impulse_.empty()) a.put(prefix + "/wall_impulse", impulse_.front().data(), 3 * impulse_.size());
}

template <class T, class Relax>
template <class Archive>
void FreeSurfaceSolver<T, Relax>::restore_state(const Archive& a, const std::string& prefix) {
  for (int i = 0; i < d3q19::Q; ++i) {
    a.get(state_detail::buffer_name(prefix, "f", i), f_[i], f_.size());
    a.get(state_detail::buffer_name(prefix, "g", i), g_[i], g_.size());
  }
  a.get(prefix + "/flags", flags_.data(), grid().cells());
  a.get(prefix + "/mass", mass_.data(), mass_.size());
  a.get(prefix + "/fill", fill_.data(), fill_.size());
  a.get(prefix + "/rho", rho_.data(), rho_.size());
  for (int d = 0; d < 3; ++d) a.get(prefix + "/u" + char('x' + d), u_[d].data(), u_[d].size());
  a.get(prefix + "/row_active", row_active_.data(), row_active_.size());
  std::vector<std::uint8_t> was_active(periodic_runs_.size());
  a.get(prefix + "/periodic_was_active", was_active.data(), was_active.size());
  for (std::size_t k = 0; k < periodic_runs_.size(); ++k) periodic_runs_[k].was_active = was_active[k] != 0;
  pool_ = a.template value<double>(prefix + "/pool");
  std::uint64_t conv[5];
  a.get(prefix + "/conversions", conv, 5);
  conv_ = {conv[0], conv[1], conv[2], conv[3], conv[4]};
  steps_ = long(a.template value<std::int64_t>(prefix + "/steps"));
  // (checkpoints written before session 23 hold no count: it starts from 0)
  speed_limited_ = a.has(prefix + "/speed_limited") ? std::size_t(a.template value<std::int64_t>(prefix + "/speed_limited")) : 0;
  if (!impulse_.empty()) a.get(prefix + "/wall_impulse", impulse_.front().data(), 3 * impulse_.size());
  rebuild_spans();
}

}  // namespace lbm
