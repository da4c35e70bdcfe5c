#pragma once
// The plain fluid core: geometry, two population buffers, boundaries, and one stream-collide
// kernel chosen once from the scene's collision model, relaxation provider and forcing
// (DESIGN 2, 5.1-5.3). All quantities here are in lattice units.
#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "lbm/bounce_back.hpp"
#include "lbm/collision.hpp"
#include "lbm/geometry.hpp"
#include "lbm/forcing.hpp"
#include "lbm/periodic.hpp"
#include "lbm/populations.hpp"
#include "lbm/psm/psm_kernel.hpp"
#include "lbm/rheology/rheology_fields.hpp"
#include "lbm/rheology/rheology_params.hpp"
#include "lbm/stream_collide.hpp"

namespace lbm {

struct FluidParams {
  CollisionModel model = CollisionModel::trt;
  double magic = 3.0 / 16.0;        // TRT Lambda
  double tau = 1.0;                 // relaxation time (of the even moments for TRT)
  bool per_cell_tau = false;        // allocate a per-cell tau field (else one constant)
  std::array<double, 3> gravity{0.0, 0.0, 0.0};  // body acceleration, lattice units
  bool streaming_stores = true;     // non-temporal stores of the written populations
  // Rheology / LES through the relaxation time (DESIGN 5.5; lbm/rheology/). When active() the
  // relaxation provider is chosen from it once, and per_cell_tau must be off.
  RheologyParams rheology{};
};

template <class T>
class FluidSolver {
 public:
  using value_type = T;  // the population type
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
  const Populations<T>& populations() const { return f_; }  // current, shifted (f - w)
  double total_mass() const;                     // sum of rho over fluid cells
  std::array<double, 3> total_momentum() const;  // sum of rho u over fluid cells

  // Force the fluid exerted on wall w during the last step (momentum exchange, lattice units).
  const std::array<double, 3>& wall_force(int w) const { return bounce_back_.force(w); }
  void set_wall_velocity(int w, std::array<double, 3> u) { bounce_back_.set_wall_velocity(w, u); }
  // The momentum wall w took over every step so far (lattice units x steps).
  const std::array<double, 3>& wall_impulse(int w) const { return bounce_back_.impulse(w); }

  // Per-cell relaxation time (only when params.per_cell_tau); set_tau keeps 1/tau inside.
  bool has_tau_field() const { return !omega_.empty(); }
  void set_tau(std::size_t cell, double tau) { omega_.at(cell) = T(1.0 / tau); }

  // Rheology (only when params.rheology.active()). The per-cell viscosity multiplier M and
  // density rho_f (lattice, rho_f/rho_ref) exist only with params.rheology.per_cell_fields:
  // the kinematic viscosity of a cell is M mu(gamma_dot) / rho_f.
  bool has_rheology_fields() const { return !rheo_.multiplier.empty(); }
  void set_viscosity_multiplier(std::size_t cell, double m) { rheo_.multiplier.at(cell) = T(m); }
  void set_fluid_density(std::size_t cell, double rho_f) { rheo_.density.at(cell) = T(rho_f); }
  // State of each cell during the last step (rheology::CellState bits), nullptr without rheology.
  const std::uint8_t* rheology_state() const { return rheo_.state.empty() ? nullptr : rheo_.state.data(); }
  // Capped / clamped cell counts of the last step: to be reported each output step.
  RheologyStats rheology_stats() const;

  std::size_t memory_bytes() const;

  // Checkpoints (lbm/fluid_solver_state.hpp): populations, per-cell fields and the step count, over
  // any archive with put/get of named arrays; restore into a solver built from the same scene.
  template <class Archive>
  void save_state(Archive& a, const std::string& prefix) const;
  template <class Archive>
  void restore_state(const Archive& a, const std::string& prefix);

  // Partially saturated cells (DESIGN 7.1, lbm/psm/): with a coverage attached, each step runs the
  // plain kernel over coverage->uncovered and the PSM kernel over coverage->covered (same policies);
  // the owner (coupling/) refills it before every step. nullptr detaches (the plain core again).
  void attach_coverage(psm::SolidCoverageOf<T>* coverage) { coverage_ = coverage; }
  const std::vector<Span>& fluid_spans() const { return spans_; }
  // rho_f / rho_ref of a cell (1 without the per-cell density field).
  double fluid_density(std::size_t cell) const { return rheo_.density.empty() ? 1.0 : double(rheo_.density[cell]); }
  double viscosity_multiplier(std::size_t cell) const {
    return rheo_.multiplier.empty() ? 1.0 : double(rheo_.multiplier[cell]);
  }

  // Binds the step to a relaxation provider; the collision model and the forcing are chosen
  // here from the params, once per scene (used by select_kernel and lbm/rheology/bind_*.cpp).
  template <class Relax>
  void bind_relaxation(const Relax& relax) {
    const bool has_g = params_.gravity[0] != 0.0 || params_.gravity[1] != 0.0 || params_.gravity[2] != 0.0;
    const UniformAcceleration<T> acc{{T(params_.gravity[0]), T(params_.gravity[1]), T(params_.gravity[2])}};
    // One branch per combination, taken once here; each lambda is a distinct kernel instantiation.
    auto with_force = [&](auto col) {
      if (has_g) kernel_ = [this, col, relax, acc] { run(col, relax, acc); };
      else kernel_ = [this, col, relax] { run(col, relax, NoForce<T>{}); };
    };
    if (params_.model == CollisionModel::bgk) with_force(BGK{});
    else with_force(TRT{params_.magic});
  }

 private:
  template <class Col, class Relax, class Force>
  void run(const Col& col, const Relax& relax, const Force& force) {
    periodic_copy(geometry_.grid(), geometry_.periodic(), f_);
    bounce_back_.apply(f_);
    if (coverage_) {  // partially saturated cells: plain kernel where no solid is, PSM where it is
      stream_collide(geometry_.grid(), f_, g_, coverage_->uncovered, col, relax, force, scratch_, params_.streaming_stores);
      psm::stream_collide_psm(geometry_.grid(), f_, g_, *coverage_, col, relax, force, params_.streaming_stores);
    } else {
      stream_collide(geometry_.grid(), f_, g_, spans_, col, relax, force, scratch_, params_.streaming_stores);
    }
    f_.swap(g_);
    ++steps_;
  }
  void select_kernel();

  Geometry geometry_;
  FluidParams params_;
  Populations<T> f_, g_;  // current (post-collision) and next
  BounceBack bounce_back_;
  std::vector<Span> spans_;
  std::size_t fluid_cells_ = 0;
  RowScratch<T> scratch_;
  std::vector<T> omega_;
  RheologyFields<T> rheo_;
  std::function<void()> kernel_;
  psm::SolidCoverageOf<T>* coverage_ = nullptr;  // PSM work lists (owned by coupling/), or none
  long steps_ = 0;
};

extern template class FluidSolver<float>;
extern template class FluidSolver<double>;

}  // namespace lbm
