#pragma once
// Scene keys of the fluid-particle coupling and of the fines exchange (DESIGN 7, 8; issue 6),
// read through the validated reader (coupling/scene_reader.hpp). The effects themselves are the
// lead's keys: effects.particles (with effects.fluid: coupling on), effects.fines.
//
//   [coupling]   subcells      integer in [1, 16], default 5   sub-cells per axis in a boundary cell
//                coverage_snap number in [0, 0.5] [cells], default 0 (the exact path): sphere centres
//                              rounded to multiples of it for the overlaps, which a sphere then
//                              reuses while its rounded centre stays (coupling/psm/psm_coupler.hpp)
//                keep_geometry boolean, default true (coverage_snap > 0 only): a build in which every
//                              sphere keeps its rounded centre keeps the last build's cells and
//                              fractions, the same bits (false: every build the full one; A/B runs)
//                drag          "resolved" (default: B = E, the partially saturated cells' own drag) |
//                              "di_felice": spheres below resolved_diameter take Di Felice's (1994)
//                              drag through the solid term (coupling/psm/drag_closure.hpp, docs/psm.md)
//                resolved_diameter  number > 0 [cells], default 8 (di_felice only)
//                dem_substeps  integer in [0, 100000], default 0: DEM steps per fluid step, 0 = from
//                              the two time steps (ceil(dt_fluid / dt_dem_max))
//                dem_dt_max    number > 0 [s], optional: caps the DEM step (default: the DEM's own
//                              Rayleigh/Hertz limit)
//                displacement  boolean, default true (free surface only; an error otherwise): the
//                              particles displace the water, whose volume is conserved
//                              (coupling/water_volume.hpp); false: the lattice liquid keeps its mass
//                              and the particles are porous to the surface (before session 13)
//   [fines]      (only with effects.fines = "seed" | "transport"; an error otherwise)
//                density       number > 0 [kg/m^3], default: the breakable material's density
//                              (rho_s of Eq. 2)
//                seed_block    integer in [1, 64], default 4 (seed only): side, in lattice cells, of
//                              the coarse blocks whose fluid cells "contain particles" (docs/fines.md)
//                transport_interval  integer in [1, 16], default 1 (transport only): fluid steps per
//                              transport step, each moving k steps' flux (1: the exact path;
//                              docs/fines.md measures the error of k > 1)
//                rheology      "viscosity" (default: Eq. 3 multiplies the whole apparent viscosity) |
//                              "viscosity_and_yield" (Eq. 3 on the consistency, and a yield stress of
//                              the fines fraction from a published correlation, issue 21)
//                yield_correlation  file of correlation samples, default
//                              "data/materials/obrien_julien_1988.toml" (viscosity_and_yield only)
//                sample        name of the sample in that file, default "aspen_pit_1"
//                viscosity_cap number > 0 [Pa s], default 100 x [fluid] viscosity: the cap of the
//                              apparent viscosity when a Newtonian fluid gains the fines' yield stress
#include <optional>
#include <string>

#include "coupling/scene_reader.hpp"

namespace coupling {
struct CouplingParams;
}  // namespace coupling

namespace scene {

struct CouplingSI {
  int subcells = 5;
  double coverage_snap = 0.0;  // cells, 0 = the exact path
  bool keep_geometry = true;   // with the snap: a deposit at rest keeps the last build's geometry (exact)
  std::string drag = "resolved";   // "resolved" | "di_felice" (coupling/psm/drag_closure.hpp)
  double resolved_diameter = 8.0;  // cells: di_felice for the spheres below it
  int dem_substeps = 0;
  double dem_dt_max = 0.0;  // s, 0 = DEM limit
  bool displacement = false;  // free surface: true unless the scene says false
  std::string fines = "off";
  double fines_density = 0.0;  // kg/m^3, 0 = the breakable material's
  int seed_block = 4;
  int transport_interval = 1;
  std::string fines_rheology = "viscosity";  // viscosity | viscosity_and_yield
  std::string yield_correlation = "data/materials/obrien_julien_1988.toml";  // as written in the scene
  std::string yield_sample = "aspen_pit_1";
  double viscosity_cap = 0.0;  // Pa s, 0 = 100 x the fluid's viscosity
  double yield_alpha1 = 0.0, yield_beta1 = 0.0, yield_v_max = 1.0;  // the sample's tau_y law (set by the scene loader from the file)
};

// `fines_mode` is effects.fines (validated by the lead's loader; re-checked here), `free_surface`
// effects.free_surface. Calls finish() on both tables. Throws SceneError naming the key, the value
// and what is accepted.
CouplingSI read_coupling(const std::optional<Table>& coupling, const std::optional<Table>& fines,
                         const std::string& fines_mode, bool free_surface = false);

// Lattice/driver parameters from the SI keys. `rho_fluid` [kg/m^3] is the scene fluid's density,
// `rho_breakable` the breakable material's (used when [fines] density is not given).
// viscosity [Pa s]: the liquid's (the drag closure's mu_f)
coupling::CouplingParams coupling_params(const CouplingSI& s, double rho_fluid, double rho_breakable,
                                         double viscosity = 1e-3);

}  // namespace scene
