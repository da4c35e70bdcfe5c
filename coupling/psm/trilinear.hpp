#pragma once
// Trilinear weight of corner k (bit 0: +x, bit 1: +y, bit 2: +z) of the unit cell about a point at
// fractional offsets f in [0, 1) per axis. The 8 weights sum to 1.
namespace coupling::psm {

inline double trilinear_weight(int k, const double f[3]) {
  return ((k & 1) ? f[0] : 1.0 - f[0]) * ((k & 2) ? f[1] : 1.0 - f[1]) * ((k & 4) ? f[2] : 1.0 - f[2]);
}

}  // namespace coupling::psm
