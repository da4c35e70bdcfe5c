// OpenVDB round trip of a free-surface frame: the active voxels are exactly the liquid + interface
// cells, the stored fill and velocity (m/s) match the solver's, and the file opens in the standard
// tool (vdb_print) when it is installed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "io/vdb_frames.hpp"
#include "lbm/free_surface/dam_break.hpp"

using namespace lbm::fs;

TEST(VdbFrames, DamBreakFrameRoundTrip) {
  DamBreakSetup s;
  s.cells_per_a = 8;
  s.span_cells = 3;
  s.end_T = 1.0;
  s.frame_dT = 1.0;
  ActiveCells cells;
  DamBreakSample at;
  std::size_t frames = 0;
  run_dam_break(s, {}, [&](const DamBreakSample& m, const ActiveCells& a) {
    cells = a;
    at = m;
    ++frames;
  });
  ASSERT_GE(frames, 2u);  // t = 0 and T = 1
  ASSERT_GT(cells.ijk.size(), 100u);
  EXPECT_EQ(cells.ijk.size(), at.liquid + at.interface);

  io::VdbFrame f;
  f.voxel_size = cells.dx;
  f.origin = cells.origin;
  f.time = at.t;
  f.voxels = cells.ijk;
  f.add_scalar("fill", cells.fill);
  f.add_vector("velocity", cells.velocity, "m/s");
  const auto dir = std::filesystem::temp_directory_path() / ("fs_vdb_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "frame.vdb").string();
  io::write_vdb_frame(path, f);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

  const auto info = io::vdb_grid_info(path);
  ASSERT_EQ(info.size(), 2u);
  for (const auto& g : info) EXPECT_EQ(g.active_voxels, at.liquid + at.interface) << g.name;

  const io::VdbFrame r = io::read_vdb_frame(path);
  EXPECT_DOUBLE_EQ(r.voxel_size, cells.dx);
  EXPECT_NEAR(r.origin[0], cells.origin[0], 1e-12);
  EXPECT_NEAR(r.time, at.t, 1e-12);
  ASSERT_EQ(r.voxels.size(), cells.ijk.size());
  ASSERT_EQ(r.scalars.size(), 1u);
  ASSERT_EQ(r.vectors.size(), 1u);
  EXPECT_EQ(r.scalars[0].name, "fill");
  EXPECT_EQ(r.vectors[0].unit, "m/s");
  std::map<std::array<int, 3>, std::size_t> where;
  for (std::size_t k = 0; k < cells.ijk.size(); ++k) where[cells.ijk[k]] = k;
  double max_u = 0;
  for (std::size_t k = 0; k < r.voxels.size(); ++k) {
    auto it = where.find(r.voxels[k]);
    ASSERT_NE(it, where.end());
    EXPECT_EQ(r.scalars[0].values[k], cells.fill[it->second]);
    for (int d = 0; d < 3; ++d) EXPECT_EQ(r.vectors[0].values[k][d], cells.velocity[it->second][d]);
    max_u = std::max(max_u, double(std::fabs(r.vectors[0].values[k][0])));
  }
  EXPECT_GT(max_u, 0.3);  // the collapse is moving at T = 1 (m/s, not lattice units)
  EXPECT_LT(max_u, 3.0);

  if (std::filesystem::exists("/usr/bin/vdb_print")) {
    const std::string cmd = "/usr/bin/vdb_print -l " + path + " > " + (dir / "print.txt").string() + " 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  }
  std::filesystem::remove_all(dir);
}

TEST(VdbFrames, MismatchedGridIsRefusedAndLeavesNothing) {
  io::VdbFrame f;
  f.voxel_size = 0.01;
  f.voxels = {{0, 0, 0}, {1, 0, 0}};
  f.add_scalar("fill", {1.0f});
  const auto path = (std::filesystem::temp_directory_path() / "fs_vdb_bad.vdb").string();
  EXPECT_THROW(io::write_vdb_frame(path, f), io::VdbError);
  EXPECT_FALSE(std::filesystem::exists(path));
}

// Particles as an OpenVDB PointDataGrid: every point comes back with its radius, velocity and type
// (float precision), beside the voxel grids of the same file, and a points-only frame works too.
TEST(VdbFrames, ParticlePointGridRoundTrip) {
  io::VdbFrame f;
  f.voxel_size = 0.02;
  f.voxels = {{0, 0, 0}, {1, 0, 0}};
  f.add_scalar("fill", {1.0f, 0.5f});
  const int n = 500;
  for (int k = 0; k < n; ++k) {
    const float x = 0.013f * k, y = 0.4f * std::sin(0.7f * k) * std::sin(0.7f * k), z = 0.001f * (k % 37);
    f.points.position.push_back({x, y, z});
    f.points.radius.push_back(k % 3 ? 0.006f : 0.01f);
    f.points.velocity.push_back({1.0f + 0.01f * k, -0.5f, 0.25f * (k % 5)});
    f.points.type.push_back(k % 3 ? 1 : 0);
  }
  const auto dir = std::filesystem::temp_directory_path() / ("fs_vdb_pts_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "frame.vdb").string();
  io::write_vdb_frame(path, f);
  const auto info = io::vdb_grid_info(path);
  ASSERT_EQ(info.size(), 2u);
  EXPECT_EQ(info[1].name, "particles");
  const io::VdbFrame r = io::read_vdb_frame(path);
  ASSERT_EQ(r.voxels.size(), 2u);
  ASSERT_EQ(r.points.size(), std::size_t(n));
  // match each read point to the written one by its velocity's x (unique per point)
  std::map<float, int> by_vx;
  for (int k = 0; k < n; ++k) by_vx[f.points.velocity[k][0]] = k;
  for (std::size_t q = 0; q < r.points.size(); ++q) {
    const auto it = by_vx.find(r.points.velocity[q][0]);
    ASSERT_NE(it, by_vx.end());
    const int k = it->second;
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(r.points.position[q][d], f.points.position[k][d], 1e-6) << k;
      EXPECT_EQ(r.points.velocity[q][d], f.points.velocity[k][d]);
    }
    EXPECT_EQ(r.points.radius[q], f.points.radius[k]);
    EXPECT_EQ(r.points.type[q], f.points.type[k]);
    by_vx.erase(it);
  }
  EXPECT_TRUE(by_vx.empty());
  // points only
  io::VdbFrame p;
  p.voxel_size = 0.02;
  p.points = f.points;
  io::write_vdb_frame(path, p);
  const io::VdbFrame rp = io::read_vdb_frame(path);
  EXPECT_TRUE(rp.voxels.empty());
  EXPECT_EQ(rp.points.size(), std::size_t(n));
  if (std::filesystem::exists("/usr/bin/vdb_print")) {
    const std::string cmd = "/usr/bin/vdb_print -l " + path + " > " + (dir / "print.txt").string() + " 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  }
  // mismatched attribute arrays are refused, nothing written
  io::VdbFrame bad = p;
  bad.points.radius.pop_back();
  const std::string bad_path = (dir / "bad.vdb").string();
  EXPECT_THROW(io::write_vdb_frame(bad_path, bad), io::VdbError);
  EXPECT_FALSE(std::filesystem::exists(bad_path));
  std::filesystem::remove_all(dir);
}
