// Materials: Table 1 data file, loader error messages, pair combination (DESIGN section 6).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "dem/material.hpp"
#include "dem/timestep.hpp"

namespace {

std::string table1() { return std::string(DEBRIS_SOURCE_DIR) + "/data/materials/table1.toml"; }

std::string write_tmp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

std::string load_error(const std::string& path) {
  try {
    dem::load_materials(path);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Materials, Table1Values) {
  const auto m = dem::load_materials(table1());
  const auto& u = m[dem::material_index(m, "unbreakable")];
  const auto& b = m[dem::material_index(m, "breakable")];
  EXPECT_DOUBLE_EQ(u.diameter, 0.02);
  EXPECT_DOUBLE_EQ(u.density, 2500.0);
  EXPECT_DOUBLE_EQ(u.young, 70e9);
  EXPECT_DOUBLE_EQ(u.restitution, 0.7);
  EXPECT_DOUBLE_EQ(b.diameter, 0.012);
  EXPECT_DOUBLE_EQ(b.density, 2000.0);
  EXPECT_DOUBLE_EQ(b.young, 70e6);
  EXPECT_DOUBLE_EQ(b.restitution, 0.3);
  for (const auto* x : {&u, &b}) {
    EXPECT_DOUBLE_EQ(x->poisson, 0.3);
    EXPECT_DOUBLE_EQ(x->friction, 0.7);
    EXPECT_DOUBLE_EQ(x->rolling_friction, 0.1);
  }
  EXPECT_THROW(dem::material_index(m, "sand"), std::out_of_range);
}

TEST(Materials, LoaderErrorsNameFileKeyValue) {
  const std::string base = "[[material]]\nname = \"a\"\ndensity = 2500.0\nyoung = 1e7\npoisson = 0.3\n"
                           "restitution = 0.5\nfriction = 0.5\nrolling_friction = 0.1\n";
  auto p1 = write_tmp("dem_mat_badvalue.toml", base + "diameter = \"big\"\n");
  std::string e1 = load_error(p1);
  EXPECT_NE(e1.find(p1), std::string::npos) << e1;
  EXPECT_NE(e1.find("diameter"), std::string::npos) << e1;
  EXPECT_NE(e1.find("big"), std::string::npos) << e1;

  auto p2 = write_tmp("dem_mat_range.toml", std::string(base).replace(base.find("0.5\nf"), 3, "1.5") + "diameter = 0.01\n");
  std::string e2 = load_error(p2);
  EXPECT_NE(e2.find("restitution"), std::string::npos) << e2;
  EXPECT_NE(e2.find("1.5"), std::string::npos) << e2;

  auto p3 = write_tmp("dem_mat_unknown.toml", base + "colour = 3\n");
  std::string e3 = load_error(p3);
  EXPECT_NE(e3.find("colour"), std::string::npos) << e3;

  auto p4 = write_tmp("dem_mat_missing.toml", "[[material]]\nname = \"a\"\ndensity = 1.0\n");
  std::string e4 = load_error(p4);
  EXPECT_NE(e4.find("young"), std::string::npos) << e4;
}

TEST(Materials, PairCombination) {
  dem::Material a{"a", 2500, 70e9, 0.3, 0.7, 0.7, 0.1, 0.02};
  dem::Material b{"b", 2000, 70e6, 0.25, 0.3, 0.5, 0.2, 0.012};
  const dem::PairProperties p = dem::combine(a, b, 1.0);
  const double y = 1.0 / ((1 - 0.09) / 70e9 + (1 - 0.0625) / 70e6);
  const double g = 1.0 / (2 * (2 - 0.3) * 1.3 / 70e9 + 2 * (2 - 0.25) * 1.25 / 70e6);
  EXPECT_NEAR(p.y_eff / y, 1.0, 1e-14);
  EXPECT_NEAR(p.g_eff / g, 1.0, 1e-14);
  EXPECT_DOUBLE_EQ(p.restitution, 0.5);
  EXPECT_DOUBLE_EQ(p.friction, 0.6);
  const double l = std::log(0.5);
  EXPECT_NEAR(p.beta, l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi), 1e-15);
  // Young's modulus scale multiplies Y* and G*
  const dem::PairProperties q = dem::combine(a, b, 1e-3);
  EXPECT_NEAR(q.y_eff / p.y_eff, 1e-3, 1e-12);
  EXPECT_NEAR(q.g_eff / p.g_eff, 1e-3, 1e-12);
  dem::PairTable t({a, b});
  t.set(0, 1, 0.9, 0.1, 0.05);
  EXPECT_DOUBLE_EQ(t(1, 0).restitution, 0.9);
  EXPECT_DOUBLE_EQ(t(0, 1).friction, 0.1);
  EXPECT_DOUBLE_EQ(t(0, 0).restitution, 0.7);
  EXPECT_THROW(t.set(0, 1, 1.5, 0.1, 0.1), std::invalid_argument);
}

TEST(TimeStep, RayleighTimeAndRefusal) {
  // T_R = pi R sqrt(rho/G)/(0.1631 nu + 0.8766): Table 1 coarse particle, G = 70e9/2.6
  const double tr = dem::rayleigh_time(0.01, 2500, 70e9, 0.3);
  EXPECT_NEAR(tr, std::numbers::pi * 0.01 * std::sqrt(2500 / (70e9 / 2.6)) / (0.1631 * 0.3 + 0.8766), 1e-18);
  EXPECT_NEAR(tr, 1.035e-5, 0.005e-5);
  std::vector<dem::Material> m{{"u", 2500, 70e9, 0.3, 0.7, 0.7, 0.1, 0.02}};
  dem::TimeStepPolicy pol;
  const auto lim = dem::time_step_limits(m, {0.01}, {0}, 1.0, pol);
  EXPECT_NO_THROW(dem::check_time_step(5e-7, lim, pol));  // the paper's DEM step passes
  try {
    dem::check_time_step(1e-5, lim, pol);
    FAIL() << "unsafe step accepted";
  } catch (const std::invalid_argument& e) {
    const std::string s = e.what();
    EXPECT_NE(s.find("Rayleigh"), std::string::npos) << s;
    EXPECT_NE(s.find("Hertz"), std::string::npos) << s;
    EXPECT_NE(s.find("1e-05"), std::string::npos) << s;
  }
  // scaling Young's modulus by 1e-4 lengthens T_R by 100
  const auto lim2 = dem::time_step_limits(m, {0.01}, {0}, 1e-4, pol);
  EXPECT_NEAR(lim2.rayleigh_time / lim.rayleigh_time, 100.0, 1e-9);
}
