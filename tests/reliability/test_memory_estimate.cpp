// The memory estimate of a scene (coupling/scene_memory.hpp, issue 9): it matches what a
// Simulation really allocates (glibc's count of allocated bytes) for a coupled free-surface scene
// with fines and for a plain fluid, and a scene whose estimate exceeds the cap is refused with the
// memory it would need, before anything is allocated.
#include <gtest/gtest.h>
#include <malloc.h>

#include <cstdio>
#include <filesystem>

#include "coupling/scene_memory.hpp"
#include "coupling/simulation.hpp"
#include "scene_files.hpp"

using resume_test::replace;
using resume_test::slurp;

namespace fs = std::filesystem;

namespace {

double allocated_bytes() {
  const auto m = mallinfo2();
  return double(m.uordblks) + double(m.hblkhd);  // heap in use + mmapped blocks (the large arrays)
}

// The miniature slope impact (free surface, PSM, fines transport) at dx = 1 cm with 20 spheres:
// 66 x 14 x 30 cells with ghosts, rows padded to 80 cells, so the per-cell arrays dominate.
scene::Scene coupled_scene(const std::string& size = "size = [0.64, 0.12, 0.28]") {
  std::string t = slurp(fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/slope_impact_mini.toml");
  replace(t, "dx = 0.02", "dx = 0.01");
  replace(t, "n_unbreakable = 150", "n_unbreakable = 10");
  replace(t, "n_breakable = 150", "n_breakable = 10");
  replace(t, "size = [0.64, 0.12, 0.28]", size);
  replace(t, "data/materials/table1.toml", std::string(DEBRIS_SOURCE_DIR) + "/data/materials/table1.toml");
  return scene::parse_scene(scene::SceneReader::from_string(t, "mini.toml"));
}

// Bytes allocated while the Simulation of `s` is built (and kept).
double measured(const scene::Scene& s) {
  { coupling::Simulation warm(s); }  // one-time allocations of the runtime (OpenMP) are not the scene's
  const double before = allocated_bytes();
  coupling::Simulation sim(s);
  return allocated_bytes() - before;
}

}  // namespace

TEST(MemoryEstimate, CoupledFreeSurfaceWithFinesMatchesTheAllocation) {
  const auto s = coupled_scene();
  const auto e = scene::estimate_memory(s);
  EXPECT_EQ(e.cells, 80.0 * 14 * 30);
  // double: 2 x 19 x 8 populations + 2 wall id + free surface 1 + 16 + 32 + PSM 8 + fields 16 +
  // fines 24 + transport 17
  EXPECT_EQ(e.bytes_per_cell, 304.0 + 2 + 49 + 8 + 16 + 24 + 17);
  const double m = measured(s);
  std::printf("coupled mini at dx = 1 cm: estimate %.0f B, allocated %.0f B\n", e.total(), m);
  EXPECT_NEAR(e.total() / m, 1.0, 0.03) << "estimate " << e.total() << " B, allocated " << m << " B";
}

TEST(MemoryEstimate, PlainFluidMatchesTheAllocation) {
  std::string t = slurp(fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/demo_inclined_channel.toml");
  const auto s = scene::parse_scene(scene::SceneReader::from_string(t, "demo.toml"));
  const auto e = scene::estimate_memory(s);
  const double m = measured(s);
  // within 5%: the rest are the wall link lists and row scratch, which scale with the surface
  EXPECT_NEAR(e.total() / m, 1.0, 0.05) << "estimate " << e.total() << " B, allocated " << m << " B";
}

TEST(MemoryEstimate, ASceneAboveTheCapIsRefusedWithTheMemoryItNeeds) {
  const auto s = coupled_scene();
  const double need = scene::estimate_memory(s).total();
  EXPECT_NO_THROW(scene::check_size(s, 1.01 * need));
  try {
    scene::check_size(s, 0.99 * need, "of the test cap");
    FAIL() << "accepted";
  } catch (const scene::SceneError& err) {
    const std::string m = err.what();
    for (const char* w : {"mini.toml", "domain.dx", "GB", "of the test cap", "3.36e+04 cells x 420 B"})
      EXPECT_NE(m.find(w), std::string::npos) << w << " missing in: " << m;
  }
}

TEST(MemoryEstimate, SimulationRefusesBeyondTheMachineBeforeAllocating) {
  const auto s = coupled_scene("size = [100.0, 100.0, 100.0]");  // 1e12 cells x 420 B (rows padded: 4.21e14 B)
  const auto cap = scene::memory_cap();
  ASSERT_GT(cap.bytes, 1e8);
  const double before = allocated_bytes();
  try {
    coupling::Simulation sim(s);
    FAIL() << "accepted";
  } catch (const scene::SceneError& err) {
    const std::string m = err.what();
    EXPECT_NE(m.find("would need about 4.21e+05 GB"), std::string::npos) << m;
    EXPECT_NE(m.find(cap.source), std::string::npos) << m;
  }
  EXPECT_LT(allocated_bytes() - before, 1e6) << "allocated before refusing";
}
