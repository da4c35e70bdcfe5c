#pragma once
// Checkpoint state of the fines model (issue 9): FinesModel::save_state / restore_state over any
// archive with put / get / value<T> (io/state_archive.hpp). Saved: the fines volume per cell and
// the fraction v last pushed to the fluid (dense, as the fluid's own fields), the transport work
// list in its order (it sets the order of the sums of the next step), the seed region, broken
// particles not yet deposited, and the totals. Not saved: E per cell (rebuilt from the coverage
// at the start of every update) and the per-step scratch (zero between steps).
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "coupling/fines/fines_model.hpp"
#include "io/state_archive.hpp"

namespace coupling::fines {

template <class Archive>
void FinesModel::save_state(Archive& a, const std::string& prefix) const {
  a.put_value(prefix + "/mode", std::int32_t(p_.mode));
  a.put(prefix + "/volume", vf_);
  a.put(prefix + "/fraction", v_);
  std::vector<std::uint64_t> holders(holders_.begin(), holders_.end()), seeded(seeded_.begin(), seeded_.end());
  a.put(prefix + "/holders", holders);
  a.put(prefix + "/seeded", seeded);
  std::vector<double> events;  // (volume, x, y, z) per broken particle not yet deposited
  for (const auto& [vol, x] : pending_events_) events.insert(events.end(), {vol, x.x, x.y, x.z});
  a.put(prefix + "/pending_events", events);
  a.put_value(prefix + "/pending", pending_);
  a.put_value(prefix + "/broken", broken_);
  a.put_value(prefix + "/stranded_moves", std::uint64_t(stranded_moves_));
  a.put_value(prefix + "/transport_phase", std::int32_t(phase_));
}

template <class Archive>
void FinesModel::restore_state(const Archive& a, const std::string& prefix) {
  if (a.template value<std::int32_t>(prefix + "/mode") != std::int32_t(p_.mode))
    throw io::StateError("checkpoint: the fines mode differs from the scene's");
  a.get(prefix + "/volume", vf_.data(), vf_.size());
  a.get(prefix + "/fraction", v_.data(), v_.size());
  std::vector<std::uint64_t> holders, seeded;
  a.get(prefix + "/holders", holders);
  a.get(prefix + "/seeded", seeded);
  for (const auto* list : {&holders, &seeded})
    for (const std::uint64_t c : *list)
      if (c >= grid_.cells()) throw io::StateError("checkpoint: a fines cell index is outside the grid (damaged checkpoint)");
  holders_.assign(holders.begin(), holders.end());
  seeded_.assign(seeded.begin(), seeded.end());
  std::vector<double> events;
  a.get(prefix + "/pending_events", events);
  if (events.size() % 4 != 0) throw io::StateError("checkpoint: fines pending events are not (volume, x, y, z) rows");
  pending_events_.clear();
  for (std::size_t k = 0; k < events.size(); k += 4)
    pending_events_.push_back({events[k], dem::Vec3{events[k + 1], events[k + 2], events[k + 3]}});
  pending_ = a.template value<double>(prefix + "/pending");
  broken_ = a.template value<double>(prefix + "/broken");
  stranded_moves_ = std::size_t(a.template value<std::uint64_t>(prefix + "/stranded_moves"));
  // (checkpoints written before transport_interval existed transported every step: phase 0)
  phase_ = a.has(prefix + "/transport_phase") ? int(a.template value<std::int32_t>(prefix + "/transport_phase")) : 0;
  if (phase_ < 0 || phase_ >= std::max(1, p_.transport_interval))
    throw io::StateError("checkpoint: the fines transport phase is outside the scene's transport_interval");
}

}  // namespace coupling::fines
