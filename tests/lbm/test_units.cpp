// The unit converter: round trips, the DESIGN section 4 formulas, and refusal of unstable scenes.
#include <gtest/gtest.h>

#include <cmath>

#include "lbm/units.hpp"

using namespace lbm;

TEST(Units, RoundTripsAndFormulas) {
  const UnitConverter uc(0.01, 1e-4, 1000.0);
  EXPECT_DOUBLE_EQ(uc.velocity_to_lattice(1.0), 1e-4 / 0.01);
  EXPECT_NEAR(uc.viscosity_to_lattice(1e-6), 1e-6 * 1e-4 / 1e-4, 1e-18);
  EXPECT_NEAR(uc.acceleration_to_lattice(9.81), 9.81 * 1e-8 / 0.01, 1e-18);
  EXPECT_NEAR(uc.force_to_lattice(2.0), 2.0 * 1e-8 / (1000.0 * 1e-8), 1e-15);
  EXPECT_NEAR(uc.pressure_to_lattice(5.0), 5.0 * 1e-8 / (1000.0 * 1e-4), 1e-15);
  for (double v : {1e-3, 0.7, 3.0, 123.0}) {
    EXPECT_NEAR(uc.velocity_to_si(uc.velocity_to_lattice(v)), v, 1e-12 * v);
    EXPECT_NEAR(uc.viscosity_to_si(uc.viscosity_to_lattice(v)), v, 1e-12 * v);
    EXPECT_NEAR(uc.acceleration_to_si(uc.acceleration_to_lattice(v)), v, 1e-12 * v);
    EXPECT_NEAR(uc.force_to_si(uc.force_to_lattice(v)), v, 1e-12 * v);
    EXPECT_NEAR(uc.pressure_to_si(uc.pressure_to_lattice(v)), v, 1e-12 * v);
    EXPECT_NEAR(uc.length_to_si(uc.length_to_lattice(v)), v, 1e-12 * v);
  }
  EXPECT_NEAR(uc.tau_for_viscosity(1e-6), 0.5 + 3e-6, 1e-15);
  const auto v = UnitConverter::from_lattice_velocity(0.005, 2.0, 0.1, 1000.0);
  EXPECT_NEAR(v.velocity_to_lattice(2.0), 0.1, 1e-15);
  EXPECT_NEAR(v.mach(2.0), 0.1 * std::sqrt(3.0), 1e-12);
}

TEST(Units, InvalidConverterInputsAreRefused) {
  EXPECT_THROW(UnitConverter(0.0, 1e-4, 1000.0), UnitsError);
  EXPECT_THROW(UnitConverter(0.01, -1.0, 1000.0), UnitsError);
  EXPECT_THROW(UnitConverter(0.01, 1e-4, NAN), UnitsError);
}

namespace {
std::string refusal(const UnitConverter& uc, double nu, double u, CollisionModel m, bool les) {
  try {
    check_stability(uc, nu, u, m, les);
  } catch (const UnitsError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Units, UnstableScenesAreRefusedWithWhatToChange) {
  // Water at dx = 5 mm with u_lb = 0.1 at 3 m/s: tau - 1/2 ~ 2e-5.
  const auto water = UnitConverter::from_lattice_velocity(0.005, 3.0, 0.1, 1000.0);
  const std::string m = refusal(water, 1e-6, 3.0, CollisionModel::trt, false);
  EXPECT_NE(m.find("smagorinsky"), std::string::npos) << m;
  EXPECT_NE(m.find("tau - 1/2"), std::string::npos) << m;
  EXPECT_EQ(refusal(water, 1e-6, 3.0, CollisionModel::trt, true), "");
  // Too fast: lattice velocity 0.5.
  const std::string fast = refusal(water, 1e-6, 15.0, CollisionModel::trt, true);
  EXPECT_NE(fast.find("lattice velocity"), std::string::npos) << fast;
  EXPECT_NE(fast.find("reduce dt"), std::string::npos) << fast;
  // Too viscous: tau beyond the limit.
  const std::string visc = refusal(UnitConverter(0.001, 1e-3, 1000.0), 1e-2, 0.01, CollisionModel::bgk, false);
  EXPECT_NE(visc.find("exceeds"), std::string::npos) << visc;
  // BGK has a stricter lower limit than TRT.
  const UnitConverter mid(0.01, 1e-4 * 0.5, 1000.0);
  const double nu = 0.005 / 3.0 * 0.01 * 0.01 / (1e-4 * 0.5);  // tau - 1/2 = 0.005
  EXPECT_NE(refusal(mid, nu, 1.0, CollisionModel::bgk, false), "");
  EXPECT_EQ(refusal(mid, nu, 1.0, CollisionModel::trt, false), "");
  const auto rep = check_stability(mid, nu, 1.0, CollisionModel::trt, false, 5e-6);
  EXPECT_NEAR(rep.tau - 0.5, 0.005, 1e-12);
  EXPECT_NEAR(rep.dem_steps_per_fluid_step, 10.0, 1e-9);
}
