#pragma once
// Frames of a running Simulation, written the same way by every app (docs/scene_schema.md, [output]):
//  - a particle snapshot: HDF5 arrays x, y, z, radius [m], vx, vy, vz [m/s], type (0 unbreakable,
//    1 breakable), written atomically;
//  - an OpenVDB frame: the free surface's grids over its liquid and interface voxels (fill, density,
//    velocity; fines and solid_fraction when the scene has them) and the particles as a point grid
//    "particles" (radius, velocity, type), whichever the scene has.
// Both throw io::IoError naming the file; nothing is left half written.
#include <string>

#include "coupling/simulation.hpp"

namespace frames {

void write_particle_frame(const coupling::Simulation& sim, const std::string& path);

// voxel: the voxel size [m] used when the scene has no fluid (a points-only frame).
void write_vdb_frame(const coupling::Simulation& sim, const std::string& path, const std::string& scene_name, double voxel);

}  // namespace frames
