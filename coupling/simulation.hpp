#pragma once
// The Simulation a scene assembles (DESIGN sections 2, 3, 8): it owns the unit converter and the
// solvers the scene enables, advances them, and offers records in SI units. Apps only drive it.
#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "coupling/coupled_step.hpp"
#include "coupling/scene.hpp"
#include "coupling/watchdog_error.hpp"
#include "dem/dem_system.hpp"
#include "lbm/units.hpp"

namespace io {
class StateWriter;
class StateReader;
}  // namespace io

namespace coupling {

class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Record {
  double time = 0;                       // s
  double kinetic_energy = 0;             // J
  double mean_velocity_x = 0;            // m/s, over fluid cells
  double max_speed = 0;                  // m/s
  std::array<double, 3> max_speed_at{};  // m: the centre of the fastest cell (channel frame)
  double max_speed_fill = 1;             // fill of the fastest cell (free surface; 1 for a plain fluid)
  double speed_limited = 0;              // interface cells brought down to free_surface.interface_max_speed so far
  double mass_error = 0;                 // relative to the initial fluid mass
  double tau_capped = 0, tau_clamped = 0;  // rheology: cells at the viscosity cap / with tau clamped
  std::vector<std::array<double, 3>> wall_forces;  // N, fluid on each wall, this step (alternates step by step: see below)
  // N s, the momentum the fluid gave each wall since t = 0 (summed every step): the mean fluid force
  // over a record interval is the difference of two over the interval's length. Use it for loads:
  // a single step's force carries a period-2 oscillation (lbm/free_surface/free_surface_solver.hpp,
  // track_wall_impulse) that a record every n-th step turns into a bias.
  std::vector<std::array<double, 3>> wall_impulses;
  // Particles (when enabled): solid load on each DEM wall, counts, front
  std::vector<std::array<double, 3>> solid_wall_forces;  // N
  std::vector<std::array<double, 3>> solid_wall_impulses;  // N s, time integral of the above since t = 0
  double kinetic_energy_solid = 0;       // J
  double particles = 0, broken = 0;
  double broken_volume = 0, solid_volume = 0;  // m^3
  double front_x = 0;                    // m, largest particle x (the granular front)
  double front_x_bulk = 0;               // m, 90th percentile of particle x (the bulk's front: not
                                         // set by the few spheres that run ahead)
  double front_x_liquid = 0;             // m, free surface: farthest cell centre with fill >= 1/2
  double water_volume = 0;               // m^3, free surface: the water (coupling/water_volume.hpp; the
                                         // lattice liquid less the solids in it), lattice mass x dx^3
  // Fines (coupled free surface with effects.fines): volume in the fluid, mean/max v over the cells
  // holding fines, and their count
  double fines_volume = 0, fines_mean_v = 0, fines_max_v = 0, fines_cells = 0;
  double fines_mean_yield = 0;          // Pa, mean yield stress over the cells holding fines (per-cell yield laws)
  std::vector<double> probes;           // the scene's [[probe]] values, in Simulation::probe_columns() order
};

struct ProbeColumn {                     // one column of the probes: probe_<name>_<quantity>
  std::string name, unit, description;
};

struct ParticleFrame {                   // one snapshot of the particles, SI
  std::vector<double> x, y, z, radius, vx, vy, vz, type;  // type: 0 unbreakable, 1 breakable
};

// Liquid and interface cells of a free-surface run (every fluid cell of a plain one, fill 1), SI,
// voxel (i,j,k) centred at origin + dx (i,j,k).
struct FluidFrame {
  double dx = 0;
  std::array<double, 3> origin{};
  std::vector<std::array<int, 3>> ijk;
  std::vector<float> fill, density;            // -, kg/m^3 (rho_f of the cell, with its fines)
  std::vector<float> pressure;                 // Pa, gauge (the atmosphere 0), as a pressure probe reads it
  std::vector<float> fines, solid;             // fines fraction v, PSM solid fraction E (coupled runs only)
  std::vector<std::array<float, 3>> velocity;  // m/s
};

struct Profile {
  std::vector<double> z, u_x;            // m, m/s: u_x averaged over x and y at each z
};

class Simulation {
 public:
  explicit Simulation(const scene::Scene& s);  // throws SimulationError, lbm::UnitsError
  ~Simulation();

  const scene::Scene& scene() const { return scene_; }
  const lbm::UnitConverter& units() const { return *units_; }
  const lbm::StabilityReport& stability() const { return stability_; }
  std::string relaxation() const;        // the fluid's relaxation provider, one line ("" without fluid)
  const std::vector<std::string>& wall_names() const { return wall_names_; }          // fluid walls
  const std::vector<std::string>& solid_wall_names() const { return solid_wall_names_; }  // DEM walls
  bool has_fluid() const { return bool(fluid_); }
  bool has_particles() const { return bool(dem_); }
  const dem::System* dem_system() const { return dem_.get(); }  // nullptr without particles
  const std::string& packing_report() const { return packing_report_; }
  double dem_dt() const { return dem_dt_; }
  long total_steps() const { return total_steps_; }
  long steps_done() const;
  double time() const;
  std::size_t cells() const;            // fluid cells (or particles, DEM-only) updated per step
  std::size_t memory_bytes() const;

  void step();
  Record record() const;                 // also runs the watchdog (throws WatchdogError)
  // Sums the impulse (Record::wall_impulses) of the named walls only, the others read 0: a pass over
  // fewer cells per step (free surface; the plain core sums every wall at no cost). Before the first
  // step, and the same before a restore as before the save. Unknown names: SimulationError.
  void track_wall_impulse(const std::vector<std::string>& walls);
  std::vector<ProbeColumn> probe_columns() const;  // the columns of Record::probes
  std::vector<double> probe_values() const;        // Record::probes alone (no watchdog, no global sums)
  // Checkpoints (issue 9, coupling/checkpoint.hpp): the whole state of the enabled solvers; restore
  // into a Simulation built from the same scene, which then continues bit for bit.
  void save_state(io::StateWriter& w) const;
  void restore_state(const io::StateReader& r);
  struct FluidRun;                       // the fluid solver behind a plain interface (one call per step)
  Profile profile() const;
  ParticleFrame particle_frame() const;
  bool has_free_surface() const { return scene_.effects.free_surface && fluid_; }
  // Flow depth [m] at the channel position x (normal to the bed, mean over the width): the
  // liquid's (sum of fill over the column, free surface only) and the particles' (top of the
  // highest 10% of the spheres within half a coarse diameter of x); 0 where there is none.
  struct Depth {
    double liquid = 0, granular = 0;
    double mixture() const { return liquid > granular ? liquid : granular; }
  };
  Depth flow_depth(double x) const;
  bool couples_particles() const;         // fluid and particles coupled (PSM)
  StageTimes stage_times() const;         // wall time per stage of the coupled step
  FluidFrame fluid_frame() const;        // liquid + interface cells (free surface), every fluid cell (plain); empty without fluid

 private:
  template <class T>
  struct FluidRunT;
  scene::Scene scene_;
  std::unique_ptr<lbm::UnitConverter> units_;
  lbm::StabilityReport stability_;
  std::vector<std::string> wall_names_;
  std::unique_ptr<FluidRun> fluid_;
  std::unique_ptr<dem::System> dem_;
  std::vector<std::string> solid_wall_names_;
  std::string packing_report_;
  double dem_dt_ = 0;
  long dem_steps_ = 0;
  long total_steps_ = 0;
  double mass0_ = 0;
};

}  // namespace coupling
