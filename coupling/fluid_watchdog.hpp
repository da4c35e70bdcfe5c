#pragma once
// Fluid-cell watchdog (issue 9), shared by the plain and the free-surface fluid runs: while a
// record sums a fluid's cells, each cell's density must be finite and positive and its lattice
// speed finite and at most 0.3 (beyond it the lattice's low-Mach expansion fails, DESIGN 5.1).
// The first bad cell is named in the error, with the step, the time and its value.
#include <array>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>

#include "coupling/simulation.hpp"

namespace coupling {

class FluidCellCheck {
 public:
  static constexpr double kMaxLatticeSpeed = 0.3;
  // true when the cell (lattice density rho, squared lattice speed s2) is sane and may be summed
  // (fill: the cell's liquid fill, named in the error: a nearly empty interface cell is a
  // different defect from a fast liquid)
  bool ok(double rho, double s2, int x, int y, int z, double fill = 1.0) {
    if (std::isfinite(rho) && std::isfinite(s2) && rho > 0 && s2 <= kMaxLatticeSpeed * kMaxLatticeSpeed) return true;
    if (!bad_++) {
      where_ = {x, y, z};
      value_ = std::isfinite(rho) && rho > 0 ? std::sqrt(s2) : rho;
      fill_ = fill;
    }
    return false;
  }
  // Throws WatchdogError naming the first bad cell; `cells` says which cells were checked.
  void throw_if_bad(long step, double time, const char* cells) const {
    if (!bad_) return;
    std::ostringstream o;
    o << "watchdog: step " << step << ", t = " << time << " s: " << bad_ << " " << cells
      << " non-finite, non-positive density or lattice speed > " << kMaxLatticeSpeed << "; first at cell (" << where_[0]
      << "," << where_[1] << "," << where_[2] << ") value " << value_ << " (fill " << fill_ << ")"
      << ". Likely cause: the flow is faster than time.max_velocity assumed (lower lattice_velocity or dt) or under-resolved "
         "shear (enable effects.turbulence = \"smagorinsky\" or refine dx)";
    throw WatchdogError(o.str());
  }

 private:
  std::size_t bad_ = 0;
  std::array<int, 3> where_{0, 0, 0};
  double value_ = 0;
  double fill_ = 1;
};

}  // namespace coupling
