#pragma once
// Verlet neighbour lists built with linked cells (DESIGN section 6): a half list of particle
// pairs (row i holds j > i) and a list of candidate walls per particle, both in CSR form, each
// entry carrying its contact history (tangential spring `shear`, EPSD2 rolling torque `roll`).
// A pair enters the list when the gap between surfaces is below `skin`; the list stays valid
// until some particle has moved more than skin/2 since the build.
#include <cstdint>
#include <string>
#include <vector>

#include "dem/particles.hpp"
#include "dem/walls.hpp"

namespace dem {

struct ContactList {
  std::vector<std::uint32_t> offset;  // size n+1; row i is [offset[i], offset[i+1])
  std::vector<std::int32_t> other;    // j (> i) for pairs, wall index for wall lists
  std::vector<Vec3> shear;            // tangential spring displacement (0 when not touching)
  std::vector<Vec3> roll;             // EPSD2 rolling torque history (0 when not touching)
  std::size_t entries() const { return other.size(); }
  std::size_t rows() const { return offset.empty() ? 0 : offset.size() - 1; }
};

class NeighborLists {
 public:
  // Builds both lists for the particles' current positions. If `sort` is true the particles are
  // first reordered along the cell grid (better locality, fewer cross-thread updates); the
  // permutation is applied to `p` and histories follow their pairs. `old_of_new` (filled) maps
  // new slots to the slots before the call (identity when not sorting).
  // `threads`: the OpenMP team of the build's loops (System::threads_for, from
  // Parameters::min_particles_per_thread).
  void build(Particles& p, const std::vector<Wall>& walls, double skin, bool sort,
             std::vector<std::int64_t>& old_of_new, int threads = 1);
  // Drops removed particles (new_of_old[i] < 0) from the lists and renumbers the rest, keeping
  // histories (after Particles::compact with the same mapping).
  void compact(const std::vector<std::int64_t>& new_of_old);
  // Largest displacement squared of any particle since the last build.
  double max_displacement2(const Particles& p) const;
  // Positions at the last build (for fused integrate-and-check loops).
  const std::vector<Vec3>& positions_at_build() const { return x_at_build_; }

  ContactList pairs;
  ContactList wall_contacts;
  int builds = 0;

  // Checkpoints (dem/system_state.hpp): lists, histories and build positions, bit for bit.
  template <class Archive>
  void save_state(Archive& a, const std::string& prefix) const;
  template <class Archive>
  void restore_state(const Archive& a, const std::string& prefix);

 private:
  std::vector<Vec3> x_at_build_;
  int threads_ = 1;  // team of the last build
  // scratch reused between builds
  std::vector<std::int64_t> cell_of_, cell_start_, cell_items_;
  ContactList old_pairs_, old_walls_;
};

}  // namespace dem
