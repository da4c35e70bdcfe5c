// The particle-overlap watchdog (coupling/overlap_watchdog.hpp) on a pair built to trip it: the
// deepest overlap is found with both particle ids and its value, and the message says where and why.
#include <gtest/gtest.h>

#include "coupling/overlap_watchdog.hpp"
#include "dem/material.hpp"

namespace {

dem::System two_spheres(double gap) {  // two spheres of radius 1 cm, centres 2 cm + gap apart
  dem::Parameters prm;
  prm.gravity = {0, 0, 0};
  prm.check_time_step = false;
  dem::System sys(dem::load_materials(std::string(DEBRIS_SOURCE_DIR) + "/data/materials/table1.toml"), {}, prm);
  sys.add_particle({{0.0, 0.0, 0.0}, 0.01, 0});
  sys.add_particle({{0.02 + gap, 0.0, 0.0}, 0.01, 0});
  sys.step(1e-9);  // builds the neighbour list
  return sys;
}

}  // namespace

TEST(OverlapWatchdog, NamesBothParticlesAndTheValue) {
  const auto sys = two_spheres(-0.004);  // 4 mm overlap = 0.4 r
  const auto d = coupling::deepest_overlap(sys);
  EXPECT_NEAR(d.ratio, 0.4, 1e-6);
  EXPECT_NEAR(d.overlap, 0.004, 1e-8);
  EXPECT_EQ(d.id, 0u);
  EXPECT_EQ(d.other_id, 1);
  const std::string m = coupling::overlap_message(d, 0.25, 7, 0.5);
  for (const char* s : {"step 7", "particle id 0 overlaps particle id 1", "0.4 of the radius", "max_overlap = 0.25",
                        "young_scale"})
    EXPECT_NE(m.find(s), std::string::npos) << s << " missing in: " << m;
}

TEST(OverlapWatchdog, QuietBelowTheLimit) {
  const auto sys = two_spheres(-0.001);  // 0.1 r
  const auto d = coupling::deepest_overlap(sys);
  EXPECT_NEAR(d.ratio, 0.1, 1e-6);
  EXPECT_EQ(coupling::overlap_message(d, 0.25, 1, 0.0), "");
  EXPECT_EQ(coupling::deepest_overlap(two_spheres(0.001)).ratio, 0.0);  // apart: nothing
}
