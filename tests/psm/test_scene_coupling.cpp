// Scene keys of the coupling and fines (coupling/scene_coupling.hpp): defaults, values, errors.
#include <gtest/gtest.h>

#include "coupling/coupled_step.hpp"
#include "coupling/scene_coupling.hpp"

using scene::SceneReader;

TEST(PsmScene, DefaultsValuesAndErrors) {
  {
    const auto r = SceneReader::from_string("[coupling]\nsubcells = 4\ndem_substeps = 12\ncoverage_snap = 0.0625\n[fines]\nseed_block = 6\n");
    const auto s = scene::read_coupling(r.root().optional_table("coupling"), r.root().optional_table("fines"), "seed");
    EXPECT_EQ(s.subcells, 4);
    EXPECT_EQ(s.coverage_snap, 0.0625);
    EXPECT_EQ(scene::coupling_params(s, 1000.0, 2000.0).psm.snap, 0.0625);
    EXPECT_TRUE(scene::coupling_params(s, 1000.0, 2000.0).psm.keep_geometry);  // the default with the snap
    EXPECT_EQ(s.dem_substeps, 12);
    EXPECT_EQ(s.seed_block, 6);
    const auto p = scene::coupling_params(s, 1000.0, 2000.0);
    EXPECT_EQ(p.fines.mode, coupling::fines::Mode::seed);
    EXPECT_EQ(p.fines.rho_s, 2000.0);
  }
  {
    const auto r = SceneReader::from_string("");
    const auto s = scene::read_coupling(std::nullopt, std::nullopt, "off");
    EXPECT_EQ(s.subcells, 5);
    EXPECT_EQ(s.coverage_snap, 0.0);  // the exact path
    EXPECT_EQ(s.dem_substeps, 0);
    (void)r;
  }
  auto fails = [](const std::string& toml, const std::string& mode, const std::string& what) {
    const auto r = SceneReader::from_string(toml);
    try {
      scene::read_coupling(r.root().optional_table("coupling"), r.root().optional_table("fines"), mode);
    } catch (const scene::SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted: " << toml;
  };
  fails("[coupling]\nsubcells = 0\n", "off", "subcells");
  fails("[coupling]\ncoverage_snap = 0.75\n", "off", "coverage_snap");
  fails("[coupling]\ncoverage_snap = -0.1\n", "off", "coverage_snap");
  fails("[coupling]\nkeep_geometry = false\n", "off", "keep_geometry");  // without the snap
  fails("[coupling]\ncoverage_snap = 0.0625\nkeep_geometry = 1\n", "off", "keep_geometry");
  {
    const auto r = SceneReader::from_string("[coupling]\ncoverage_snap = 0.0625\nkeep_geometry = false\n");
    const auto s = scene::read_coupling(r.root().optional_table("coupling"), std::nullopt, "off");
    EXPECT_FALSE(scene::coupling_params(s, 1000.0, 2000.0).psm.keep_geometry);
  }
  fails("[coupling]\nsubsteps = 3\n", "off", "substeps");          // unknown key
  fails("[fines]\ndensity = 2000.0\n", "off", "fines");            // table without the effect
  fails("[fines]\nseed_block = 3\n", "transport", "seed_block");   // seed-only key
  fails("[fines]\ndensity = -1.0\n", "seed", "density");
  fails("[fines]\ntransport_interval = 2\n", "seed", "transport_interval");  // transport-only key
  fails("[fines]\ntransport_interval = 0\n", "transport", "transport_interval");
  fails("[fines]\ntransport_interval = 17\n", "transport", "transport_interval");
  {
    const auto r = SceneReader::from_string("[fines]\ntransport_interval = 4\n");
    const auto s = scene::read_coupling(std::nullopt, r.root().optional_table("fines"), "transport");
    EXPECT_EQ(scene::coupling_params(s, 1000.0, 2000.0).fines.transport_interval, 4);
    EXPECT_EQ(scene::coupling_params(scene::read_coupling(std::nullopt, std::nullopt, "transport"), 1000.0, 2000.0)
                  .fines.transport_interval, 1);  // the exact path by default
  }
}

// The drag of unresolved spheres (coupling/psm/drag_closure.hpp): resolved by default, di_felice with
// its resolved_diameter, and the liquid's viscosity passed through; bad values refused by key.
TEST(PsmScene, DragClosureKeys) {
  const auto def = scene::coupling_params(scene::read_coupling(std::nullopt, std::nullopt, "off"), 1000.0, 2000.0);
  EXPECT_EQ(def.psm.drag.model, coupling::psm::DragModel::resolved);
  EXPECT_FALSE(def.psm.drag.active());
  const auto r = SceneReader::from_string("[coupling]\ndrag = \"di_felice\"\nresolved_diameter = 6.0\n");
  const auto s = scene::read_coupling(r.root().optional_table("coupling"), std::nullopt, "off");
  const auto p = scene::coupling_params(s, 1000.0, 2000.0, 2.5e-3);
  EXPECT_EQ(p.psm.drag.model, coupling::psm::DragModel::di_felice);
  EXPECT_EQ(p.psm.drag.resolved_diameter, 6.0);
  EXPECT_EQ(p.psm.viscosity, 2.5e-3);
  auto fails = [](const std::string& toml, const std::string& what) {
    const auto t = SceneReader::from_string(toml);
    try {
      scene::read_coupling(t.root().optional_table("coupling"), std::nullopt, "off");
    } catch (const scene::SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted: " << toml;
  };
  fails("[coupling]\ndrag = \"ergun\"\n", "drag");
  fails("[coupling]\nresolved_diameter = 6.0\n", "resolved_diameter");  // a key of di_felice only
  fails("[coupling]\ndrag = \"di_felice\"\nresolved_diameter = 0.0\n", "resolved_diameter");
}

// Displacement: on by default with the free surface, off by the scene's word, refused without a surface.
TEST(PsmScene, DisplacementOnTheFreeSurfaceOnly) {
  EXPECT_TRUE(scene::coupling_params(scene::read_coupling(std::nullopt, std::nullopt, "off", true), 1000.0, 2000.0).displacement);
  EXPECT_FALSE(scene::coupling_params(scene::read_coupling(std::nullopt, std::nullopt, "off", false), 1000.0, 2000.0).displacement);
  const auto off = SceneReader::from_string("[coupling]\ndisplacement = false\n");
  EXPECT_FALSE(scene::read_coupling(off.root().optional_table("coupling"), std::nullopt, "off", true).displacement);
  const auto on = SceneReader::from_string("[coupling]\ndisplacement = true\n");
  try {
    scene::read_coupling(on.root().optional_table("coupling"), std::nullopt, "off", false);
    ADD_FAILURE() << "displacement accepted without a free surface";
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("displacement"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("free surface"), std::string::npos) << e.what();
  }
  const auto bad = SceneReader::from_string("[coupling]\ndisplacement = 1\n");
  EXPECT_THROW(scene::read_coupling(bad.root().optional_table("coupling"), std::nullopt, "off", true), scene::SceneError);
}

// Sub-cycling: n from the two time steps, or fixed by the scene.
TEST(PsmScene, SubstepsFromTheTwoTimeSteps) {
  EXPECT_EQ(coupling::dem_substeps(5e-6, 5e-7, 0), 10);   // the paper's Table 1 pair
  EXPECT_EQ(coupling::dem_substeps(5e-6, 4.9e-7, 0), 11);
  EXPECT_EQ(coupling::dem_substeps(5e-6, 1e-5, 0), 1);
  EXPECT_EQ(coupling::dem_substeps(5e-6, 5e-7, 3), 3);
}
