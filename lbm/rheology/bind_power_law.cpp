#include <limits>

#include "lbm/rheology/bind_rheology.hpp"

namespace lbm::rheology {

template <class T>
void bind_power_law(FluidSolver<T>& s, const BindArgs<T>& a) {
  const RheologyParams& p = a.p;
  // Papanastasiou regularises a yield stress; a power law has none, so only the cap applies.
  const T cap = p.regularisation == Regularisation::none ? std::numeric_limits<T>::infinity() : T(p.viscosity_cap);
  bind_law(s, a, PowerLaw<T>{T(p.consistency), T(p.flow_index), cap});
}

template void bind_power_law<float>(FluidSolver<float>&, const BindArgs<float>&);
template void bind_power_law<double>(FluidSolver<double>&, const BindArgs<double>&);

}  // namespace lbm::rheology
