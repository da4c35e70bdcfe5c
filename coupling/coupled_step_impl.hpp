#pragma once
// Template members of coupling::CoupledStepT (included by coupled_step.hpp).
#include <algorithm>
#include <chrono>

namespace coupling {

namespace detail {
using clock = std::chrono::steady_clock;
// The coupler's parameters with the fluid's lattice gravity (the drag closure's buoyancy term).
template <class Fluid>
psm::PsmParams psm_params(const CouplingParams& p, const Fluid& f) {
  psm::PsmParams q = p.psm;
  q.gravity = f.params().gravity;
  return q;
}
inline double since(clock::time_point t0) { return std::chrono::duration<double>(clock::now() - t0).count(); }
}  // namespace detail

template <class Fluid>
CoupledStepT<Fluid>::CoupledStepT(Fluid& fluid, dem::System& dem, const lbm::UnitConverter& units,
                            const CouplingParams& p)
    : fluid_(fluid), dem_(dem), units_(units), p_(p), psm_(fluid.geometry(), fluid.fluid_spans(), units, detail::psm_params(p, fluid)),
      fines_(fluid.geometry(), fluid.fluid_spans(), units, p.fines) {
  if (p_.fines.mode != fines::Mode::off && !fluid_.has_rheology_fields())
    throw std::invalid_argument("coupling: fines need the fluid's per-cell density and viscosity fields");
  fluid_.attach_coverage(&psm_.coverage());
  choose_substeps();
  if constexpr (kFreeSurface) {  // the coverage of the start, so that W is the water from the first record on
    build_coverage();  // (the particles present now are in the water: W excludes them)
    water0_ = water_volume();
    broken0_ = broken_at_coverage_ = dem_.broken_volume();
  } else {
    if (p_.displacement) throw std::invalid_argument("coupling: displacement needs the free surface");
  }
}

template <class Fluid>
double CoupledStepT<Fluid>::water_volume() const {
  if constexpr (kFreeSurface) return coupling::water_volume(fluid_, psm_.coverage());
  else return 0.0;
}

template <class Fluid>
double CoupledStepT<Fluid>::water_target() const {
  const double dx = units_.dx();
  return water0_ + (broken_at_coverage_ - broken0_) / (dx * dx * dx);
}

// After the fluid step, under the coverage it ran with: the water's deficit goes in flight.
template <class Fluid>
void CoupledStepT<Fluid>::conserve_water() {
  if constexpr (kFreeSurface) {
    if (!p_.displacement) return;
    const auto t0 = detail::clock::now();
    fluid_.add_mass_in_flight(water_target() - water_volume());
    times_.fluid += detail::since(t0);
  }
}

template <class Fluid>
void CoupledStepT<Fluid>::choose_substeps() {
  n_particles_checked_ = dem_.particles().size();
  double dtmax = p_.dem_dt_max;
  if (!(dtmax > 0.0) && p_.dem_substeps <= 0 && dem_.particles().size() > 0) dtmax = dem_.time_step_limits().dt_max;
  n_sub_ = dem_substeps(units_.dt(), dtmax, p_.dem_substeps);
}

template <class Fluid>
void CoupledStepT<Fluid>::update_coverage() {
  const auto t0 = detail::clock::now();
  // A particle state gone non-finite between two records (fluid forces blown up) must stop the run
  // here, with where and why: the coverage would turn its position into cell indices out of the grid.
  const dem::Particles& P = dem_.particles();
  for (std::size_t i = 0; i < P.size(); ++i)
    if (!std::isfinite(P.x[i].x + P.x[i].y + P.x[i].z)) {
      throw WatchdogError("watchdog: step " + std::to_string(fluid_.steps_done()) + ", t = " +
                          std::to_string(units_.steps_to_time(double(fluid_.steps_done()))) + " s: particle id " +
                          std::to_string(P.id[i]) + " has a non-finite position before the coverage. Likely cause: the "
                          "fluid forces on it are non-finite (the fluid blew up: lower time.lattice_velocity or dt)");
    }
  build_coverage();
  broken_at_coverage_ = dem_.broken_volume();  // the coverage and the broken volume of one instant
  if (water0_pending_) {  // resumed from a checkpoint written before displacement existed
    water0_ = water_volume();
    broken0_ = dem_.broken_volume();
    water0_pending_ = false;
  }
  times_.coverage += detail::since(t0);
}

// The coverage of the particles now; with the drag closure, of the fluid at each of them too:
// velocity, density and viscosity factor trilinear over the 8 cell centres about the sphere's
// centre that hold liquid (psm_coupler.hpp, ClosureSample).
template <class Fluid>
void CoupledStepT<Fluid>::build_coverage() {
  const dem::Particles& P = dem_.particles();
  if (!p_.psm.drag.active()) return psm_.build(P);
  const lbm::Grid& g = fluid_.grid();
  const auto per = fluid_.geometry().periodic();
  const int n[3] = {g.nx, g.ny, g.nz};
  closure_.resize(P.size());
#pragma omp parallel for schedule(static) if (P.size() > p_.psm.parallel.coverage_spheres)
  for (std::size_t i = 0; i < P.size(); ++i) {
    const auto cx = psm_.to_lattice(P.x[i]);
    const int b[3] = {int(std::floor(cx[0])), int(std::floor(cx[1])), int(std::floor(cx[2]))};
    const double f[3] = {cx[0] - b[0], cx[1] - b[1], cx[2] - b[2]};
    psm::ClosureSample s{{0.0, 0.0, 0.0}, 0.0, 0.0};
    double wsum = 0.0;
    for (int k = 0; k < 8; ++k) {
      int q[3] = {b[0] + (k & 1), b[1] + ((k >> 1) & 1), b[2] + ((k >> 2) & 1)};
      bool inside = true;
      for (int a = 0; a < 3; ++a) {
        if (per[a]) q[a] = ((q[a] - 1) % n[a] + n[a]) % n[a] + 1;
        else if (q[a] < 1 || q[a] > n[a]) inside = false;
      }
      if (!inside) continue;
      const std::size_t c = g.index(q[0], q[1], q[2]);
      if (fluid_.geometry().wall(c) != lbm::Geometry::kFluid) continue;
      if constexpr (kFreeSurface)
        if (!fluid_.holds_fluid(c)) continue;
      const double w = psm::trilinear_weight(k, f);
      if (!(w > 0.0)) continue;
      const auto u = fluid_.velocity(c);
      for (int a = 0; a < 3; ++a) s.u[a] += w * u[a];
      s.rho_f += w * fluid_.fluid_density(c);
      s.mu_factor += w * fluid_.viscosity_multiplier(c);
      wsum += w;
    }
    if (wsum > 0.0) {
      for (double& u : s.u) u /= wsum;
      s.rho_f /= wsum;
      s.mu_factor /= wsum;
    } else {
      s.rho_f = s.mu_factor = 1.0;  // no liquid about it: the closure acts nowhere this step
    }
    closure_[i] = s;
  }
  if constexpr (kFreeSurface) psm_.build(P, &closure_, fluid_.flags_data(), lbm::fs::kLiquid | lbm::fs::kInterface);
  else psm_.build(P, &closure_);
}

template <class Fluid>
void CoupledStepT<Fluid>::fluid_step() {
  const auto t0 = detail::clock::now();
  fluid_.step();
  times_.fluid += detail::since(t0);
}

template <class Fluid>
void CoupledStepT<Fluid>::update_forces() {
  const auto t0 = detail::clock::now();
  auto& P = dem_.particles();
  psm_.forces(P, [this](std::size_t c) { return fluid_.fluid_density(c); }, force_, torque_);
  const auto& gp = p_.gravity_in_pressure;
  if (gp[0] != 0.0 || gp[1] != 0.0 || gp[2] != 0.0) {  // Archimedes, for the weight the pressure absorbed
    const lbm::Grid& g = fluid_.grid();
    const double dx = units_.dx();
    auto cell = [&](double x, int n) { return std::clamp(int(std::floor(x / dx)) + 1, 1, n); };
    for (std::size_t i = 0; i < P.size(); ++i) {
      const std::size_t c = g.index(cell(P.x[i].x, g.nx), cell(P.x[i].y, g.ny), cell(P.x[i].z, g.nz));
      const double m = units_.rho_ref() * fluid_.fluid_density(c) * (4.0 / 3.0) * M_PI * std::pow(P.radius[i], 3);
      force_[i] = force_[i] - dem::Vec3{m * gp[0], m * gp[1], m * gp[2]};
    }
  }
  for (std::size_t i = 0; i < P.size(); ++i) {
    P.ext_force[i] = force_[i];
    P.ext_torque[i] = torque_[i];
  }
  times_.forces += detail::since(t0);
}

template <class Fluid>
void CoupledStepT<Fluid>::advance_dem() {
  if (!p_.move_particles) return;
  const auto t0 = detail::clock::now();
  if (dem_.particles().size() != n_particles_checked_) choose_substeps();
  dem_.advance(n_sub_, units_.dt() / n_sub_);
  times_.dem += detail::since(t0);
}

template <class Fluid>
void CoupledStepT<Fluid>::update_fines() {
  if (p_.fines.mode == fines::Mode::off) {
    // breakage events are the Simulation's to read when no fines model consumes them
    return;
  }
  const auto t0 = detail::clock::now();
  for (const auto& e : dem_.take_breakage_events()) fines_.add_broken(e.volume, e.position);
  fines_.update(psm_.coverage(), fluid_);
  times_.fines += detail::since(t0);
}

template <class Fluid>
void CoupledStepT<Fluid>::step() {
  update_coverage();
  fluid_step();
  conserve_water();
  update_forces();
  advance_dem();
  update_fines();
  ++times_.steps;
}

}  // namespace coupling
