#include "coupling/coupled_step.hpp"

#include <algorithm>

namespace coupling {

int dem_substeps(double dt_fluid, double dt_dem_max, int fixed) {
  if (fixed > 0) return fixed;
  if (!(dt_dem_max > 0.0) || !std::isfinite(dt_dem_max)) return 1;
  // the fewest sub-steps with dt_fluid/n <= dt_dem_max (1e-9 guards exact ratios against rounding)
  return std::max(1, int(std::ceil(dt_fluid / dt_dem_max * (1.0 - 1e-9))));
}

template class CoupledStepT<lbm::FluidSolver<float>>;
template class CoupledStepT<lbm::FluidSolver<double>>;

}  // namespace coupling
