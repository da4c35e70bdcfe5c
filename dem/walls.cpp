#include "dem/walls.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dem {

static Vec3 unit(Vec3 a, const std::string& what) {
  const double l = norm(a);
  if (!(l > 0.0)) throw std::invalid_argument(what + ": zero-length vector");
  return a * (1.0 / l);
}

Wall make_plane(const std::string& name, Vec3 point, Vec3 normal, int material) {
  Wall w;
  w.name = name;
  w.shape = WallShape::plane;
  w.point = point;
  w.normal = unit(normal, "wall '" + name + "' normal");
  w.material = material;
  return w;
}

Wall make_rectangle(const std::string& name, Vec3 center, Vec3 normal, Vec3 u, double half_u, double half_v,
                    int material) {
  if (!(half_u > 0.0 && half_v > 0.0)) throw std::invalid_argument("wall '" + name + "': half extents must be > 0");
  Wall w;
  w.name = name;
  w.shape = WallShape::rectangle;
  w.point = center;
  w.normal = unit(normal, "wall '" + name + "' normal");
  w.u = unit(u - dot(u, w.normal) * w.normal, "wall '" + name + "' u axis (parallel to normal?)");
  w.v = cross(w.normal, w.u);
  w.half_u = half_u;
  w.half_v = half_v;
  w.material = material;
  return w;
}

bool wall_closest(const Wall& w, Vec3 x, double range, WallPoint& out) {
  const Vec3 d = x - w.point;
  const double s = dot(d, w.normal);
  if (w.shape == WallShape::plane) {
    if (s > range || s < -range) return false;
    out.n = w.normal;
    out.dist = s;
    return true;
  }
  const double a = std::clamp(dot(d, w.u), -w.half_u, w.half_u);
  const double b = std::clamp(dot(d, w.v), -w.half_v, w.half_v);
  const Vec3 r = d - a * w.u - b * w.v;  // x - closest point
  const double l2 = norm2(r);
  if (l2 > range * range) return false;
  const double l = std::sqrt(l2);
  if (l > 1e-14) {
    out.n = r * (1.0 / l);
  } else {
    out.n = w.normal;
  }
  out.dist = l;
  return true;
}

}  // namespace dem
