#include "lbm/fluid_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <stdexcept>

#include "lbm/equilibrium.hpp"
#include "lbm/forcing.hpp"
#include "lbm/periodic.hpp"
#include "lbm/relaxation.hpp"
#include "lbm/rheology/bind_rheology.hpp"
#include "lbm/rheology/cell_policies.hpp"

namespace lbm {

template <class T>
FluidSolver<T>::FluidSolver(Geometry geometry, const FluidParams& params)
    : geometry_(std::move(geometry)), params_(params) {
  if (!(params_.tau > 0.5)) throw std::invalid_argument("FluidSolver: tau must exceed 1/2");
  const Grid& g = geometry_.grid();
  f_.allocate(g.cells(), 0);
  g_.allocate(g.cells(), 2048 + 128);  // half a page (+2 lines) off the first, 64-byte aligned
  bounce_back_ = BounceBack(geometry_);
  spans_ = geometry_.fluid_spans();
  for (const auto& s : spans_) fluid_cells_ += s.length;
  std::size_t max_len = 1;
  for (const auto& s : spans_) max_len = std::max<std::size_t>(max_len, s.length);
  scratch_.allocate(omp_get_max_threads(), max_len);
  if (params_.per_cell_tau) omega_.assign(g.cells(), T(1.0 / params_.tau));
  if (params_.rheology.active()) {
    if (params_.per_cell_tau) throw std::invalid_argument("FluidSolver: per_cell_tau and a rheology provider are exclusive");
    params_.rheology.validate();
    rheo_.state.assign(g.cells(), std::uint8_t(0));
    if (params_.rheology.per_cell_fields) {
      rheo_.multiplier.assign(g.cells(), T(1));
      rheo_.density.assign(g.cells(), T(1));
    }
  }
  initialize([](int, int, int, double& rho, std::array<double, 3>& u) { rho = 1.0; u = {0.0, 0.0, 0.0}; });
  select_kernel();
}

template <class T>
void FluidSolver<T>::initialize(const std::function<void(int, int, int, double&, std::array<double, 3>&)>& field) {
  const Grid& g = geometry_.grid();
  for (const auto& sp : spans_)
    for (std::uint32_t k = 0; k < sp.length; ++k) {
      const std::size_t cell = sp.start + k;
      const auto p = g.coords(cell);
      double rho = 1.0;
      std::array<double, 3> u{0.0, 0.0, 0.0};
      field(p[0], p[1], p[2], rho, u);
      T ut[3] = {T(u[0]), T(u[1]), T(u[2])}, seq[d3q19::Q];
      equilibrium_shifted(T(rho - 1.0), T(rho), ut, seq);
      for (int i = 0; i < d3q19::Q; ++i) f_[i][cell] = seq[i];
    }
}

template <class T>
void FluidSolver<T>::select_kernel() {
  if (!params_.rheology.active() && !omega_.empty()) {
    bind_relaxation(FieldOmega<T>{omega_.data()});  // a rate field set from outside the kernel
    return;
  }
  rheology::bind_rheology(*this, rheology::BindArgs<T>{params_.rheology, params_.tau, rheo_.multiplier.data(),
                                                       rheo_.density.data(), rheo_.state.data()});
}

template <class T>
RheologyStats FluidSolver<T>::rheology_stats() const {
  RheologyStats r;
  if (rheo_.state.empty()) return r;
  std::size_t capped = 0, high = 0, low = 0;
#pragma omp parallel for reduction(+ : capped, high, low) schedule(static)
  for (std::size_t s = 0; s < spans_.size(); ++s)
    for (std::uint32_t k = 0; k < spans_[s].length; ++k) {
      const std::uint8_t v = rheo_.state[spans_[s].start + k];
      capped += (v & rheology::kCapped) != 0;
      high += (v & rheology::kClampedHigh) != 0;
      low += (v & rheology::kClampedLow) != 0;
    }
  r.cells = fluid_cells_;
  r.capped = capped;
  r.clamped_high = high;
  r.clamped_low = low;
  return r;
}

template <class T>
void FluidSolver<T>::step() {
  kernel_();
}

template <class T>
double FluidSolver<T>::density(std::size_t cell) const {
  double r = 1.0;
  for (int i = 0; i < d3q19::Q; ++i) r += double(f_[i][cell]);
  return r;
}

template <class T>
std::array<double, 3> FluidSolver<T>::velocity(std::size_t cell) const {
  double j[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < d3q19::Q; ++i)
    for (int d = 0; d < 3; ++d) j[d] += double(f_[i][cell]) * d3q19::c[i][d];
  const double rho = density(cell);
  // Stored populations are post-collision: j_post = j_pre + F, u = (j_pre + F/2)/rho.
  std::array<double, 3> u;
  for (int d = 0; d < 3; ++d) u[d] = (j[d] - 0.5 * rho * params_.gravity[d]) / rho;
  return u;
}

template <class T>
double FluidSolver<T>::total_mass() const {
  double m = 0.0;
#pragma omp parallel for reduction(+ : m) schedule(static)
  for (std::size_t s = 0; s < spans_.size(); ++s)
    for (std::uint32_t k = 0; k < spans_[s].length; ++k) m += density(spans_[s].start + k);
  return m;
}

template <class T>
std::array<double, 3> FluidSolver<T>::total_momentum() const {
  double mx = 0, my = 0, mz = 0;
#pragma omp parallel for reduction(+ : mx, my, mz) schedule(static)
  for (std::size_t s = 0; s < spans_.size(); ++s)
    for (std::uint32_t k = 0; k < spans_[s].length; ++k) {
      const std::size_t c = spans_[s].start + k;
      const double r = density(c);
      const auto u = velocity(c);
      mx += r * u[0]; my += r * u[1]; mz += r * u[2];
    }
  return {mx, my, mz};
}

template <class T>
std::size_t FluidSolver<T>::memory_bytes() const {
  return f_.bytes() + g_.bytes() + omega_.size() * sizeof(T) + geometry_.grid().cells() * sizeof(std::uint16_t) +
         rheo_.state.size() + (rheo_.multiplier.size() + rheo_.density.size()) * sizeof(T);
}

template class FluidSolver<float>;
template class FluidSolver<double>;

}  // namespace lbm
