#include "lbm/fluid_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <stdexcept>

#include "lbm/equilibrium.hpp"
#include "lbm/forcing.hpp"
#include "lbm/periodic.hpp"
#include "lbm/relaxation.hpp"

namespace lbm {

template <class T>
FluidSolver<T>::FluidSolver(Geometry geometry, const FluidParams& params)
    : geometry_(std::move(geometry)), params_(params) {
  if (!(params_.tau > 0.5)) throw std::invalid_argument("FluidSolver: tau must exceed 1/2");
  const Grid& g = geometry_.grid();
  f_.allocate(g.cells(), 0);
  g_.allocate(g.cells(), 2048 + 96);  // the second buffer sits half a page off the first
  bounce_back_ = BounceBack(geometry_);
  spans_ = geometry_.fluid_spans();
  for (const auto& s : spans_) fluid_cells_ += s.length;
  std::size_t max_len = 1;
  for (const auto& s : spans_) max_len = std::max<std::size_t>(max_len, s.length);
  scratch_.allocate(omp_get_max_threads(), max_len);
  if (params_.per_cell_tau) omega_.assign(g.cells(), T(1.0 / params_.tau));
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
template <class Col, class Relax, class Force>
void FluidSolver<T>::run(const Col& col, const Relax& relax, const Force& force) {
  periodic_copy(geometry_.grid(), geometry_.periodic(), f_);
  bounce_back_.apply(f_);
  stream_collide(geometry_.grid(), f_, g_, spans_, col, relax, force, scratch_, params_.streaming_stores);
  f_.swap(g_);
  ++steps_;
}

template <class T>
void FluidSolver<T>::select_kernel() {
  const bool has_g = params_.gravity[0] != 0.0 || params_.gravity[1] != 0.0 || params_.gravity[2] != 0.0;
  const UniformAcceleration<T> acc{{T(params_.gravity[0]), T(params_.gravity[1]), T(params_.gravity[2])}};
  const ConstantOmega<T> constant{T(1.0 / params_.tau)};
  // One branch per combination, taken once here; each lambda is a distinct kernel instantiation.
  auto with_collision = [&](auto relax) {
    auto with_force = [&](auto col) {
      if (has_g) kernel_ = [this, col, relax, acc] { run(col, relax, acc); };
      else kernel_ = [this, col, relax] { run(col, relax, NoForce<T>{}); };
    };
    if (params_.model == CollisionModel::bgk) with_force(BGK{});
    else with_force(TRT{params_.magic});
  };
  if (omega_.empty()) with_collision(constant);
  else with_collision(FieldOmega<T>{omega_.data()});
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
  return f_.bytes() + g_.bytes() + omega_.size() * sizeof(T) + geometry_.grid().cells() * sizeof(std::uint16_t);
}

template class FluidSolver<float>;
template class FluidSolver<double>;

}  // namespace lbm
