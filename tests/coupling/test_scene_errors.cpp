// Malformed scenes: each is rejected with a message naming the file, the key, the value found
// and what is accepted (DESIGN section 8).
#include <gtest/gtest.h>

#include <string>

#include "coupling/scene.hpp"

namespace {

const std::string kValid = R"(
[scene]
name = "t"
[domain]
size = [0.04, 0.02, 0.05]
dx = 0.005
periodic = { x = true, y = true }
slope_deg = 10.0
[fluid]
density = 1000.0
viscosity = 0.1
[time]
end = 0.1
max_velocity = 0.5
[collision]
model = "trt"
[effects]
fluid = true
)";

// Replaces the first occurrence of `from` in the valid scene by `to`.
std::string mutate(const std::string& from, const std::string& to) {
  std::string s = kValid;
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    scene::parse_scene(scene::SceneReader::from_string(text, "bad.toml"));
  } catch (const scene::SceneError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::string& text, std::initializer_list<const char*> parts) {
  const std::string m = error_of(text);
  ASSERT_FALSE(m.empty()) << "accepted:\n" << text;
  EXPECT_NE(m.find("bad.toml"), std::string::npos) << m;
  for (const char* p : parts) EXPECT_NE(m.find(p), std::string::npos) << "'" << p << "' not in: " << m;
}

}  // namespace

TEST(SceneErrors, ValidSceneLoads) { EXPECT_EQ(error_of(kValid), ""); }

TEST(SceneErrors, UnknownKeyIsNamed) {
  expect_error(mutate("viscosity = 0.1", "viscosity = 0.1\nviscosty = 2"), {"fluid.viscosty", "unknown key"});
  expect_error(mutate("[effects]", "[effectz]\nx = 1\n[effects]"), {"effectz", "unknown key"});
}

TEST(SceneErrors, WrongTypeNamesValueAndExpectation) {
  expect_error(mutate("dx = 0.005", "dx = \"fine\""), {"domain.dx", "\"fine\"", "a string", "expected a number"});
  expect_error(mutate("periodic = { x = true, y = true }", "periodic = { x = 1, y = true }"), {"domain.periodic.x", "true or false"});
  expect_error(mutate("size = [0.04, 0.02, 0.05]", "size = 0.04"), {"domain.size", "array"});
}

TEST(SceneErrors, OutOfRangeValuesSayWhatIsAccepted) {
  expect_error(mutate("viscosity = 0.1", "viscosity = -1.0"), {"fluid.viscosity", "-1", "> 0", "Pa s"});
  expect_error(mutate("slope_deg = 10.0", "slope_deg = 135"), {"domain.slope_deg", "135", "[-90, 90]"});
  expect_error(mutate("end = 0.1", "end = 0"), {"time.end", "> 0"});
  expect_error(mutate("size = [0.04, 0.02, 0.05]", "size = [0.04, 0.02, nan]"), {"domain.size", "out of range"});
}

TEST(SceneErrors, BadChoicesListTheAccepted) {
  expect_error(mutate("model = \"trt\"", "model = \"mrt\""), {"collision.model", "\"mrt\"", "\"bgk\", \"trt\""});
  expect_error(mutate("fluid = true", "fluid = true\nrheology = \"mud\""), {"effects.rheology", "herschel_bulkley"});
}

TEST(SceneErrors, MissingRequiredKeysAndTables) {
  expect_error(mutate("viscosity = 0.1", ""), {"fluid.viscosity", "missing"});
  expect_error(mutate("[time]\nend = 0.1", "[timing]\nend = 0.1"), {"time", "missing"});
}

TEST(SceneErrors, GeometryThatDoesNotFitTheLattice) {
  expect_error(mutate("size = [0.04, 0.02, 0.05]", "size = [0.043, 0.02, 0.05]"), {"domain.size", "whole number of cells"});
  expect_error(mutate("dx = 0.005", "dx = 0.5"), {"domain.size", "smaller than dx"});
}

TEST(SceneErrors, InvalidEffectCombinations) {
  expect_error(mutate("fluid = true", "fluid = true\nbreakage = true"), {"effects.breakage", "particles = true"});
  expect_error(mutate("fluid = true", "fluid = true\nfines = \"seed\""), {"effects.fines", "breakage = true"});
  expect_error(mutate("[time]\nend = 0.1\n", "[time]\nend = 0.1\ndt = 1e-4\nlattice_velocity = 0.1\n"), {"time.dt", "one of them"});
}

TEST(SceneErrors, SyntaxErrorsGiveLineAndColumn) {
  expect_error(mutate("dx = 0.005", "dx = = 0.005"), {"bad.toml:", "TOML syntax error"});
}

TEST(SceneErrors, MissingFileIsNamed) {
  try {
    scene::load_scene("/nonexistent/dir/scene.toml");
    FAIL() << "no error";
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/scene.toml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(SceneErrors, AbsurdSizesAreRefusedBeforeAllocating) {
  const auto s = scene::parse_scene(scene::SceneReader::from_string(
      mutate("size = [0.04, 0.02, 0.05]", "size = [100.0, 100.0, 100.0]"), "bad.toml"));  // 1e12 cells
  try {
    scene::check_size(s, 16e9);
    FAIL() << "no error";
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("GB"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("domain.dx"), std::string::npos) << e.what();
  }
}
