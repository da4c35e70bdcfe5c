// Effect combinations `simulate` cannot assemble are refused before anything is written (issue 20,
// item 3): exit 2, a message naming the key and saying why, and no output directory. One row per
// refusal branch: the assembly refusals of coupling/simulation.cpp and coupling/free_surface_run.cpp
// (fines that give a yield stress to a power law, or to the plain core that holds none) and the effect
// combinations the scene loader refuses (coupling/scene.cpp: effects that need another effect, and
// tables given for an effect that is off).
#include <gtest/gtest.h>

#include "simulate_runs.hpp"

using namespace resume_test;

namespace {

// A small water dam break on the free surface (as in test_resume.cpp).
std::string free_surface_scene() {
  return "[scene]\nname = \"refusal\"\n[domain]\nsize = [0.8, 0.1, 0.4]\ndx = 0.02\nslope_deg = 35.0\n"
         "[effects]\nfluid = true\nfree_surface = true\nturbulence = \"smagorinsky\"\n"
         "[fluid]\ndensity = 1000.0\nviscosity = 1.0e-3\n[[fluid.liquid]]\nmin = [0.0, 0.0, 0.0]\nmax = [0.3, 0.1, 0.2]\n"
         "[time]\nend = 0.1\nmax_velocity = 6.0\nlattice_velocity = 0.1\n";
}

// The dry granular collapse with 400 spheres (valid alone).
std::string dem_scene() {
  std::string t = slurp(fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/granular_collapse.toml");
  replace(t, "n_unbreakable = 3000", "n_unbreakable = 400");
  replace(t, "data/materials/table1.toml", std::string(DEBRIS_SOURCE_DIR) + "/data/materials/table1.toml");
  return t;
}

// The miniature coupled scene (valid alone), its level gauge a velocity gauge (a level needs the
// free surface, which some refusals below switch off: the refusal tested must be the first one).
std::string coupled_scene() {
  std::string t = slurp(fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/slope_impact_mini.toml");
  replace(t, "data/materials/table1.toml", std::string(DEBRIS_SOURCE_DIR) + "/data/materials/table1.toml");
  replace(t, "kind = \"level\"\nposition = [0.4, 0.06, 0.0]", "kind = \"velocity\"\nposition = [0.4, 0.06, 0.05]");
  return t;
}

std::string with(std::string t, const std::string& a, const std::string& b) {
  replace(t, a, b);
  return t;
}

struct Refusal {
  const char* name;
  std::string scene;
  std::vector<std::string> says;  // substrings the message must hold
};

std::vector<Refusal> refusals() {
  const std::string fs_scene = free_surface_scene(), dem = dem_scene(), mini = coupled_scene();
  const std::string fines_yield = "[fines]\nrheology = \"viscosity_and_yield\"\nyield_correlation = \"" + std::string(DEBRIS_SOURCE_DIR) +
                                  "/data/materials/obrien_julien_1988.toml\"\n";
  const std::string no_liquid = "[[fluid.liquid]]\nmin = [0.0, 0.0, 0.0]\nmax = [0.2, 0.12, 0.12]\n";
  return {
      // coupling/simulation.cpp: assembly refusals
      {"fines_yield_with_power_law",
       with(mini, "fines = \"transport\"\n", "fines = \"transport\"\nrheology = \"power_law\"\n") +
           "[rheology]\nconsistency = 0.01\nflow_index = 0.8\n" + fines_yield,
       {"fines.rheology = \"viscosity_and_yield\"", "power_law\" has none"}},
      {"float_free_surface_with_a_law",
       with(fs_scene, "free_surface = true\n", "free_surface = true\nrheology = \"bingham\"\n") +
           "[collision]\nprecision = \"float\"\n[rheology]\nyield_stress = 20.0\nplastic_viscosity = 1.0\n",
       {"collision.precision = \"float\"", "set collision.precision = \"double\""}},
      {"fines_yield_without_free_surface",
       with(with(mini, "free_surface = true\n", "free_surface = false\n"), no_liquid, "") + fines_yield,
       {"key 'fines.rheology'", "without effects.free_surface", "is not available"}},
      {"hydrostatic_with_free_surface", with(fs_scene, "viscosity = 1.0e-3\n", "viscosity = 1.0e-3\nhydrostatic = \"body_force\"\n"),
       {"key 'fluid.hydrostatic'", "plain fluid"}},
      // coupling/scene.cpp: effects that need another effect
      {"rolling_friction_without_particles", with(fs_scene, "free_surface = true\n", "free_surface = true\nrolling_friction = true\n"),
       {"key 'effects.rolling_friction'", "needs particles = true"}},
      {"breakage_without_particles", with(fs_scene, "free_surface = true\n", "free_surface = true\nbreakage = true\n"),
       {"key 'effects.breakage'", "needs particles = true"}},
      {"fines_without_breakage", with(mini, "breakage = true\n", "breakage = false\n"),
       {"key 'effects.fines'", "needs breakage = true and fluid = true"}},
      {"fines_without_fluid", with(dem, "rolling_friction = true\n", "rolling_friction = true\nbreakage = true\nfines = \"seed\"\n"),
       {"key 'effects.fines'", "needs breakage = true and fluid = true"}},
      {"free_surface_without_fluid", with(dem, "fluid = false\n", "fluid = false\nfree_surface = true\n"),
       {"key 'effects.free_surface'", "needs fluid = true"}},
      {"neither_fluid_nor_particles", with(dem, "particles = true\nrolling_friction = true\n", "particles = false\n"),
       {"key 'effects.fluid'", "simulates nothing"}},
      // coupling/scene.cpp: tables of an effect that is off
      {"liquid_boxes_without_free_surface",
       with(fs_scene, "free_surface = true\n", "free_surface = false\n"),
       {"key 'fluid.liquid'", "need effects.free_surface = true"}},
      {"free_surface_table_without_free_surface",
       with(with(mini, "free_surface = true\n", "free_surface = false\n"), no_liquid, "") + "[free_surface]\nhysteresis = 1e-3\n",
       {"key 'free_surface'", "given, but effects.free_surface = false"}},
      {"fluid_table_without_fluid", dem + "\n[fluid]\ndensity = 1000.0\nviscosity = 1.0e-3\n",
       {"key 'fluid'", "given, but effects.fluid = false"}},
      {"particles_table_without_particles", fs_scene + "[particles]\nn_unbreakable = 10\n",
       {"key 'particles'", "given, but effects.particles = false"}},
      {"coupling_table_without_coupling", dem + "\n[coupling]\nsubcells = 3\n",
       {"key 'coupling'", "does not couple a fluid with particles"}},
      // breakage by impact energy (dem/breakage.hpp): its material constant is required, and
      // the force criteria refuse its keys
      {"impact_energy_without_f_mat",
       with(mini, "crushing_strength = 1.0e4\n", "breakage_criterion = \"impact_energy\"\n"),
       {"key 'particles.impact_f_mat'", "missing"}},
      {"impact_f_mat_with_a_force_criterion",
       with(mini, "crushing_strength = 1.0e4\n", "crushing_strength = 1.0e4\nimpact_f_mat = 10.0\n"),
       {"particles.impact_f_mat", "unknown key"}},
      {"particles_without_channel", with(dem, "[channel]", "[unused_channel]"),
       {"key 'channel'", "particles need the [channel] geometry", "packing = \"lattice\""}},
  };
}

}  // namespace

TEST(Refusals, EveryUnassemblableCombinationExitsTwoSaysWhyAndWritesNothing) {
  const auto dir = fresh_dir("refusals");
  for (const auto& r : refusals()) {
    SCOPED_TRACE(r.name);
    const fs::path scene = dir / (std::string(r.name) + ".toml"), out = dir / r.name, log = dir / (std::string(r.name) + ".log");
    std::ofstream(scene) << r.scene;
    EXPECT_EQ(run({"--scene", scene.string(), "--out", out.string(), "--no-plots"}, log), 2) << slurp(log);
    const std::string text = slurp(log);
    EXPECT_NE(text.find("simulate: error: " + scene.string()), std::string::npos) << text;
    for (const auto& s : r.says) EXPECT_NE(text.find(s), std::string::npos) << "'" << s << "' missing in: " << text;
    EXPECT_FALSE(fs::exists(out)) << "a refused scene wrote " << out;
  }
  fs::remove_all(dir);
}

// The base scenes of the table are valid: each refusal is due to the one change its row makes.
// (Loads only: the Simulation is not stepped; the coupled one packs its spheres, ~1 s.)
TEST(Refusals, BaseScenesAreAccepted) {
  const auto dir = fresh_dir("refusal_bases");
  const std::vector<std::pair<std::string, std::string>> bases = {
      {"fs", free_surface_scene()}, {"dem", dem_scene()}, {"mini", coupled_scene()}};
  for (const auto& [name, text] : bases) {
    SCOPED_TRACE(name);
    std::ofstream(dir / (name + ".toml")) << text;
    // --stop-at at t = 0: builds the run and stops before the first step (exit 130)
    const fs::path log = dir / (name + ".log");
    EXPECT_EQ(run({"--scene", (dir / (name + ".toml")).string(), "--out", (dir / name).string(), "--no-plots", "--stop-at",
                   "1e-9"},
                  log),
              130)
        << slurp(log);
  }
  fs::remove_all(dir);
}
