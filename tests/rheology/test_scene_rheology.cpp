// Scene keys of the rheology effect (coupling/scene_rheology.hpp, docs/scene_rheology.md):
// SI -> lattice through the converter, and errors that name the key, the value and the range.
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/scene_rheology.hpp"

using namespace scene;

namespace {

std::string error_of(const std::string& toml, const std::string& model, const std::string& turb = "none") {
  try {
    const SceneReader r = SceneReader::from_string(toml, "t.toml");
    parse_rheology(r.root().optional_table("rheology"), r.root().optional_table("turbulence"), model, turb,
                   lbm::UnitConverter(0.01, 1e-3, 1000.0));
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

}  // namespace

TEST(SceneRheology, HerschelBulkleyKeysConvertThroughTheUnitConverter) {
  // dx = 1 cm, dt = 1 ms, rho_ref = 1000 kg/m^3:
  //   stress_lb = sigma dt^2/(rho dx^2) = sigma 1e-5,  mu_lb = mu dt/(rho dx^2) = mu 1e-2,
  //   K_lb = K dt^(2-n)/(rho dx^2) (a stress at the lattice shear rate 1/dt),  m_lb = m/dt.
  const lbm::UnitConverter uc(0.01, 1e-3, 1000.0);
  const SceneReader r = SceneReader::from_string(R"(
[rheology]
yield_stress = 50.0
consistency = 2.0
flow_index = 0.6
regularisation = "papanastasiou"
papanastasiou_m = 0.5
tau_max = 50.0
[turbulence]
constant = 0.12
)", "t.toml");
  const auto p = parse_rheology(r.root().optional_table("rheology"), r.root().optional_table("turbulence"), "herschel_bulkley",
                                "smagorinsky", uc);
  EXPECT_EQ(p.model, lbm::RheologyModel::herschel_bulkley);
  EXPECT_NEAR(p.yield_stress, 50.0 * 1e-5, 1e-17);
  EXPECT_NEAR(p.consistency, 2.0 * std::pow(1e-3, 2.0 - 0.6) / (1000.0 * 1e-4), 1e-15);
  EXPECT_EQ(p.flow_index, 0.6);
  EXPECT_EQ(p.regularisation, lbm::Regularisation::papanastasiou);
  EXPECT_NEAR(p.papanastasiou_m, 500.0, 1e-9);
  EXPECT_TRUE(p.smagorinsky);
  EXPECT_EQ(p.smagorinsky_constant, 0.12);
  EXPECT_EQ(p.tau_max, 50.0);
}

TEST(SceneRheology, BinghamCapDefaultsAndConversion) {
  const lbm::UnitConverter uc(0.01, 1e-3, 1000.0);
  const SceneReader r = SceneReader::from_string("[rheology]\nyield_stress = 10.0\nplastic_viscosity = 2.0\n", "t.toml");
  const auto p = parse_rheology(r.root().optional_table("rheology"), std::nullopt, "bingham", "none", uc);
  EXPECT_NEAR(p.plastic_viscosity, 2.0 * 1e-2, 1e-16);
  EXPECT_NEAR(p.viscosity_cap, 200.0 * 1e-2, 1e-13);  // default cap: 100 x plastic viscosity
  EXPECT_NEAR(p.yield_stress, 10.0 * 1e-5, 1e-18);
  EXPECT_EQ(p.regularisation, lbm::Regularisation::cap);
  EXPECT_FALSE(p.smagorinsky);
}

TEST(SceneRheology, InvalidValuesAreErrorsThatSaySo) {
  // negative yield stress
  std::string e = error_of("[rheology]\nyield_stress = -1.0\nplastic_viscosity = 1.0\n", "bingham");
  EXPECT_TRUE(has(e, "rheology.yield_stress") && has(e, "-1") && has(e, "Pa")) << e;
  // n <= 0
  e = error_of("[rheology]\nyield_stress = 1.0\nconsistency = 1.0\nflow_index = 0.0\n", "herschel_bulkley");
  EXPECT_TRUE(has(e, "rheology.flow_index") && has(e, "out of range")) << e;
  e = error_of("[rheology]\nconsistency = 1.0\nflow_index = -0.5\n", "power_law");
  EXPECT_TRUE(has(e, "rheology.flow_index")) << e;
  // cap below the plastic viscosity
  e = error_of("[rheology]\nyield_stress = 1.0\nplastic_viscosity = 2.0\nviscosity_cap = 1.5\n", "bingham");
  EXPECT_TRUE(has(e, "rheology.viscosity_cap") && has(e, "plastic_viscosity")) << e;
  // a cap the tau clamp cannot hold
  e = error_of("[rheology]\nyield_stress = 1.0\nplastic_viscosity = 2.0\nviscosity_cap = 1e5\n", "bingham");
  EXPECT_TRUE(has(e, "viscosity_cap") && has(e, "tau_max")) << e;
  // missing parameters, keys of another model, unknown keys
  e = error_of("[rheology]\nyield_stress = 1.0\n", "bingham");
  EXPECT_TRUE(has(e, "plastic_viscosity") && has(e, "missing")) << e;
  e = error_of("", "herschel_bulkley");
  EXPECT_TRUE(has(e, "[rheology]")) << e;
  e = error_of("[rheology]\nyield_stress = 1.0\nplastic_viscosity = 1.0\nflow_index = 0.5\n", "bingham");
  EXPECT_TRUE(has(e, "rheology.flow_index") && has(e, "herschel_bulkley")) << e;
  e = error_of("[rheology]\nconsistency = 1.0\nflow_index = 0.5\nregularisation = \"papanastasiou\"\npapanastasiou_m = 1\n",
               "power_law");
  EXPECT_TRUE(has(e, "rheology.regularisation")) << e;
  e = error_of("[rheology]\nconsistency = 1.0\nflow_index = 0.5\nyield = 3\n", "power_law");
  EXPECT_TRUE(has(e, "yield")) << e;
  e = error_of("[turbulence]\nconstant = 0.7\n", "newtonian", "smagorinsky");
  EXPECT_TRUE(has(e, "turbulence.constant")) << e;
  e = error_of("[turbulence]\nconstant = 0.1\n", "newtonian", "none");
  EXPECT_TRUE(has(e, "turbulence.constant") && has(e, "smagorinsky")) << e;
  // a valid scene passes
  EXPECT_EQ(error_of("[rheology]\nyield_stress = 1.0\nplastic_viscosity = 1.0\n", "bingham"), "");
}
