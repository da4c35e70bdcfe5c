#pragma once
// Particle store, structure of arrays (DESIGN section 6). Each field is one contiguous array
// indexed by the particle's current slot; Vec3 fields are x,y,z triples. Slots are compacted when
// particles are removed (breakage) and may be reordered spatially at neighbour-list rebuilds;
// `id` is the stable global id that never changes and is never reused (DESIGN section 11).
#include <cstdint>
#include <vector>

#include "dem/vec3.hpp"

namespace dem {

struct ParticleInit {
  Vec3 position;
  double radius = 0.0;
  int material = 0;
  bool breakable = false;
  Vec3 velocity{};
  Vec3 angular_velocity{};
};

struct Particles {
  // identity and constant properties
  std::vector<std::uint64_t> id;
  std::vector<int> material;
  std::vector<std::uint8_t> breakable;
  std::vector<double> radius, mass, inv_mass, inertia, inv_inertia;
  std::vector<double> crush_force;  // breakage threshold F_c [N] (infinity if unbreakable)
  // state
  std::vector<Vec3> x, v, omega;
  // per-step results: contact + body + external force and torque, and the largest normal
  // contact force this particle felt in the last force evaluation (impact_energy breakage: the
  // summed damage of that evaluation's impacts, dem/breakage.hpp; crush_force then holds the
  // threshold still to spend)
  std::vector<Vec3> force, torque;
  std::vector<double> fn_max;
  // external force/torque (e.g. fluid, from coupling), held constant over DEM sub-steps until
  // the caller overwrites them
  std::vector<Vec3> ext_force, ext_torque;

  std::size_t size() const { return id.size(); }
  // Appends a particle of given density (sphere: m = rho 4/3 pi r^3, I = 2/5 m r^2); returns slot.
  std::size_t add(const ParticleInit& p, double density, std::uint64_t global_id);
  // Keeps slots for which keep[i] != 0, in order. Returns new_of_old (-1 for removed).
  std::vector<std::int64_t> compact(const std::vector<std::uint8_t>& keep);
  // Reorders slots: new slot k takes old slot old_of_new[k] (a permutation).
  void permute(const std::vector<std::int64_t>& old_of_new);
  double volume(std::size_t i) const;
};

}  // namespace dem
