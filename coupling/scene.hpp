#pragma once
// A scene: everything a run needs, in SI units, validated at load (DESIGN section 8; the keys are
// documented in docs/scene_schema.md). Loading never touches the output directory: a scene that
// fails to load leaves nothing behind.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "coupling/scene_reader.hpp"
#include "coupling/scene_checkpoint.hpp"
#include "coupling/scene_coupling.hpp"
#include "coupling/scene_free_surface.hpp"
#include "coupling/scene_rheology.hpp"

namespace scene {

// Effects a scene may ask for; what it does not ask for is not simulated and costs nothing.
struct Effects {
  bool fluid = true;              // the lattice Boltzmann fluid at all
  bool free_surface = false;
  std::string rheology = "newtonian";  // newtonian | bingham | power_law | herschel_bulkley
  std::string turbulence = "none";     // none | smagorinsky
  bool particles = false;
  bool rolling_friction = false;
  bool breakage = false;
  std::string fines = "off";           // off | seed | transport
};

struct Obstacle {  // a solid box of cells (e.g. a barrier), its own wall for force records
  std::string name;
  std::array<double, 3> min{}, max{};  // m
};

struct Domain {
  std::array<double, 3> size{};        // m, channel frame: x down the bed, z normal to it
  double dx = 0;                       // m
  std::array<bool, 3> periodic{false, false, false};
  double slope_deg = 0;                // channel angle theta
  double gravity = 9.81;               // m/s^2; g = g (sin theta, 0, -cos theta)
  std::vector<Obstacle> obstacles;
  std::array<double, 3> gravity_vector() const;
  // The world frame (gravity along -z): the channel frame turned about y by the slope; row-major R
  // with world = R channel. Frames (VDB, XDMF) are written in it.
  std::array<double, 9> world_rotation() const;
  std::array<double, 3> to_world(const std::array<double, 3>& channel) const;
};

struct Fluid {
  double density = 1000.0;             // kg/m^3
  double viscosity = 1e-3;             // Pa s (dynamic)
  std::array<double, 3> initial_velocity{0, 0, 0};  // m/s
  std::array<double, 3> lid_velocity{0, 0, 0};      // m/s, velocity of the z_max wall (Couette)
  // With the free surface: the boxes that hold liquid at t = 0 ([[fluid.liquid]] min/max, m);
  // the rest of the domain is gas.
  std::vector<std::array<std::array<double, 3>, 2>> liquid;
  // Plain fluid (no free surface): where the weight of the fluid goes. "in_pressure": gravity along
  // a walled axis is absorbed into the pressure (p' = p - rho g.r; the flow of a closed box is the
  // same, the lattice stays incompressible however tall the box, wall forces exclude the hydrostatic
  // load, and particles get their buoyancy -rho V g directly); along a periodic axis it stays a body
  // force. "body_force": the whole weight as a body force, from a hydrostatic start.
  std::string hydrostatic = "in_pressure";
  double kinematic_viscosity() const { return viscosity / density; }
};

struct Time {
  double end = 0;                      // s
  double dt = 0;                       // s; 0: from max_velocity and lattice_velocity
  double max_velocity = 1.0;           // m/s, expected maximum
  double lattice_velocity = 0.05;      // target u_lb at max_velocity
};

struct Collision {
  std::string model = "trt";           // bgk | trt
  double magic = 3.0 / 16.0;
  std::string precision = "double";    // double | float
};

// The slope-impact channel of the seed's Fig. 2 in the channel frame (DESIGN section 4): bed z = 0,
// side walls y = 0 and y = domain width, back wall x = 0, the release box [0, release_length] held by
// a gate at x = release_length that opens at t = 0, and the barrier, a plane x = barrier_x normal to
// the bed. Used by the DEM walls (and the fluid walls when both run).
struct Channel {
  bool enabled = false;
  double release_length = 0.5, release_height = 0.3;  // m, box of solids
  bool gate = true;
  double barrier_x = 2.0;                               // m from the back wall
};

// One sphere placed by the scene ([[particles.sphere]]), SI, channel frame.
struct Sphere {
  std::array<double, 3> position{}, velocity{}, angular_velocity{};  // m, m/s, rad/s
  double radius = 0;                                                // m
  std::string material;                                             // a name of the materials file
  bool breakable = false;
};

struct ParticleSet {
  std::string materials_file;          // resolved path (data/materials/table1.toml by default)
  std::string packing = "lattice";     // table2 (exact Table 2 counts, settled) | lattice (jittered, no settling)
                                       // | none (only the [[particles.sphere]] entries)
  std::vector<Sphere> spheres;         // [[particles.sphere]], added to the packing
  int table2_case = 1;                 // 1..8 with packing = table2
  double grain_scale = 1.0;            // packing = table2: diameters x k, counts / k^3 (coarse graining; v_fines kept)
  std::string packing_cache;           // resolved directory of cached settled packings ("" = off)
  long n_unbreakable = 0, n_breakable = 0;  // with packing = lattice
  std::uint64_t seed = 1;
  double young_scale = 1.0;            // multiplies Young's moduli (accuracy for time, dem/README.md)
  double dt = 0.0;                     // s; 0: 0.8 x the stable limit
  double expected_impact_speed = 3.0;  // m/s, for the Hertz-time check
  std::string rolling = "epsd2";       // epsd2 | cdt, with effects.rolling_friction
  double crushing_strength = 0.0;      // Pa, with effects.breakage: F_c = sigma_c d^2
  double weibull_modulus = 0.0;        // 0: every particle has sigma_c
  std::string breakage_criterion = "max_normal_force";  // | impact_force | impact_energy (dem/breakage.hpp)
  double impact_f_mat = 0.0;           // impact_energy: Vogel & Peukert's f_Mat [kg/(J m)]
  double impact_xw_min = 0.0;          // impact_energy: x W_m,min [J m/kg]
  double wall_friction = -1.0;         // grain-wall (bed, sides, barrier) Coulomb friction; < 0: the
                                       // mean of the materials' values (Table 1 gives none: 0.7)
  double frame_interval = 0.0;         // s between particle frames; 0: 10 per run
};

struct Output {
  double interval = 0;                 // s between records; 0: 100 records per run
  bool profile = true;                 // write the final velocity profile along z
  bool frames = true;                  // OpenVDB frames of the free surface (liquid + interface voxels)
  double frame_interval = 0;           // s between frames; 0: 10 per run
  double probe_interval = 0;           // s between [[probe]] samples (probes.h5, probes.csv); 0: interval
};

// Run-time checks at every record (issue 9): a tripped one stops the run with where and why.
struct Watchdog {
  double max_mass_drift = 1e-8;        // relative change of the fluid mass
  double max_clamped_share = 0.1;      // share of fluid cells whose tau was clamped
  double max_overlap = 0.25;           // particle overlap / smaller radius (pairs and walls)
};

// [parallel]: which loops run threaded. "by_size": each loop from its size threshold on
// (lbm::ParallelThresholds, dem::Parameters::min_particles_per_thread); "always": every loop, also
// on small scenes, so that a test runs the code paths of the main job (tests/threads).
struct Parallel {
  bool always = false;
  long dem_particles_per_thread = 0;  // > 0: dem::Parameters::min_particles_per_thread (0: its default)
};

// A gauge ([[probe]]), sampled every output.probe_interval into probes.h5 and probes.csv, and at
// every record (output.interval) into the series' probe_* columns.
//   level     liquid column height at (x, y) [m, normal to the bed]: sum of fill over the column (free surface)
//   pressure  gauge pressure in the cell holding the point [Pa]: rho_ref c_s^2 (rho - 1), the
//             atmosphere's 0 with the free surface; the plain core's pressure (less rho g.r with
//             fluid.hydrostatic = "in_pressure")
//   velocity  fluid velocity in that cell [m/s, channel frame, 3 columns]
//   fines     fines volume fraction v in that cell (effects.fines)
//             with `patch` [m, 3]: the mean over the cells whose centres lie in the box of that size
//             centred at the point (gas cells count 0): the mean load on a wall patch
struct Probe {
  std::string name, kind;
  std::array<double, 3> position{};    // m, channel frame (level: z not used)
  std::array<double, 3> patch{};       // m, pressure only; 0: the one cell holding the point
};

struct Scene {
  std::string file, name, description;
  std::vector<Probe> probes;           // [[probe]]
  Domain domain;
  Fluid fluid;
  Time time;
  Collision collision;
  Effects effects;
  RheologySI rheology;                 // [rheology] and [turbulence], SI (coupling/scene_rheology.hpp)
  FreeSurfaceOptions free_surface;     // [free_surface] (coupling/scene_free_surface.hpp)
  Channel channel;
  ParticleSet particles;
  Output output;
  Watchdog watchdog;
  CouplingSI coupling;                 // [coupling] and [fines] (coupling/scene_coupling.hpp)
  CheckpointOptions checkpoint;        // [checkpoint] (coupling/scene_checkpoint.hpp)
  Parallel parallel;                   // [parallel]
  std::array<int, 3> cells() const;    // lattice cells along x, y, z
};

// Loads and validates a scene file; throws SceneError naming file, key, value and what is accepted.
Scene load_scene(const std::string& path);
Scene parse_scene(const SceneReader& reader);

// Refuses scenes whose estimated memory (coupling/scene_memory.hpp) exceeds max_bytes, before
// anything is allocated; the SceneError names the memory needed and `limit` (what max_bytes is).
void check_size(const Scene& s, double max_bytes, const std::string& limit = "allowed");

}  // namespace scene
