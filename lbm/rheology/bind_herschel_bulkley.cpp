#include <limits>

#include "lbm/rheology/bind_rheology.hpp"

namespace lbm::rheology {

template <class T>
void bind_herschel_bulkley(FluidSolver<T>& s, const BindArgs<T>& a) {
  const RheologyParams& p = a.p;
  const T inf = std::numeric_limits<T>::infinity();
  if (p.regularisation == Regularisation::papanastasiou)
    bind_law(s, a, HerschelBulkleyPapanastasiou<T>{T(p.yield_stress), T(p.consistency), T(p.flow_index), T(p.papanastasiou_m),
                                                   std::isinf(p.viscosity_cap) ? inf : T(p.viscosity_cap)});
  else
    bind_law(s, a, HerschelBulkley<T>{T(p.yield_stress), T(p.consistency), T(p.flow_index),
                                      p.regularisation == Regularisation::none ? inf : T(p.viscosity_cap)});
}

template void bind_herschel_bulkley<float>(FluidSolver<float>&, const BindArgs<float>&);
template void bind_herschel_bulkley<double>(FluidSolver<double>&, const BindArgs<double>&);

}  // namespace lbm::rheology
