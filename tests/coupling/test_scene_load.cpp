// Scenes shipped in data/scenes load, and their values arrive in SI as written.
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/scene.hpp"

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
