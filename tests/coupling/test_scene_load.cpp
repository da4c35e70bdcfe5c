// Scenes shipped in data/scenes load, and their values arrive in SI as written.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "coupling/dem_setup.hpp"
#include "coupling/scene.hpp"
#include "dem/material.hpp"

TEST(SceneLoad, DemoSceneValues) {
  const auto s = scene::load_scene(std::string(DEBRIS_SOURCE_DIR) + "/data/scenes/demo_inclined_channel.toml");
  EXPECT_EQ(s.name, "demo_inclined_channel");
  EXPECT_DOUBLE_EQ(s.domain.dx, 0.00125);
  EXPECT_EQ(s.cells()[2], 40);
  EXPECT_TRUE(s.domain.periodic[0]);
  EXPECT_FALSE(s.domain.periodic[2]);
  EXPECT_DOUBLE_EQ(s.fluid.viscosity, 1.0);
  const auto g = s.domain.gravity_vector();  // channel frame: g (sin th, 0, -cos th)
  EXPECT_NEAR(g[0], 9.81 * std::sin(10.0 * M_PI / 180.0), 1e-12);
  EXPECT_NEAR(g[2], -9.81 * std::cos(10.0 * M_PI / 180.0), 1e-12);
  EXPECT_FALSE(s.effects.free_surface);
  EXPECT_EQ(s.effects.fines, "off");
}

// The seed study's scene: Table 2 packing with the shipped packing cache, grain scale 1 (the
// paper's grains) unless asked; a grain scale outside [1, 4] names the key and the range.
TEST(SceneLoad, SlopeImpactScenePackingKeys) {
  const std::string path = std::string(DEBRIS_SOURCE_DIR) + "/data/scenes/slope_impact.toml";
  const auto s = scene::load_scene(path);
  EXPECT_EQ(s.particles.packing, "table2");
  EXPECT_EQ(s.particles.table2_case, 6);
  EXPECT_DOUBLE_EQ(s.particles.grain_scale, 1.0);
  EXPECT_NE(s.particles.packing_cache.find("data/packings"), std::string::npos) << s.particles.packing_cache;
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::string t = text.str();
  const std::string key = "case = 6";
  const auto p = t.find(key);
  ASSERT_NE(p, std::string::npos);
  t.insert(p + key.size(), "\ngrain_scale = 0.5\npacking_cache = \"\"");
  try {
    scene::parse_scene(scene::SceneReader::from_string(t, "bad.toml"));
    FAIL() << "grain_scale = 0.5 accepted";
  } catch (const scene::SceneError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("grain_scale"), std::string::npos) << m;
    EXPECT_NE(m.find("0.5"), std::string::npos) << m;
  }
  t.replace(t.find("grain_scale = 0.5"), 17, "grain_scale = 2.0");
  const auto g = scene::parse_scene(scene::SceneReader::from_string(t, "ok.toml"));
  EXPECT_DOUBLE_EQ(g.particles.grain_scale, 2.0);
  EXPECT_TRUE(g.particles.packing_cache.empty());
}

// particles.wall_friction sets the grain-wall Coulomb friction of both grain materials (the bed,
// the side walls and the barrier share the wall material); grain-grain pairs keep Table 1's 0.7.
TEST(SceneLoad, WallFrictionSetsTheGrainWallPairsOnly) {
  const std::string path = std::string(DEBRIS_SOURCE_DIR) + "/data/scenes/granular_collapse.toml";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::string t = text.str();
  const std::string key = "n_unbreakable = 3000";
  ASSERT_NE(t.find(key), std::string::npos);
  t.replace(t.find(key), key.size(), "n_unbreakable = 50\nwall_friction = 0.3");
  const std::string mats = "data/materials/table1.toml";
  t.replace(t.find(mats), mats.size(), std::string(DEBRIS_SOURCE_DIR) + "/" + mats);
  const auto s = scene::parse_scene(scene::SceneReader::from_string(t, "wf.toml"));
  EXPECT_DOUBLE_EQ(s.particles.wall_friction, 0.3);
  const auto d = coupling::build_dem(s);
  const auto m = dem::load_materials(std::string(DEBRIS_SOURCE_DIR) + "/" + mats);
  const int U = int(dem::material_index(m, "unbreakable")), B = int(dem::material_index(m, "breakable")),
            W = int(dem::material_index(m, "wall"));
  EXPECT_DOUBLE_EQ(d.system->pairs()(U, W).friction, 0.3);
  EXPECT_DOUBLE_EQ(d.system->pairs()(B, W).friction, 0.3);
  EXPECT_DOUBLE_EQ(d.system->pairs()(U, U).friction, 0.7);
  EXPECT_DOUBLE_EQ(d.system->pairs()(U, B).friction, 0.7);
  EXPECT_DOUBLE_EQ(d.system->pairs()(U, W).restitution, 0.7);  // the rest of the pair as it was
  t.replace(t.find("wall_friction = 0.3"), 19, "wall_friction = 2.5");
  EXPECT_THROW(scene::parse_scene(scene::SceneReader::from_string(t, "wf.toml")), scene::SceneError);
}
