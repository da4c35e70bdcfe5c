#pragma once
// Private to io/: the particle point grid of a frame (io/vdb_frames.hpp), as an OpenVDB
// PointDataGrid. Includes OpenVDB: only io/vdb_frames.cpp and io/vdb_points.cpp include it.
#include <openvdb/openvdb.h>

#include "io/vdb_frames.hpp"

namespace io::detail {

// The "particles" grid of `p` in a linear transform of voxel size `voxel` (m), positions in world
// coordinates to float precision. Throws VdbError when the attribute arrays differ in length.
openvdb::GridBase::Ptr make_point_grid(const VdbFrame::Points& p, double voxel);
// Appends the points of a PointDataGrid to `out` (false if `g` is not a PointDataGrid).
bool read_point_grid(const openvdb::GridBase::ConstPtr& g, VdbFrame::Points& out);

}  // namespace io::detail
