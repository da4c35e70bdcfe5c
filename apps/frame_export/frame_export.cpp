#include "apps/frame_export/frame_export.hpp"

#include <cstdint>

#include "io/output_dir.hpp"
#include "io/time_series.hpp"
#include "io/vdb_frames.hpp"

namespace frames {

void write_particle_frame(const coupling::Simulation& sim, const std::string& path) {
  const auto f = sim.particle_frame();
  io::write_arrays_atomically(path, {{"x", "m", f.x}, {"y", "m", f.y}, {"z", "m", f.z}, {"radius", "m", f.radius},
                                     {"vx", "m/s", f.vx}, {"vy", "m/s", f.vy}, {"vz", "m/s", f.vz}, {"type", "1", f.type}},
                              {{"time", std::to_string(sim.time())}, {"types", "0 unbreakable, 1 breakable"}});
}

void write_vdb_frame(const coupling::Simulation& sim, const std::string& path, const std::string& scene_name, double voxel) {
  io::VdbFrame v;
  v.voxel_size = voxel;
  v.time = sim.time();
  if (sim.has_free_surface()) {
    const auto ff = sim.fluid_frame();
    v.voxel_size = ff.dx;
    v.origin = ff.origin;
    v.voxels = ff.ijk;
    v.add_scalar("fill", ff.fill);
    v.add_scalar("density", ff.density, "kg/m^3");
    v.add_vector("velocity", ff.velocity, "m/s");
    if (!ff.fines.empty()) v.add_scalar("fines", ff.fines);
    if (!ff.solid.empty()) v.add_scalar("solid_fraction", ff.solid);
  }
  if (sim.has_particles()) {
    const auto pf = sim.particle_frame();
    auto& P = v.points;
    for (std::size_t k = 0; k < pf.x.size(); ++k) {
      P.position.push_back({float(pf.x[k]), float(pf.y[k]), float(pf.z[k])});
      P.radius.push_back(float(pf.radius[k]));
      P.velocity.push_back({float(pf.vx[k]), float(pf.vy[k]), float(pf.vz[k])});
      P.type.push_back(std::int32_t(pf.type[k]));
    }
    v.metadata.push_back({"particle_types", "0 unbreakable, 1 breakable"});
  }
  v.metadata.push_back({"scene", scene_name});
  try {
    io::write_vdb_frame(path, v);
  } catch (const io::VdbError& e) {
    throw io::IoError(e.what());
  }
}

}  // namespace frames
