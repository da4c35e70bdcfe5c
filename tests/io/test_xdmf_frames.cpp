// ParaView output (issue 25, item 4): field frames of a running Simulation and their XDMF index.
// The coupled miniature (free surface, PSM spheres, fines) writes two field frames; the index is
// then read by tests/io/check_xdmf.py as ParaView's reader would (XML, every DataItem against its
// HDF5 dataset, shapes, types, element counts, cell volumes, times) and in the world frame (the
// 35-degree bed is the plane n . p = 0, liquid on it). The checker must also fail: with a frame
// file removed it reports the missing data.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "apps/frame_export/frame_export.hpp"
#include "coupling/scene.hpp"
#include "coupling/simulation.hpp"
#include "io/vdb_frames.hpp"

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int check(const fs::path& xdmf, double slope, double dx) {
  std::ostringstream cmd;
  cmd << "/usr/bin/python3 " << DEBRIS_SOURCE_DIR << "/tests/io/check_xdmf.py " << xdmf.string() << " " << slope << " " << dx << " > "
      << xdmf.string() << ".log 2>&1";
  const int rc = std::system(cmd.str().c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace

TEST(XdmfFrames, CoupledMiniatureFramesOpenAsParaViewReadsThemInTheWorldFrame) {
  const fs::path dir = fs::temp_directory_path() / ("debris_xdmf_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "frames");
  const scene::Scene s = scene::load_scene(std::string(DEBRIS_SOURCE_DIR) + "/data/scenes/slope_impact_mini.toml");
  coupling::Simulation sim(s);
  const fs::path xdmf = dir / "frames.xdmf";
  frames::write_field_frame(sim, (dir / "frames").string(), 0, xdmf.string());
  for (int k = 0; k < 40; ++k) sim.step();
  frames::write_field_frame(sim, (dir / "frames").string(), 1, xdmf.string());
  const std::string text = slurp(xdmf);
  for (const char* want : {"Name=\"fluid\"", "Name=\"particles\"", "TopologyType=\"Hexahedron\"", "TopologyType=\"Polyvertex\"",
                           "Name=\"fill\"", "Name=\"velocity\"", "Name=\"density\"", "Name=\"pressure\"", "Name=\"fines\"", "Name=\"solid_fraction\"",
                           "Name=\"radius\"", "Name=\"type\""})
    EXPECT_NE(text.find(want), std::string::npos) << want << " missing in\n" << text;
  EXPECT_EQ(check(xdmf, s.domain.slope_deg, s.domain.dx), 0) << slurp(xdmf.string() + ".log");
  // ParaView itself, where Debian's paraview is installed (440 MB, not in CI): its reader shows both
  // series at both times with their arrays
  if (fs::exists("/usr/bin/pvpython")) {
    const std::string cmd = "/usr/bin/pvpython --force-offscreen-rendering " + std::string(DEBRIS_SOURCE_DIR) +
                            "/tests/io/paraview_read.py " + xdmf.string() + " 2 > " + xdmf.string() + ".pv.log 2>&1";
    const int rc = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << slurp(xdmf.string() + ".pv.log");
    std::printf("%s", slurp(xdmf.string() + ".pv.log").c_str());
  } else {
    std::printf("ParaView not installed: its reader not tried (apt install paraview to add it)\n");
  }
  // the checker fails on a broken index: the second frame's data gone
  fs::remove(dir / "frames/fields_0001.h5");
  EXPECT_EQ(check(xdmf, s.domain.slope_deg, s.domain.dx), 1) << slurp(xdmf.string() + ".log");
  EXPECT_NE(slurp(xdmf.string() + ".log").find("fields_0001.h5: missing"), std::string::npos);
  // and on the wrong frame: the same data read as if the channel were flat
  frames::write_field_frame(sim, (dir / "frames").string(), 1, xdmf.string());
  EXPECT_EQ(check(xdmf, 0.0, s.domain.dx), 1) << slurp(xdmf.string() + ".log");
  fs::remove_all(dir);
}

// A plain fluid with particles (no free surface): every fluid cell is a voxel of the VDB frame and
// a hexahedron of the field frame, with the solid fraction of the sphere; the XDMF checks pass.
TEST(XdmfFrames, ClosedTankWithoutFreeSurfaceWritesEveryFluidCell) {
  const fs::path dir = fs::temp_directory_path() / ("debris_xdmf_tank_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "frames");
  scene::Scene s = scene::load_scene(std::string(DEBRIS_SOURCE_DIR) + "/data/scenes/sphere_settling_tank.toml");
  s.domain.dx = 0.005;  // 24 x 24 x 60 cells
  s.time.dt = 4.0 * s.time.dt;
  coupling::Simulation sim(s);
  sim.step();
  const fs::path xdmf = dir / "frames.xdmf";
  frames::write_field_frame(sim, (dir / "frames").string(), 0, xdmf.string());
  frames::write_vdb_frame(sim, (dir / "frames/fluid_0000.vdb").string(), s.name, s.domain.dx);
  EXPECT_EQ(check(xdmf, s.domain.slope_deg, s.domain.dx), 0) << slurp(xdmf.string() + ".log");
  const std::string text = slurp(xdmf);
  EXPECT_NE(text.find("NumberOfElements=\"34560\""), std::string::npos) << text;  // 24 x 24 x 60
  EXPECT_NE(text.find("Name=\"solid_fraction\""), std::string::npos);
  const io::VdbFrame v = io::read_vdb_frame((dir / "frames/fluid_0000.vdb").string());
  EXPECT_EQ(v.voxels.size(), 34560u);
  double solid = 0.0;
  for (const auto& g : v.scalars)
    if (g.name == "solid_fraction")
      for (float e : g.values) solid += e;
  const double r = s.particles.spheres[0].radius;
  EXPECT_NEAR(solid * std::pow(s.domain.dx, 3), 4.0 / 3.0 * M_PI * r * r * r, 0.02 * 4.0 / 3.0 * M_PI * r * r * r);  // the sphere
  ASSERT_EQ(v.points.size(), 1u);
  fs::remove_all(dir);
}
