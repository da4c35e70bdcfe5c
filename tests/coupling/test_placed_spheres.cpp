// [[particles.sphere]] (issue 25, item 1): spheres placed by the scene, alone (packing = "none")
// or beside a packing. A sphere dropped on the bed rebounds to e^2 of its fall (the Hertz contact
// with Tsuji damping restores exactly the pair's restitution, dem/README.md); bad placements are
// refused naming the entry and the reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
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

// particles.spheres_file: a CSV of spheres (header-named columns), beside [[particles.sphere]]
// entries; every bad row is refused naming the file, the line and the column.
TEST(PlacedSpheres, FromACsvFileWithEveryRowChecked) {
  const std::string path = ::testing::TempDir() + "/placed_spheres.csv";
  auto write = [&](const std::string& text) { std::ofstream(path) << text; };
  const std::string entry = "[[particles.sphere]]\nposition = [0.1, 0.1, 0.1]\nradius = 0.01\nmaterial = \"unbreakable\"\n";
  const std::string key = "packing = \"none\"\nspheres_file = \"" + path + "\"\n";
  write("# x, y, z in m\nx, y, z, r, material, vz, breakable\n0.5, 0.1, 0.2, 0.01, unbreakable, -1.0, 0\n"
        "0.6, 0.1, 0.2, 0.006, breakable, 0, 1\n0.7, 0.1, 0.2, 0.006, breakable, 0, 0\n");
  const auto s = parse(key + entry);
  ASSERT_EQ(s.particles.spheres.size(), 4u);
  EXPECT_DOUBLE_EQ(s.particles.spheres[1].position[0], 0.5);
  EXPECT_DOUBLE_EQ(s.particles.spheres[1].velocity[2], -1.0);
  EXPECT_TRUE(s.particles.spheres[2].breakable);
  EXPECT_FALSE(s.particles.spheres[3].breakable);  // the column overrides the material's default
  coupling::Simulation sim(s);
  EXPECT_EQ(sim.dem_system()->particles().size(), 4u);
  struct Case {
    std::string csv, says;
  };
  const Case bad[] = {
      {"x, y, z, material\n0.5, 0.1, 0.2, unbreakable\n", "line 1: the header has no column 'r'"},
      {"x, y, z, r, material, colour\n", "unknown column 'colour'"},
      {"x, y, z, r, material\n0.5, 0.1, 0.2, 0.01, unbreakable\n0.6, 0.1, abc, 0.01, unbreakable\n", "line 3, column 'z': value 'abc'"},
      {"x, y, z, r, material\n0.5, 0.1, 0.2, 0.01\n", "line 2: 4 values for 5 columns"},
      {"x, y, z, r, material\n0.5, 0.1, 0.2, -0.01, unbreakable\n", "line 2, column 'r'"},
      {"x, y, z, r, material\n0.5, 0.1, 0.395, 0.01, unbreakable\n", "line 2 (centre"},
      {"x, y, z, r, material\n0.105, 0.1, 0.1, 0.01, unbreakable\n", "line 2 overlaps sphere 0"},
      {"", "no header line"},
  };
  for (const auto& c : bad) {
    write(c.csv);
    try {
      parse(key + entry);
      ADD_FAILURE() << "accepted:\n" << c.csv;
    } catch (const scene::SceneError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("particles.spheres_file"), std::string::npos) << m;
      EXPECT_NE(m.find(c.says), std::string::npos) << "'" << c.says << "' not in: " << m;
    }
  }
}
