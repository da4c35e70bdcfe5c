#pragma once
// Time series of the loads on walls (issue 5 item 3; DESIGN section 10: the barrier's series is
// the solid part of the impact force). Each sample is the mean force over the interval since the
// previous sample, from the walls' impulse integrals, so sampling every LBM step (after several
// DEM sub-steps) loses no contact event.
#include <string>
#include <vector>

#include "dem/dem_system.hpp"

namespace dem {

class WallLoadRecorder {
 public:
  explicit WallLoadRecorder(const System& s);
  // Appends one sample per wall: mean force over (previous sample time, s.time()].
  void record(const System& s);

  const std::vector<double>& times() const { return t_; }
  // forces()[w][k]: mean force on wall w over the interval ending at times()[k] [N]
  const std::vector<std::vector<Vec3>>& forces() const { return f_; }
  // Writes "t,<wall>_fx,<wall>_fy,<wall>_fz,..." CSV; throws std::runtime_error on I/O failure.
  void write_csv(const std::string& path, const std::vector<Wall>& walls) const;

 private:
  double last_t_ = 0.0;
  std::vector<Vec3> last_impulse_;
  std::vector<double> t_;
  std::vector<std::vector<Vec3>> f_;
};

}  // namespace dem
