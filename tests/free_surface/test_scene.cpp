// The dam-break scene file and the [free_surface] keys through the validated reader: the shipped
// scene loads; unknown keys, bad choices and out-of-range values are refused naming the key.
#include <gtest/gtest.h>

#include "coupling/scene_free_surface.hpp"

namespace {
const std::string kScene = std::string(DEBRIS_SOURCE_DIR) + "/data/scenes/dam_break_martin_moyce.toml";

std::string error_of(const std::string& toml) {
  try {
    scene::parse_dam_break_scene(scene::SceneReader::from_string(toml, "test.toml"), DEBRIS_SOURCE_DIR);
  } catch (const scene::SceneError& e) {
    return e.what();
  }
  return "";
}
const std::string kMinimal = "[dam_break]\ncolumn_width = 0.05715\n[fluid]\n[time]\n[reference]\n";
}  // namespace

TEST(DamBreakScene, ShippedSceneLoads) {
  const auto d = scene::load_dam_break_scene(kScene, DEBRIS_SOURCE_DIR);
  EXPECT_DOUBLE_EQ(d.setup.a, 0.05715);
  EXPECT_DOUBLE_EQ(d.setup.n2, 2.0);
  EXPECT_DOUBLE_EQ(d.setup.viscosity, 1e-3);
  EXPECT_TRUE(d.setup.smagorinsky);
  EXPECT_EQ(d.setup.reconstruction, lbm::fs::Reconstruction::gas_links);
  EXPECT_TRUE(d.setup.surface_at_fill);
  EXPECT_TRUE(d.setup.free_slip_bed);  // the best measured (docs/free_surface_front_diagnosis.md)
  EXPECT_DOUBLE_EQ(d.gate_delay_T, 0.175);
  // its gauges: two levels, a bed pressure and a velocity (3 columns)
  ASSERT_EQ(d.setup.gauges.size(), 4u);
  EXPECT_EQ(d.gauge_columns, (std::vector<std::string>{"probe_x2a_level", "probe_x4a_level", "probe_bed_x2a_p", "probe_u_x2a_ux",
                                                       "probe_u_x2a_uy", "probe_u_x2a_uz"}));
  EXPECT_EQ(d.gauge_units, (std::vector<std::string>{"m", "m", "Pa", "m/s", "m/s", "m/s"}));
}

TEST(DamBreakScene, MinimalSceneTakesDefaults) {
  EXPECT_EQ(error_of(kMinimal), "");
  const auto d = scene::parse_dam_break_scene(scene::SceneReader::from_string(kMinimal + "[free_surface]\nisolated_liquid_neighbours = 1\n", "t.toml"),
                                              DEBRIS_SOURCE_DIR);
  EXPECT_EQ(d.setup.isolated_liquid_neighbours, 1);
  EXPECT_EQ(scene::parse_dam_break_scene(scene::SceneReader::from_string(kMinimal, "t.toml"), DEBRIS_SOURCE_DIR).setup.isolated_liquid_neighbours, 0);
  // the interface speed bound: none by default, read back in m/s
  EXPECT_EQ(scene::parse_dam_break_scene(scene::SceneReader::from_string(kMinimal, "t.toml"), DEBRIS_SOURCE_DIR).setup.interface_max_speed, 0.0);
  EXPECT_EQ(scene::parse_dam_break_scene(scene::SceneReader::from_string(kMinimal + "[free_surface]\ninterface_max_speed = 15.0\n", "t.toml"),
                                         DEBRIS_SOURCE_DIR).setup.interface_max_speed, 15.0);
  // the stress condition: at the link midpoint by default, at the surface on request
  EXPECT_FALSE(scene::parse_dam_break_scene(scene::SceneReader::from_string(kMinimal, "t.toml"), DEBRIS_SOURCE_DIR).setup.stress_at_surface);
  EXPECT_TRUE(scene::parse_dam_break_scene(scene::SceneReader::from_string(kMinimal + "[free_surface]\nstress_condition = \"surface\"\n", "t.toml"),
                                           DEBRIS_SOURCE_DIR).setup.stress_at_surface);
}

TEST(DamBreakScene, BadInputsNameTheKey) {
  EXPECT_NE(error_of(kMinimal + "[free_surface]\nreconstruction = \"normal\"\n").find("free_surface.reconstruction"), std::string::npos);
  EXPECT_NE(error_of(kMinimal + "[free_surface]\nhysteresis = 0.5\n").find("free_surface.hysteresis"), std::string::npos);
  EXPECT_NE(error_of(kMinimal + "[free_surface]\npressure_datum = \"face\"\n").find("free_surface.pressure_datum"), std::string::npos);
  EXPECT_NE(error_of(kMinimal + "[free_surface]\nkappa = 0.001\n").find("kappa"), std::string::npos);
  EXPECT_NE(error_of(kMinimal + "[free_surface]\nbed = \"rough\"\n").find("free_surface.bed"), std::string::npos);
  EXPECT_NE(error_of(kMinimal + "[free_surface]\nstress_condition = \"fill\"\n").find("free_surface.stress_condition"), std::string::npos);
  EXPECT_NE(error_of(kMinimal + "[free_surface]\nisolated_liquid_neighbours = 5\n").find("free_surface.isolated_liquid_neighbours"),
            std::string::npos);
  EXPECT_NE(error_of(kMinimal + "[free_surface]\nisolated_liquid_neighbours = 0.5\n").find("free_surface.isolated_liquid_neighbours"),
            std::string::npos);
  EXPECT_NE(error_of(kMinimal + "[free_surface]\ninterface_max_speed = -1.0\n").find("free_surface.interface_max_speed"), std::string::npos);
  EXPECT_NE(error_of("[dam_break]\ncolumn_width = -1.0\n[fluid]\n[time]\n[reference]\n").find("dam_break.column_width"), std::string::npos);
  EXPECT_NE(error_of("[dam_break]\ncolumn_width = 0.05\ntank_length = 0.06\n[fluid]\n[time]\n[reference]\n").find("dam_break.tank_length"),
            std::string::npos);
  EXPECT_NE(error_of(kMinimal + "[turbulence]\nmodel = \"les\"\n").find("turbulence.model"), std::string::npos);
  // the clamp of tau (session 14): range and order
  EXPECT_NE(error_of(kMinimal + "[rheology]\ntau_max = 0.4\n").find("rheology.tau_max"), std::string::npos);
  EXPECT_NE(error_of(kMinimal + "[rheology]\ntau_min = 0.9\ntau_max = 0.8\n").find("rheology.tau_max"), std::string::npos);
  EXPECT_NE(error_of(kMinimal + "[rheology]\nyield_stress = 1.0\n").find("yield_stress"), std::string::npos);
  // [[probe]] gauges: an unknown kind, a point above the tank, a duplicate name
  EXPECT_NE(error_of(kMinimal + "[[probe]]\nname = \"a\"\nkind = \"fines\"\nposition = [0.1, 0.0, 0.01]\n").find("probe[0].kind"),
            std::string::npos);
  EXPECT_NE(error_of(kMinimal + "[[probe]]\nname = \"a\"\nkind = \"pressure\"\nposition = [0.1, 0.0, 5.0]\n").find("probe[0].position"),
            std::string::npos);
  EXPECT_NE(error_of(kMinimal + "[[probe]]\nname = \"a\"\nkind = \"level\"\nposition = [0.1, 0.0, 0.0]\n"
                                "[[probe]]\nname = \"a\"\nkind = \"velocity\"\nposition = [0.1, 0.0, 0.01]\n")
                .find("used by another probe"),
            std::string::npos);
}
