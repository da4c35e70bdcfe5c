// Exact resume of a coupled run (issue 9): the miniature slope impact (free surface + Smagorinsky,
// PSM spheres, sub-cycled DEM, breakage, fines transport), shortened, run whole and stopped
// half-way + resumed through `simulate`, with fines transported and seeded. The series, the
// profile and the checkpoint both runs write after the stop (every state array: populations,
// per-cell fields, fines, particles and contact histories) must be the same bits. The crushing
// strength is lowered so that spheres break and fines are in the fluid before the stop.
#include <gtest/gtest.h>

#include "io/checkpoint.hpp"
#include "simulate_runs.hpp"

using namespace resume_test;

namespace {

std::string mini_scene(const std::string& fines = "transport", const std::string& extra = "") {
  std::string t = slurp(fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/slope_impact_mini.toml");
  replace(t, "fines = \"transport\"", "fines = \"" + fines + "\"");
  replace(t, "end = 1.6", "end = 0.3");
  replace(t, "crushing_strength = 1.0e4", "crushing_strength = 2.0e2");
  replace(t, "frame_interval = 0.4", "frame_interval = 1.0");
  replace(t, "data/materials/table1.toml", std::string(DEBRIS_SOURCE_DIR) + "/data/materials/table1.toml");
  return t + "\n[checkpoint]\ninterval = 0.25\n" + extra;
}

// Runs the miniature whole and stopped at 0.15 s + resumed; checks that the stop's checkpoint held
// broken spheres and fines (in the fines dataset `fines_list`), and that the outputs and the
// checkpoint both runs write at t = 0.25 s are the same bits.
void expect_bitwise_resume(const std::string& name, const std::string& fines, const std::string& fines_list,
                           const std::string& extra = "") {
  const auto dir = fresh_dir(name);
  ASSERT_NO_FATAL_FAILURE(full_and_resumed(dir, mini_scene(fines, extra), "0.15"));
  EXPECT_EQ(difference(dir / "full/series.h5", dir / "half/series.h5"), "");
  EXPECT_EQ(difference(dir / "full/profile.h5", dir / "half/profile.h5"), "");
  EXPECT_EQ(difference(dir / "full/probes.h5", dir / "half/probes.h5"), "");  // the mini scene's gauges
  EXPECT_EQ(slurp(dir / "full/probes.csv"), slurp(dir / "half/probes.csv"));
  const auto half = io::list_checkpoints((dir / "half/checkpoints").string());
  ASSERT_EQ(half.size(), 2u);  // t = 0.25 (newest) and the stop at 0.15
  {
    io::CheckpointReader stop(half[1]);
    EXPECT_GT(stop.value<double>("dem/system/broken_volume"), 0.0);
    EXPECT_GT(stop.size("coupling/fines/" + fines_list), 0u);
    EXPECT_GT(stop.size("free_surface/fluid_density"), 0u);
  }
  const auto full = io::list_checkpoints((dir / "full/checkpoints").string());
  ASSERT_EQ(full.size(), 1u);
  ASSERT_EQ(fs::path(full[0]).filename(), fs::path(half[0]).filename());
  EXPECT_EQ(checkpoint_difference(full[0], half[0], {"run/wall_time", "run/series"}), "");
  fs::remove_all(dir);
}

}  // namespace

TEST(ResumeCoupled, SlopeImpactMiniWithFinesTransportResumedHalfWayIsBitForBit) {
  expect_bitwise_resume("coupled_transport", "transport", "holders");
}

// Transport every 7th step: the stop at step 300 falls at phase 6 of the interval, which the
// checkpoint must carry (a resume that restarted the phase would transport on other steps).
TEST(ResumeCoupled, SlopeImpactMiniWithFinesTransportEvery7thStepResumedMidIntervalIsBitForBit) {
  expect_bitwise_resume("coupled_transport_k7", "transport", "holders", "[fines]\ntransport_interval = 7\n");
}

TEST(ResumeCoupled, SlopeImpactMiniWithSeededFinesResumedHalfWayIsBitForBit) {
  expect_bitwise_resume("coupled_seed", "seed", "seeded");
}

// The plain core coupled to the particles (no free surface, issue 25 item 2): the miniature's box
// filled with water, closed, gravity in the pressure (fluid.hydrostatic = "in_pressure"), spheres
// breaking and fines transported. Whole against stopped half-way and resumed: the same bits.
namespace {

void expect_closed_box_resume(const std::string& name, const std::string& rheology) {
  std::string t = mini_scene("transport");
  if (!rheology.empty()) {
    replace(t, "fines = \"transport\"\n", "fines = \"transport\"\nrheology = \"bingham\"\n");
    t += rheology;
  }
  replace(t, "free_surface = true\n", "free_surface = false\n");
  replace(t, "[[fluid.liquid]]\nmin = [0.0, 0.0, 0.0]\nmax = [0.2, 0.12, 0.12]\n", "");
  replace(t, "max_mass_drift = 1e-6", "max_mass_drift = 1e-10");
  // no surface to take a level under: the gauge reads the velocity there
  replace(t, "kind = \"level\"\nposition = [0.4, 0.06, 0.0]", "kind = \"velocity\"\nposition = [0.4, 0.06, 0.05]");
  const auto dir = fresh_dir(name);
  ASSERT_NO_FATAL_FAILURE(full_and_resumed(dir, t, "0.15"));
  EXPECT_EQ(difference(dir / "full/series.h5", dir / "half/series.h5"), "");
  EXPECT_EQ(difference(dir / "full/probes.h5", dir / "half/probes.h5"), "");
  EXPECT_EQ(slurp(dir / "full/probes.csv"), slurp(dir / "half/probes.csv"));
  const auto half = io::list_checkpoints((dir / "half/checkpoints").string());
  ASSERT_EQ(half.size(), 2u);
  {
    io::CheckpointReader stop(half[1]);
    EXPECT_GT(stop.value<double>("dem/system/broken_volume"), 0.0);
    EXPECT_GT(stop.size("coupling/fines/holders"), 0u);
  }
  const auto full = io::list_checkpoints((dir / "full/checkpoints").string());
  ASSERT_EQ(full.size(), 1u);
  EXPECT_EQ(checkpoint_difference(full[0], half[0], {"run/wall_time", "run/series"}), "");
  fs::remove_all(dir);
}

}  // namespace

TEST(ResumeCoupled, ClosedBoxWithoutFreeSurfaceWithFinesResumedHalfWayIsBitForBit) {
  expect_closed_box_resume("coupled_plain", "");
}

// The same box with a Bingham fluid (the plain core's law path with the fines' per-cell fields).
TEST(ResumeCoupled, ClosedBoxOfBinghamFluidWithFinesResumedHalfWayIsBitForBit) {
  expect_closed_box_resume("coupled_plain_bingham", "[rheology]\nyield_stress = 1.0\nplastic_viscosity = 0.01\n");
}
