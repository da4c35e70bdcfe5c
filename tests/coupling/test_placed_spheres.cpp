// [[particles.sphere]] (issue 25, item 1): spheres placed by the scene, alone (packing = "none")
// or beside a packing. A sphere dropped on the bed rebounds to e^2 of its fall (the Hertz contact
// with Tsuji damping restores exactly the pair's restitution, dem/README.md); bad placements are
// refused naming the entry and the reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "coupling/scene.hpp"
#include "coupling/simulation.hpp"

namespace {

std::string scene_text(const std::string& particles) {
  return "[scene]\nname = \"placed\"\n[domain]\nsize = [1.0, 0.2, 0.4]\nslope_deg = 0.0\n"
         "[effects]\nfluid = false\nparticles = true\n"
         "[channel]\nrelease_length = 0.3\nrelease_height = 0.1\ngate = false\nbarrier_x = 0.9\n"
         "[particles]\nmaterials = \"" + std::string(DEBRIS_SOURCE_DIR) + "/data/materials/table1.toml\"\n"
         "young_scale = 1e-3\nexpected_impact_speed = 2.0\n" + particles +
         "[time]\nend = 0.4\n[output]\ninterval = 0.01\n";
}

scene::Scene parse(const std::string& particles) {
  return scene::parse_scene(scene::SceneReader::from_string(scene_text(particles), "placed.toml"));
}

const std::string kOne = "packing = \"none\"\n[[particles.sphere]]\nposition = [0.5, 0.1, 0.2]\nradius = 0.01\nmaterial = \"unbreakable\"\n";

}  // namespace

TEST(PlacedSpheres, DroppedSphereReboundsToRestitutionSquaredOfItsFall) {
  // DEM dt 2e-6 s: ~115 steps per Hertz contact (2.3e-4 s at this stiffness and 1.9 m/s)
  coupling::Simulation sim(parse("dt = 2e-6\n" + kOne));
  ASSERT_EQ(sim.dem_system()->particles().size(), 1u);
  const double z0 = 0.2, r = 0.01, e = 0.7;  // Table 1: unbreakable and wall, e = 0.7 each
  double apex = 0.0, lowest = z0;
  bool bounced = false;
  while (sim.time() < 0.4) {
    sim.step();
    const auto& P = sim.dem_system()->particles();
    const double z = P.x[0].z;
    if (!bounced && P.v[0].z > 0) bounced = true;
    if (!bounced) lowest = std::min(lowest, z);
    if (bounced) apex = std::max(apex, z);
    EXPECT_NEAR(P.x[0].x, 0.5, 1e-12);  // a vertical drop stays vertical
  }
  const double expected = r + e * e * (z0 - r);
  std::printf("[placed] fell to %.5f m, rebound apex %.5f m, e^2 fall %.5f m\n", lowest, apex, expected);
  ASSERT_TRUE(bounced);
  // The contact law restores e exactly in the limit of small steps; its time-step error falls as
  // (steps per contact)^-1.3 (docs/accuracy_cost.md, DEM sub-cycling: 0.2% at ~40 steps), i.e.
  // ~0.05% in e here, 0.1% in the apex (e^2): 0.3% allowed. At the scene's default dt (~16 steps
  // per contact) the apex is 1.1% low, which this bound rejects.
  EXPECT_NEAR(apex, expected, 3e-3 * expected);
}

TEST(PlacedSpheres, BesideALatticeFillAndWithTheirOwnVelocity) {
  const auto s = parse("n_unbreakable = 20\n[[particles.sphere]]\nposition = [0.6, 0.1, 0.05]\nradius = 0.006\n"
                       "material = \"breakable\"\nvelocity = [1.0, 0.0, 0.0]\n");
  coupling::Simulation sim(s);
  const auto& P = sim.dem_system()->particles();
  ASSERT_EQ(P.size(), 21u);
  int placed = -1;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (std::fabs(P.x[i].x - 0.6) < 1e-12) placed = int(i);
  ASSERT_GE(placed, 0);
  EXPECT_EQ(P.breakable[std::size_t(placed)], 1);  // breakable by default for the breakable material
  EXPECT_DOUBLE_EQ(P.v[std::size_t(placed)].x, 1.0);
  EXPECT_NE(sim.packing_report().find("1 placed sphere"), std::string::npos) << sim.packing_report();
}

TEST(PlacedSpheres, BadPlacementsAreRefusedNamingTheEntry) {
  const std::string two = "packing = \"none\"\n[[particles.sphere]]\nposition = [0.5, 0.1, 0.2]\nradius = 0.01\nmaterial = \"unbreakable\"\n"
                          "[[particles.sphere]]\nposition = [0.515, 0.1, 0.2]\nradius = 0.01\nmaterial = \"unbreakable\"\n";
  struct Case {
    std::string particles, says;
    bool at_build;  // refused when the DEM is built (needs the materials), not at load
  };
  const Case cases[] = {
      {two, "sphere 1 overlaps sphere 0", false},
      {"packing = \"none\"\n[[particles.sphere]]\nposition = [0.5, 0.195, 0.2]\nradius = 0.01\nmaterial = \"unbreakable\"\n",
       "reaches outside the domain", false},
      {"packing = \"none\"\n[[particles.sphere]]\nposition = [0.5, 0.1, 0.2]\nradius = -0.01\nmaterial = \"unbreakable\"\n",
       "radius", false},
      {"packing = \"none\"\n", "places no particle", false},
      {"packing = \"none\"\n[[particles.sphere]]\nposition = [0.5, 0.1, 0.2]\nradius = 0.01\nmaterial = \"wall\"\n",
       "is not a grain material", true},
      {"packing = \"none\"\n[[particles.sphere]]\nposition = [0.895, 0.1, 0.2]\nradius = 0.01\nmaterial = \"unbreakable\"\n",
       "beyond the barrier", true},
      {"packing = \"none\"\n[[particles.sphere]]\nposition = [0.5, 0.1, 0.2]\nradius = 0.01\nmaterial = \"unbreakable\"\ncolour = 3\n",
       "colour", false},
  };
  for (const auto& c : cases) {
    try {
      const auto s = parse(c.particles);
      ASSERT_TRUE(c.at_build) << "accepted at load: " << c.particles;
      coupling::Simulation sim(s);
      ADD_FAILURE() << "accepted: " << c.particles;
    } catch (const std::exception& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("placed.toml"), std::string::npos) << m;
      EXPECT_NE(m.find(c.says), std::string::npos) << "'" << c.says << "' not in: " << m;
      EXPECT_NE(m.find("particles"), std::string::npos) << m;
    }
  }
}
