// Scene keys of checkpoints and of the overlap watchdog (docs/scene_schema.md): defaults, values
// read, and refusals that name the file, the key and what is accepted.
#include <gtest/gtest.h>

#include <string>

#include "coupling/scene.hpp"

namespace {

const std::string kBase =
    "[scene]\nname = \"c\"\n[domain]\nsize = [0.01, 0.01, 0.01]\ndx = 0.001\n"
    "[fluid]\nviscosity = 1e-3\n[time]\nend = 0.1\n";

scene::Scene parse(const std::string& extra) {
  return scene::parse_scene(scene::SceneReader::from_string(kBase + extra, "ck.toml"));
}

std::string refusal(const std::string& extra) {
  try {
    parse(extra);
  } catch (const scene::SceneError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CheckpointScene, DefaultsAndValues) {
  const auto none = parse("");
  EXPECT_FALSE(none.checkpoint.enabled());
  EXPECT_EQ(none.checkpoint.keep, 2);
  EXPECT_EQ(none.watchdog.max_overlap, 0.25);
  const auto s = parse("[checkpoint]\ninterval = 0.02\nwall_interval = 600\nkeep = 3\n[watchdog]\nmax_overlap = 0.1\n");
  EXPECT_TRUE(s.checkpoint.enabled());
  EXPECT_EQ(s.checkpoint.interval, 0.02);
  EXPECT_EQ(s.checkpoint.wall_interval, 600.0);
  EXPECT_EQ(s.checkpoint.keep, 3);
  EXPECT_EQ(s.watchdog.max_overlap, 0.1);
}

TEST(CheckpointScene, RefusalsNameTheKey) {
  const auto empty = refusal("[checkpoint]\n");
  EXPECT_NE(empty.find("ck.toml"), std::string::npos) << empty;
  EXPECT_NE(empty.find("checkpoint.interval"), std::string::npos) << empty;
  EXPECT_NE(refusal("[checkpoint]\ninterval = -1\n").find("checkpoint.interval"), std::string::npos);
  EXPECT_NE(refusal("[checkpoint]\ninterval = 1\nkeep = 0\n").find("checkpoint.keep"), std::string::npos);
  EXPECT_NE(refusal("[checkpoint]\ninterval = 1\nevery = 3\n").find("every"), std::string::npos);  // unknown key
  EXPECT_NE(refusal("[checkpoint]\nwall_interval = \"1h\"\n").find("checkpoint.wall_interval"), std::string::npos);
  EXPECT_NE(refusal("[watchdog]\nmax_overlap = 2\n").find("watchdog.max_overlap"), std::string::npos);
}
