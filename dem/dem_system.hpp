#pragma once
// dem::System: the DEM solver the coupling and the scene loader drive (DESIGN sections 3 and 6).
//
//   std::vector<dem::Material> mats = dem::load_materials(".../data/materials/table1.toml");
//   dem::Parameters prm;  prm.gravity = {9.81 * sin(a), 0, -9.81 * cos(a)};  prm.rolling = ...;
//   dem::System sys(mats, walls, prm);
//   sys.add_particle({position, radius, material_id, breakable});   // returns the global id
//   sys.particles().ext_force[i] = F_fluid;   // held constant over the sub-steps that follow
//   sys.advance(n_sub, dt);                   // velocity Verlet; contacts; walls; breakage
//   sys.walls()[k].force / .impulse;          // solid load of wall k (last step / integral)
//   for (auto& e : sys.take_breakage_events()) fines.add(e.volume, e.position);
//
// Slots (indices into the SoA arrays) change when particles break (compaction) and when the
// neighbour list is rebuilt with spatial sorting (Parameters::sort_every); ext_force/ext_torque
// move with their particles. Hold particles across steps by Particles::id, not by slot.
// Deterministic for a fixed number of OpenMP threads.
#include <cstdint>
#include <functional>
#include <vector>

#include "dem/breakage.hpp"
#include "dem/material.hpp"
#include "dem/neighbor_list.hpp"
#include "dem/particles.hpp"
#include "dem/timestep.hpp"
#include "dem/walls.hpp"

namespace dem {

enum class RollingModel { none, epsd2, cdt };

struct Parameters {
  Vec3 gravity{0.0, 0.0, -9.81};
  RollingModel rolling = RollingModel::none;  // off unless the scene asks
  // EPSD2 viscous damping ratio eta_r (0 = LIGGGHTS EPSD2, spring only; see rolling_epsd2)
  double rolling_damping = 0.0;
  double young_scale = 1.0;  // multiplies every Young's modulus (documented accuracy/time trade)
  double skin = 0.0;         // Verlet skin [m]; <= 0: 0.1 x the largest particle diameter
  int sort_every = 20;       // spatial sort every n-th neighbour rebuild (0: never reorder slots)
  // Threads used = min(omp_get_max_threads(), n / min_particles_per_thread), at least 1: small
  // systems run serially (fork/join would cost more than the work).
  int min_particles_per_thread = 2000;
  bool check_time_step = true;
  TimeStepPolicy time_step;
  BreakageParams breakage;
};

struct Stats {
  std::uint64_t steps = 0;
  int neighbor_builds = 0;
  std::size_t pair_entries = 0;  // candidate pairs in the Verlet list
  std::size_t contacts = 0;      // touching pairs in the last force evaluation
};

class System {
 public:
  System(std::vector<Material> materials, std::vector<Wall> walls, Parameters params);

  // Adds a particle; its mass and inertia come from its material density. Returns its global id.
  std::uint64_t add_particle(const ParticleInit& p);

  // One velocity-Verlet step of dt: half kick, drift, (rebuild lists), forces at t+dt (gravity +
  // external + contacts + walls), breakage (broken particles removed), half kick.
  void step(double dt);
  void advance(int n_steps, double dt);

  Particles& particles() { return p_; }
  const Particles& particles() const { return p_; }
  std::vector<Wall>& walls() { return walls_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const std::vector<Material>& materials() const { return mats_; }
  PairTable& pairs() { return pairs_; }  // e.g. override e/mu/mu_r of one pair
  const Parameters& parameters() const { return prm_; }
  // Live between steps: gravity, rolling, rolling_damping, skin, sort_every, check_time_step,
  // time_step, breakage.criterion/force_scale. Fixed at construction: young_scale (pair table);
  // crushing forces are drawn when a particle is added.
  Parameters& parameters() { return prm_; }

  double time() const { return t_; }
  void set_time(double t) { t_ = t; }
  // Translational + rotational kinetic energy [J] (deterministic reduction).
  double kinetic_energy() const;
  double solid_volume() const;   // volume of the particles present
  double broken_volume() const { return broken_volume_; }  // total volume removed by breakage

  // Breakage events since the last call (moved out).
  std::vector<BreakageEvent> take_breakage_events();
  // Optional listener called for each event at the end of the step in which it happened.
  void set_breakage_listener(std::function<void(const BreakageEvent&)> f) { listener_ = std::move(f); }

  // Slot of a global id (linear search), or -1.
  std::int64_t slot_of(std::uint64_t id) const;
  // Must be called after editing positions or radii by hand (forces a rebuild and a time-step recheck).
  void invalidate();
  // Time-step limits for the particles and walls present.
  TimeStepLimits time_step_limits() const;
  const Stats& stats() const { return stats_; }
  const ContactList& pair_list() const { return nl_.pairs; }

  // Checkpoints (dem/system_state.hpp): the whole mutable state (particles, contact histories,
  // walls and their loads, breakage, counters), so that a restored system continues bit for bit.
  template <class Archive>
  void save_state(Archive& a) const;
  template <class Archive>
  void restore_state(const Archive& a);

 private:
  void compute_forces(double dt);
  // K: what a contact hands the breakage check (dem/breakage.hpp): 0 its normal force, 1 also the
  // Hertz peak of an impact (impact_force), 2 the damage of an impact (impact_energy)
  template <RollingModel R, int K>
  void compute_forces_impl(double dt);
  void rebuild();
  void apply_breakage();
  void begin_step(double dt);
  void finish_step(double dt);
  // v += kick dt a; x += drift dt v (drift may be 0); returns the largest squared displacement
  // since the last list build (one pass, one parallel region).
  double kick_drift(double kick, double drift);
  int threads_for(std::size_t n) const;

  std::vector<Material> mats_;
  std::vector<Wall> walls_;
  Parameters prm_;
  PairTable pairs_;
  Particles p_;
  NeighborLists nl_;
  double t_ = 0.0;
  double skin_ = 0.0;
  bool forces_valid_ = false;
  bool need_rebuild_ = true;
  double checked_dt_ = -1.0;
  std::uint64_t next_id_ = 0;
  double broken_volume_ = 0.0;
  std::vector<BreakageEvent> events_;
  std::function<void(const BreakageEvent&)> listener_;
  Stats stats_;
  // per-thread scratch (no allocation in the hot loop after warm-up)
  struct Spill {
    std::int32_t j;
    double fn;
    Vec3 f, t;
  };
  std::vector<std::vector<Spill>> spill_;
  std::vector<std::vector<Spill>> replay_;  // [thread]: the terms of its shared particles, in row order
  std::vector<std::uint8_t> shared_;        // 1: reached by a row of an earlier block
  int shared_builds_ = -1;                  // neighbour-list build the marks are for
  struct WallHit {
    int wall;
    Vec3 f;  // force on the wall
  };
  std::vector<std::vector<WallHit>> wall_hits_;  // [thread]: in row order
  std::vector<Vec3> wall_sum_;
  std::vector<int> wall_contacts_;
  std::vector<std::size_t> contacts_thread_;
  std::vector<std::int64_t> perm_;
  std::vector<std::int64_t> block_;     // thread block boundaries of the last force evaluation
  std::vector<std::int64_t> block_prev_;  // ... and of the one before (shared_ is for those)
  std::vector<std::uint8_t> wall_on_;   // walls active at the current time
};

}  // namespace dem
