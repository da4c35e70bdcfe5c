#pragma once
// Packing of the release box (DESIGN section 6, issue 5 item 7): the exact counts of the seed
// paper's Table 2 for a case, inserted at random positions (seeded random sequential insertion
// into a loose column over the box footprint) and settled under gravity inside the box's walls
// until the kinetic energy falls below a stated threshold.
//
// Solid volumes (d = 0.02 m unbreakable, 0.012 m breakable): 0.0359 (case 1) to 0.0379 m^3
// (cases 5-8), i.e. a solid fraction of 0.598-0.631 of the 0.5 x 0.4 x 0.3 m box. Frictional
// spheres (mu = 0.7) settle to ~0.58-0.60 at best, so cases 2-8 cannot fill only 0.3 m at the
// paper's friction; random close packing of this bidisperse mix is ~0.64-0.66. The generator
// therefore settles in two phases: frictionless compaction (`settle_friction`, default 0) until
// the kinetic energy falls below `compact_ke`, then friction `arrest_friction` is switched on to
// freeze that dense packing until the kinetic energy is below `ke_threshold`. It reports the
// height reached and the packing fractions; counts are never changed.
//
// Measured (seed 1, settle E = 5e7 Pa, e = 0.3, 1 thread; test DISABLED_FullSettleAllCases, ~1 s of
// settling, 36k-59k steps per case): mean surface height 0.287-0.297 m, highest sphere top
// 0.296-0.307 m, bulk solid fraction (sampled away from walls and top) 0.644 (case 1, monodisperse)
// and 0.656-0.664 (cases 2-8). So all eight cases fit the 0.3 m box on average, with a few
// spheres of the rough top up to 7 mm above it.
#include <array>
#include <cstdint>
#include <vector>

#include "dem/material.hpp"
#include "dem/particles.hpp"

namespace dem {

struct Table2Case {
  int id;
  int n_breakable;
  int n_unbreakable;
  double v_fines;  // as printed in the paper (fraction)
};
// Table 2 of the seed paper (cases 1-8).
// Its v_fines column is reproduced to the printed 0.01% by
//   v_fines = V_b / (V_b + (V_box - V_s)),  V_box = 0.5 x 0.4 x 0.3 m^3,
// V_b the volume of all breakable particles, V_s that of all solids: all breakable particles
// turned to fines and mixed with the pore water of the solid box only (not the 0.1 m of water
// above it). See fines_fraction_table2().
const std::array<Table2Case, 8>& table2_cases();
double fines_fraction_table2(const Table2Case& c, double d_breakable = 0.012, double d_unbreakable = 0.02,
                             double box_volume = 0.5 * 0.4 * 0.3);
const Table2Case& table2_case(int id);  // throws std::out_of_range for id outside 1..8

struct PackingSpec {
  Vec3 box_lo{0.0, 0.0, 0.0};
  Vec3 box_size{0.5, 0.4, 0.3};  // release box of the solids [m]
  int n_unbreakable = 0, n_breakable = 0;
  double d_unbreakable = 0.02, d_breakable = 0.012;
  int material_unbreakable = 0, material_breakable = 1;  // ids in the material list
  std::uint64_t seed = 1;
  double insertion_fraction = 0.30;  // solid fraction of the loose inserted column (sets its height)
  // settling
  double gravity = 9.81;               // |g| [m/s^2]
  // Direction of gravity while settling; (0,0,0) = -z. In the channel frame (bed z = 0, x down the
  // slope) pass (sin 35, 0, -cos 35) to settle the box as it stands on the slope, against its gate.
  Vec3 gravity_direction{0.0, 0.0, 0.0};
  double settle_friction = 0.0;       // friction during compaction (phase 1)
  double arrest_friction = 0.5;       // friction switched on to arrest the packing (phase 2)
  double compact_ke = 3e-4;           // phase 1 ends when KE / (N m_mean g d_mean) < compact_ke
                                      // (after the fall time) or at max_time / 2
  double settle_young = 5e7;          // Young's modulus used while settling [Pa] (speed; overlaps < 0.5%)
  double settle_restitution = 0.3;
  double dt = 0.0;                    // <= 0: 0.8 x the time-step limit
  double ke_threshold = 1e-5;         // stop when KE / (N m_mean g d_mean) < threshold
  double max_time = 3.0;              // simulated-time cap of the settling [s]
  int check_every = 200;              // steps between kinetic-energy checks
};

struct PackingResult {
  std::vector<ParticleInit> particles;  // in insertion order (unbreakable first)
  double solid_volume = 0.0;            // m^3
  double insertion_height = 0.0;        // height of the loose column [m]
  double bed_height = 0.0;              // highest sphere top above box_lo.z [m]
  double surface_height = 0.0;          // mean over d_max x d_max columns of the highest sphere top [m]
  double fraction_nominal = 0.0;        // solid_volume / box volume
  double fraction_bed = 0.0;            // solid_volume / (footprint x bed_height)
  double fraction_surface = 0.0;        // solid_volume / (footprint x surface_height)
  double fraction_bulk = 0.0;           // measured by point sampling away from walls and top
  double settle_time = 0.0;             // simulated [s]
  double compact_time = 0.0;            // end of the frictionless phase [s]
  int settle_steps = 0;
  double ke_ratio = 0.0;                // final KE / (N m_mean g d_mean)
  bool converged = false;               // ke_ratio < ke_threshold before max_time
};

// Loose, non-overlapping random insertion over the box footprint (no settling).
std::vector<ParticleInit> insert_random(const PackingSpec& s, double& column_height);
// Inserts and settles. `mats` must hold the two materials (density, Poisson are used; Young,
// restitution and friction are replaced by the settle_* values while settling).
PackingResult pack_release_box(const std::vector<Material>& mats, const PackingSpec& s);
// Solid fraction inside the box [lo, hi] by deterministic point sampling.
double sampled_fraction(const std::vector<ParticleInit>& ps, Vec3 lo, Vec3 hi, int n_points, std::uint64_t seed);

}  // namespace dem
