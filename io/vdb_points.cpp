// Particle point grid of the OpenVDB frames (io/vdb_points.hpp).
#include "io/vdb_points.hpp"

#include <openvdb/points/PointAttribute.h>
#include <openvdb/points/PointConversion.h>

namespace io::detail {

namespace {
// Plain vectors as the point-attribute wrappers OpenVDB's conversion expects.
template <class V, class Src, class Conv>
std::vector<V> convert(const std::vector<Src>& s, Conv&& c) {
  std::vector<V> out;
  out.reserve(s.size());
  for (const auto& x : s) out.push_back(c(x));
  return out;
}
}  // namespace

openvdb::GridBase::Ptr make_point_grid(const VdbFrame::Points& p, double voxel) {
  using namespace openvdb;
  const std::size_t n = p.size();
  if (p.radius.size() != n || p.velocity.size() != n || p.type.size() != n)
    throw VdbError("vdb: particles: " + std::to_string(n) + " positions but " + std::to_string(p.radius.size()) + " radii, " +
                   std::to_string(p.velocity.size()) + " velocities, " + std::to_string(p.type.size()) + " types");
  const auto pos = convert<Vec3R>(p.position, [](const auto& a) { return Vec3R(a[0], a[1], a[2]); });
  const auto vel = convert<Vec3f>(p.velocity, [](const auto& a) { return Vec3f(a[0], a[1], a[2]); });
  const points::PointAttributeVector<Vec3R> pw(pos);
  const points::PointAttributeVector<float> rw(p.radius);
  const points::PointAttributeVector<Vec3f> vw(vel);
  const points::PointAttributeVector<std::int32_t> tw(p.type);
  const auto xform = math::Transform::createLinearTransform(voxel);
  const auto index = tools::createPointIndexGrid<tools::PointIndexGrid>(pw, *xform);
  auto grid = points::createPointDataGrid<points::NullCodec, points::PointDataGrid>(*index, pw, *xform);
  auto& tree = grid->tree();
  points::appendAttribute<float>(tree, "radius");
  points::populateAttribute(tree, index->tree(), "radius", rw);
  points::appendAttribute<Vec3f>(tree, "velocity");
  points::populateAttribute(tree, index->tree(), "velocity", vw);
  points::appendAttribute<std::int32_t>(tree, "type");
  points::populateAttribute(tree, index->tree(), "type", tw);
  grid->setName("particles");
  grid->insertMeta("radius_unit", StringMetadata("m"));
  grid->insertMeta("velocity_unit", StringMetadata("m/s"));
  return grid;
}

bool read_point_grid(const openvdb::GridBase::ConstPtr& base, VdbFrame::Points& out) {
  using namespace openvdb;
  const auto g = gridConstPtrCast<points::PointDataGrid>(base);
  if (!g) return false;
  const auto& xf = g->transform();
  for (auto leaf = g->tree().cbeginLeaf(); leaf; ++leaf) {
    const points::AttributeHandle<Vec3f> P(leaf->constAttributeArray("P"));
    const points::AttributeHandle<float> R(leaf->constAttributeArray("radius"));
    const points::AttributeHandle<Vec3f> V(leaf->constAttributeArray("velocity"));
    const points::AttributeHandle<std::int32_t> T(leaf->constAttributeArray("type"));
    for (auto it = leaf->beginIndexOn(); it; ++it) {
      const Vec3d w = xf.indexToWorld(Vec3d(P.get(*it)) + it.getCoord().asVec3d());
      out.position.push_back({float(w[0]), float(w[1]), float(w[2])});
      out.radius.push_back(R.get(*it));
      const Vec3f v = V.get(*it);
      out.velocity.push_back({v[0], v[1], v[2]});
      out.type.push_back(T.get(*it));
    }
  }
  return true;
}

}  // namespace io::detail
