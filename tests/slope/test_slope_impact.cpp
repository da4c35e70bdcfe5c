// slope_impact on the miniature coupled scene (data/scenes/slope_impact_mini.toml): the barrier
// load is the sum of its parts and appears only once the front arrives; fluid mass, solid + fines
// volume conserved; every output reopens (HDF5 series, summary, particle frames, OpenVDB frames).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/time_series.hpp"
#include "io/vdb_frames.hpp"

namespace fs = std::filesystem;

namespace {

int run(const std::string& args) {
  const int st = std::system((std::string(SLOPE_IMPACT_EXE) + " " + args + " > /tmp/slope_impact_test.log 2>&1").c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// The mini run is shared by the tests of this file (it takes ~1 minute).
const fs::path& mini_run() {
  static const fs::path out = [] {
    fs::path p = fs::temp_directory_path() / ("debris_slope_mini_" + std::to_string(::getpid()));
    fs::remove_all(p);
    const std::string scene = std::string(DEBRIS_SOURCE_DIR) + "/data/scenes/slope_impact_mini.toml";
    const int rc = run("--scene " + scene + " --out " + p.string() + " --no-plots");
    EXPECT_EQ(rc, 0) << "see /tmp/slope_impact_test.log";
    return p;
  }();
  return out;
}

std::vector<double> col(const std::string& name) { return io::read_column((mini_run() / "series.h5").string(), name); }

}  // namespace

TEST(SlopeImpact, LoadIsSumOfPartsAndStartsWithTheFront) {
  const auto t = col("time"), ft = col("force_total"), fs_ = col("force_solid"), ff = col("force_fluid"), front = col("front");
  ASSERT_GT(t.size(), 100u);
  const double barrier = 0.6, dx = 0.02;
  std::size_t before = 0, loaded = 0;
  double fmax = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_DOUBLE_EQ(ft[k], fs_[k] + ff[k]) << "t = " << t[k];
    if (front[k] < barrier - 2.0 * dx) {
      ++before;
      EXPECT_EQ(ft[k], 0.0) << "barrier loaded at t = " << t[k] << " s while the front is at " << front[k] << " m";
    }
    if (std::fabs(ft[k]) > 0) ++loaded;
    fmax = std::max(fmax, std::fabs(ft[k]));
  }
  std::printf("[slope-mini] %zu records, %zu before arrival, %zu with load, max |F_total| %.3f N\n", t.size(), before, loaded,
              fmax);
  EXPECT_GT(before, 10u);  // the front does take time to arrive
  EXPECT_GT(loaded, 10u);  // and then loads the barrier
  // Not asserted: the sign of this load. The mini's layer is 1-2 cells thick, and at dx = 2 cm and
  // lattice velocity 0.1 its dynamic pressure is below the lattice's pressure noise (docs/slope_impact.md).
  EXPECT_GT(fmax, 0.0);
}

TEST(SlopeImpact, FluidMassAndSolidPlusFinesVolumeConserved) {
  const auto me = col("mass_error"), sv = col("solid_volume"), bv = col("broken_volume"), fv = col("fines_volume");
  const auto broken = col("broken");
  const double v0 = sv.front() + bv.front();
  double worst_mass = 0, worst_vol = 0, worst_fines = 0;
  for (std::size_t k = 0; k < me.size(); ++k) {
    worst_mass = std::max(worst_mass, std::fabs(me[k]));
    worst_vol = std::max(worst_vol, std::fabs(sv[k] + bv[k] - v0) / v0);
    worst_fines = std::max(worst_fines, std::fabs(fv[k] - bv[k]) / v0);
  }
  std::printf("[slope-mini] broken %.0f particles; worst |mass error| %.2e, solid+broken volume %.2e, fines - broken %.2e\n",
              broken.back(), worst_mass, worst_vol, worst_fines);
  EXPECT_LT(worst_mass, 1e-9);
  EXPECT_LT(worst_vol, 1e-12);
  EXPECT_LT(worst_fines, 1e-12);  // transport: every broken volume is in the fluid
  EXPECT_GT(broken.back(), 0.0);   // breakage did happen in the run
}

TEST(SlopeImpact, OutputsReopen) {
  const auto& d = mini_run();
  ASSERT_TRUE(fs::exists(d / "summary.json"));
  ASSERT_TRUE(fs::exists(d / "summary.csv"));
  std::stringstream js;
  js << std::ifstream(d / "summary.json").rdbuf();
  EXPECT_NE(js.str().find("\"peak_B_force_N\""), std::string::npos);
  EXPECT_NE(js.str().find("\"alpha\""), std::string::npos);
  const auto sm = io::read_column((d / "forces_smoothed.h5").string(), "force_total");
  EXPECT_EQ(sm.size(), col("time").size());
  const auto px = io::read_column((d / "particles_0000.h5").string(), "x");
  EXPECT_EQ(px.size(), 300u);
  // first frame: the liquid box, 10 x 6 x 6 cells, all active; fines and solid fraction grids present
  const auto f = io::read_vdb_frame((d / "frames/fluid_0000.vdb").string());
  EXPECT_EQ(f.voxels.size(), 360u);
  // the particles as a point grid in the same frame, at their HDF5 frame positions
  ASSERT_EQ(f.points.size(), 300u);
  double sx_vdb = 0, sx_h5 = 0;
  for (std::size_t k = 0; k < 300; ++k) sx_vdb += f.points.position[k][0], sx_h5 += px[k];
  EXPECT_NEAR(sx_vdb, sx_h5, 1e-4);
  bool fines = false, solid = false;
  for (const auto& g : io::vdb_grid_info((d / "frames/fluid_0000.vdb").string())) {
    fines |= g.name == "fines";
    solid |= g.name == "solid_fraction";
  }
  EXPECT_TRUE(fines);
  EXPECT_TRUE(solid);
  EXPECT_TRUE(fs::exists(d / "frames/fluid_0004.vdb"));  // t = 0, 0.4, ..., 1.6 s
}

TEST(SlopeImpact, CaseOnALatticeSceneIsRefusedAndWritesNothing) {
  const fs::path out = fs::temp_directory_path() / ("debris_slope_bad_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string scene = std::string(DEBRIS_SOURCE_DIR) + "/data/scenes/slope_impact_mini.toml";
  EXPECT_EQ(run("--scene " + scene + " --case 3 --out " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out));
}
