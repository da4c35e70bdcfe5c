#pragma once
// The plain fluid core: geometry, two population buffers, boundaries, and one stream-collide
// kernel chosen once from the scene's collision model, relaxation provider and forcing
// (DESIGN 2, 5.1-5.3). All quantities here are in lattice units.
#include <array>
#include <cstddef>
#include <functional>
#include <vector>

#include "lbm/bounce_back.hpp"
#include "lbm/collision.hpp"
#include "lbm/geometry.hpp"
#include "lbm/populations.hpp"
#include "lbm/stream_collide.hpp"

namespace lbm {

struct FluidParams {
  CollisionModel model = CollisionModel::trt;
  double magic = 3.0 / 16.0;        // TRT Lambda
  double tau = 1.0;                 // relaxation time (of the even moments for TRT)
  bool per_cell_tau = false;        // allocate a per-cell tau field (else one constant)
  std::array<double, 3> gravity{0.0, 0.0, 0.0};  // body acceleration, lattice units
  bool streaming_stores = true;     // non-temporal stores of the written populations
};

template <class T>
class FluidSolver {
 public:
  FluidSolver(Geometry geometry, const FluidParams& params);

  // Sets every fluid cell to the equilibrium of rho(x,y,z), u(x,y,z) (interior coordinates).
  void initialize(const std::function<void(int, int, int, double&, std::array<double, 3>&)>& field);
  void step();
  long steps_done() const { return steps_; }

  const Grid& grid() const { return geometry_.grid(); }
  const Geometry& geometry() const { return geometry_; }
  const FluidParams& params() const { return params_; }
  std::size_t fluid_cells() const { return fluid_cells_; }

  // Macroscopic fields at the current time (velocity with the Guo half-force shift).
  double density(std::size_t cell) const;
  std::array<double, 3> velocity(std::size_t cell) const;
  double population(int i, std::size_t cell) const { return double(f_[i][cell]) + d3q19::w[i]; }
  double total_mass() const;                     // sum of rho over fluid cells
  std::array<double, 3> total_momentum() const;  // sum of rho u over fluid cells

  // Force the fluid exerted on wall w during the last step (momentum exchange, lattice units).
  const std::array<double, 3>& wall_force(int w) const { return bounce_back_.force(w); }
  void set_wall_velocity(int w, std::array<double, 3> u) { bounce_back_.set_wall_velocity(w, u); }

  // Per-cell relaxation time (only when params.per_cell_tau); set_tau keeps 1/tau inside.
  bool has_tau_field() const { return !omega_.empty(); }
  void set_tau(std::size_t cell, double tau) { omega_.at(cell) = T(1.0 / tau); }

  std::size_t memory_bytes() const;

 private:
  template <class Col, class Relax, class Force>
  void run(const Col& col, const Relax& relax, const Force& force);
  void select_kernel();

  Geometry geometry_;
  FluidParams params_;
  Populations<T> f_, g_;  // current (post-collision) and next
  BounceBack bounce_back_;
  std::vector<Span> spans_;
  std::size_t fluid_cells_ = 0;
  RowScratch<T> scratch_;
  std::vector<T> omega_;
  std::function<void()> kernel_;
  long steps_ = 0;
};

extern template class FluidSolver<float>;
extern template class FluidSolver<double>;

}  // namespace lbm
