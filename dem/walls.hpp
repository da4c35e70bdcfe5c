#pragma once
// Walls: infinite planes (one-sided half-spaces) and finite oriented rectangles (two-sided, with
// edges and corners), each with its own material, an activity window (e.g. a release gate that is
// removed at t = 0) and the force its contacts exert on it.
#include <limits>
#include <string>

#include "dem/vec3.hpp"

namespace dem {

enum class WallShape { plane, rectangle };

struct Wall {
  std::string name;
  WallShape shape = WallShape::plane;
  int material = 0;
  Vec3 point;     // plane: any point on it; rectangle: its centre
  Vec3 normal;    // unit; plane: points into the half-space where particles live
  Vec3 u, v;      // rectangle: unit in-plane axes (orthogonal to normal and each other)
  double half_u = 0.0, half_v = 0.0;  // rectangle half extents along u, v
  // Active for active_from <= t < active_until (a gate that opens at t = 0: active_until = 0).
  double active_from = -std::numeric_limits<double>::infinity();
  double active_until = std::numeric_limits<double>::infinity();

  // Results, written by System each force evaluation: the total force particles exert on this
  // wall in the last evaluation (the solid load; for the barrier, the solid impact force), its
  // time integral since construction (for averages over sub-steps: dI/dt), and its contact count.
  Vec3 force;
  Vec3 impulse;
  int contacts = 0;

  bool active_at(double t) const { return t >= active_from && t < active_until; }
};

Wall make_plane(const std::string& name, Vec3 point, Vec3 normal, int material);
// Rectangle centred at `center`, spanned by half extents along in-plane unit axis `u` and
// v = normal x u. `u` is orthogonalised against the normal.
Wall make_rectangle(const std::string& name, Vec3 center, Vec3 normal, Vec3 u, double half_u, double half_v,
                    int material);

// Geometric query: closest point of the wall surface to x. Returns false if x is farther than
// `range` (or, for a plane, if x lies behind it by more than `range`). On true, `delta_out` = x - q
// and `dist` = |x - q| (signed along the normal for planes: negative when x is behind the plane).
// The contact normal is delta/|delta| (for planes, always the wall normal).
struct WallPoint {
  Vec3 n;       // unit contact normal, from wall to particle centre
  double dist;  // distance of the particle centre from the wall surface along n
};
bool wall_closest(const Wall& w, Vec3 x, double range, WallPoint& out);

}  // namespace dem
