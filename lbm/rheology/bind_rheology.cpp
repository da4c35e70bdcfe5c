#include "lbm/rheology/bind_rheology.hpp"

#include <cmath>

namespace lbm::rheology {

template <class T>
void bind_rheology(FluidSolver<T>& s, const BindArgs<T>& a) {
  a.p.validate();
  switch (law_kind(a.p)) {
    case LawKind::newtonian: bind_newtonian(s, a); break;
    case LawKind::bingham: bind_bingham(s, a); break;
    case LawKind::power_law: bind_power_law(s, a); break;
    case LawKind::herschel_bulkley:
    case LawKind::hb_papanastasiou: bind_herschel_bulkley(s, a); break;
  }
}

// Constant, Smagorinsky or per-cell Newtonian (select_newtonian.hpp), with state bytes: clamp
// counts for the watchdog.
template <class T>
void bind_newtonian(FluidSolver<T>& s, const BindArgs<T>& a) {
  const CellFieldPointers<T> f{a.multiplier, a.density, nullptr, a.state};
  select_newtonian<T, CellFlags>(a.p, a.tau, [&](const auto& make) { s.bind_relaxation(make(f)); });
}

template <class T>
void bind_bingham(FluidSolver<T>& s, const BindArgs<T>& a) {
  if (law_kind(a.p) == LawKind::hb_papanastasiou) bind_law<T, HerschelBulkleyPapanastasiou<T>>(s, a);
  else bind_law<T, Bingham<T>>(s, a);
}

#define DEBRIS_RHEO_INSTANTIATE(T)                                                   \
  template void bind_rheology<T>(FluidSolver<T>&, const BindArgs<T>&);            \
  template void bind_newtonian<T>(FluidSolver<T>&, const BindArgs<T>&);           \
  template void bind_bingham<T>(FluidSolver<T>&, const BindArgs<T>&);
DEBRIS_RHEO_INSTANTIATE(float)
DEBRIS_RHEO_INSTANTIATE(double)
#undef DEBRIS_RHEO_INSTANTIATE

}  // namespace lbm::rheology
