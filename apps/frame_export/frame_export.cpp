#include "apps/frame_export/frame_export.hpp"

#include <cstdint>
#include <cstdio>
#include <unordered_map>

#include "io/output_dir.hpp"
#include "io/time_series.hpp"
#include "io/vdb_frames.hpp"
#include "io/xdmf_frames.hpp"

namespace frames {

void write_particle_frame(const coupling::Simulation& sim, const std::string& path) {
  const auto f = sim.particle_frame();
  io::write_arrays_atomically(path, {{"x", "m", f.x}, {"y", "m", f.y}, {"z", "m", f.z}, {"radius", "m", f.radius},
                                     {"vx", "m/s", f.vx}, {"vy", "m/s", f.vy}, {"vz", "m/s", f.vz}, {"type", "1", f.type}},
                              {{"time", std::to_string(sim.time())}, {"types", "0 unbreakable, 1 breakable"}});
}

namespace {

std::array<float, 3> world(const scene::Domain& d, double x, double y, double z) {
  const auto w = d.to_world({x, y, z});
  return {float(w[0]), float(w[1]), float(w[2])};
}

std::vector<std::array<float, 3>> world(const scene::Domain& d, const std::vector<std::array<float, 3>>& v) {
  std::vector<std::array<float, 3>> out(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) out[k] = world(d, v[k][0], v[k][1], v[k][2]);
  return out;
}

}  // namespace

void write_vdb_frame(const coupling::Simulation& sim, const std::string& path, const std::string& scene_name, double voxel) {
  const scene::Domain& dom = sim.scene().domain;
  io::VdbFrame v;
  v.voxel_size = voxel;
  v.time = sim.time();
  v.rotation = dom.world_rotation();
  if (sim.has_fluid()) {
    const auto ff = sim.fluid_frame();
    v.voxel_size = ff.dx;
    v.origin = dom.to_world(ff.origin);
    v.voxels = ff.ijk;
    v.add_scalar("fill", ff.fill);
    v.add_scalar("density", ff.density, "kg/m^3");
    v.add_scalar("pressure", ff.pressure, "Pa");
    v.add_vector("velocity", world(dom, ff.velocity), "m/s");
    if (!ff.fines.empty()) v.add_scalar("fines", ff.fines);
    if (!ff.solid.empty()) v.add_scalar("solid_fraction", ff.solid);
  }
  if (sim.has_particles()) {
    const auto pf = sim.particle_frame();
    auto& P = v.points;
    for (std::size_t k = 0; k < pf.x.size(); ++k) {
      P.position.push_back(world(dom, pf.x[k], pf.y[k], pf.z[k]));
      P.radius.push_back(float(pf.radius[k]));
      P.velocity.push_back(world(dom, pf.vx[k], pf.vy[k], pf.vz[k]));
      P.type.push_back(std::int32_t(pf.type[k]));
    }
    v.metadata.push_back({"particle_types", "0 unbreakable, 1 breakable"});
  }
  v.metadata.push_back({"scene", scene_name});
  v.metadata.push_back({"frame", "world: the channel frame turned about y by slope_deg = " + std::to_string(dom.slope_deg) +
                                     " (gravity along -z); channel x = R^T world"});
  try {
    io::write_vdb_frame(path, v);
  } catch (const io::VdbError& e) {
    throw io::IoError(e.what());
  }
}

void append_fluid_mesh(std::vector<io::FrameArray>& a, const coupling::FluidFrame& ff, const std::array<double, 9>& R) {
  auto world = [&](double x, double y, double z) {
    return std::array<float, 3>{float(R[0] * x + R[1] * y + R[2] * z), float(R[3] * x + R[4] * y + R[5] * z),
                                float(R[6] * x + R[7] * y + R[8] * z)};
  };
  const std::size_t n = ff.ijk.size();
  // hexahedra over the active voxels, corners shared (VTK/XDMF order: bottom face, then top face)
  io::FrameArray cells{"fluid/cells", "", n, 8, {}, {}}, nodes{"fluid/nodes", "m", 0, 3, {}, {}};
  cells.i.reserve(8 * n);
  std::unordered_map<std::uint64_t, std::int32_t> id;
  id.reserve(2 * n);
  static const int corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (const auto& v : ff.ijk)
    for (const auto& c : corner) {
      const int i = v[0] + c[0], j = v[1] + c[1], k = v[2] + c[2];
      const std::uint64_t key = (std::uint64_t(i) << 42) | (std::uint64_t(j) << 21) | std::uint64_t(k);
      auto [it, fresh] = id.try_emplace(key, std::int32_t(nodes.rows));
      if (fresh) {  // voxel (i,j,k) is centred at origin + dx (i,j,k): its low corner lies half a voxel below
        const auto w = world((i - 0.5) * ff.dx + ff.origin[0], (j - 0.5) * ff.dx + ff.origin[1], (k - 0.5) * ff.dx + ff.origin[2]);
        nodes.f.insert(nodes.f.end(), w.begin(), w.end());
        ++nodes.rows;
      }
      cells.i.push_back(it->second);
    }
  a.push_back(std::move(cells));
  a.push_back(std::move(nodes));
  auto scalar = [&](const char* name, const char* unit, const std::vector<float>& v) {
    if (!v.empty()) a.push_back({std::string("fluid/") + name, unit, v.size(), 1, v, {}});
  };
  scalar("fill", "1", ff.fill);
  scalar("density", "kg/m^3", ff.density);
  scalar("pressure", "Pa", ff.pressure);
  scalar("fines", "1", ff.fines);
  scalar("solid_fraction", "1", ff.solid);
  io::FrameArray vel{"fluid/velocity", "m/s", n, 3, {}, {}};
  for (const auto& u : ff.velocity) {
    const auto w = world(u[0], u[1], u[2]);
    vel.f.insert(vel.f.end(), w.begin(), w.end());
  }
  a.push_back(std::move(vel));
}

void write_field_frame(const coupling::Simulation& sim, const std::string& frames_dir, long index, const std::string& xdmf) {
  const scene::Domain& dom = sim.scene().domain;
  std::vector<io::FrameArray> a;
  if (sim.has_fluid()) append_fluid_mesh(a, sim.fluid_frame(), dom.world_rotation());
  if (sim.has_particles()) {
    const auto pf = sim.particle_frame();
    const std::size_t n = pf.x.size();
    io::FrameArray pos{"particles/position", "m", n, 3, {}, {}}, vel{"particles/velocity", "m/s", n, 3, {}, {}},
        rad{"particles/radius", "m", n, 1, {}, {}}, type{"particles/type", "0 unbreakable, 1 breakable", n, 1, {}, {}};
    for (std::size_t k = 0; k < n; ++k) {
      const auto p = world(dom, pf.x[k], pf.y[k], pf.z[k]), u = world(dom, pf.vx[k], pf.vy[k], pf.vz[k]);
      pos.f.insert(pos.f.end(), p.begin(), p.end());
      vel.f.insert(vel.f.end(), u.begin(), u.end());
      rad.f.push_back(float(pf.radius[k]));
      type.f.push_back(float(pf.type[k]));
    }
    for (auto* x : {&pos, &vel, &rad, &type}) a.push_back(std::move(*x));
  }
  char name[32];
  std::snprintf(name, sizeof name, "/fields_%04ld.h5", index);
  io::write_frame_file(frames_dir + name, sim.time(), a);
  io::write_xdmf_index(xdmf, frames_dir);
}

}  // namespace frames
