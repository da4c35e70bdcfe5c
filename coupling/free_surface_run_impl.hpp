#pragma once
// The free-surface fluid run of a Simulation over any relaxation provider (coupling/free_surface_run.hpp):
// FreeSurfaceRunT<T, Relax>, and its construction for a constitutive law, instantiated per law in
// free_surface_run_<law>.cpp (compile times in parallel).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "coupling/coupled_step_state.hpp"
#include "coupling/fluid_run.hpp"
#include "coupling/fluid_watchdog.hpp"
#include "coupling/free_surface_run.hpp"
#include "io/state_archive.hpp"
#include "lbm/free_surface/free_surface_state.hpp"
#include "lbm/rheology/compose_relaxation.hpp"
#include "lbm/rheology/select_law.hpp"

namespace coupling {

// Which per-cell arrays a run allocates (none unless the scene's effects need them).
struct RunFields {
  bool per_cell = false;  // viscosity multiplier and density (fines)
  bool yield = false;     // yield stress (fines with a yield-stress law)
  bool state = false;     // rheology state bytes (providers that record clamps)
  double yield0 = 0.0;    // initial yield stress of every cell (lattice), with `yield`
};

// Only liquid and interface cells are counted and checked; gas costs nothing. Relax is any
// relaxation provider (Newtonian, Smagorinsky, or a constitutive law from lbm/rheology), with
// per-cell fields when the fines need them (the yield stress too when the law reads one) and the
// per-cell state bytes when the provider records clamps.
template <class T, class Relax>
struct FreeSurfaceRunT final : Simulation::FluidRun {
  using Solver = lbm::FreeSurfaceSolver<T, Relax>;
  std::vector<T> mult, dens;  // viscosity multiplier and rho_f/rho_ref per cell (fines), else empty
  std::vector<T> yield;       // yield stress per cell (fines with a yield-stress law), else empty
  std::vector<std::uint8_t> state;  // rheology::CellState per cell (providers that record it), else empty
  Solver solver;
  double rho_ref;
  int walls;
  std::unique_ptr<CoupledStepT<Solver>> coupled;  // particles, or none
  // make_relax(fields) builds the provider over the run's own arrays (nullptr where absent).
  template <class MakeRelax>
  FreeSurfaceRunT(lbm::Geometry g, const lbm::FreeSurfaceParams& p, RunFields want, MakeRelax make_relax, double rho, int nwalls)
      : mult(want.per_cell ? g.grid().cells() : 0, T(1)), dens(want.per_cell ? g.grid().cells() : 0, T(1)),
        yield(want.yield ? g.grid().cells() : 0, T(want.yield0)), state(want.state ? g.grid().cells() : 0, std::uint8_t(0)),
        solver(std::move(g), p, make_relax(fields())), rho_ref(rho), walls(nwalls) {
    if (want.per_cell) solver.attach_fluid_fields(mult.data(), dens.data());
    if (want.yield) solver.attach_yield_field(yield.data());
  }
  lbm::rheology::CellFieldPointers<T> fields() {
    return {mult.empty() ? nullptr : mult.data(), dens.empty() ? nullptr : dens.data(), yield.empty() ? nullptr : yield.data(),
            state.empty() ? nullptr : state.data()};
  }
  void step() override {
    if (coupled) coupled->step();
    else solver.step();
  }
  bool couples_particles() const override { return bool(coupled); }
  void track_walls(const std::vector<int>& walls) override { solver.track_wall_impulse(walls); }
  double liquid_depth(int x, const lbm::UnitConverter& uc) const override {
    const lbm::Grid& g = solver.grid();
    if (x < 1 || x > g.nx) return 0.0;
    double sum = 0.0;
    for (int z = 1; z <= g.nz; ++z)
      for (int y = 1; y <= g.ny; ++y) {
        const std::size_t c = g.index(x, y, z);
        sum += (solver.flag(c) & (lbm::fs::kLiquid | lbm::fs::kInterface)) ? std::clamp(solver.fill(c), 0.0, 1.0) : 0.0;
      }
    return uc.length_to_si(sum / g.ny);
  }
  StageTimes stage_times() const override { return coupled ? coupled->times() : StageTimes{}; }
  long steps() const override { return solver.steps_done(); }
  std::size_t cells() const override { return solver.active_cells(); }
  std::size_t memory() const override {
    return solver.grid().cells() * (2 * 19 * sizeof(T) + 24 + 2 * sizeof(T) * (mult.empty() ? 0 : 1));
  }
  // The conserved fluid quantity (the drift watchdog's): the lattice mass, or with displacement the
  // water less the volume broken since it was taken (coupling/water_volume.hpp).
  double mass() const override {
    if (coupled && coupled->displaces_water()) return coupled->water_volume() - (coupled->water_target() - coupled->water_target_at_start());
    return solver.total_mass();
  }
  // Checkpoints: the solver, the per-cell fields the fines set (caller-owned, so not the solver's)
  // and the coupled step's own state; the particles are the Simulation's (dem/).
  void save(io::StateWriter& w) const override {
    solver.save_state(w, "free_surface");
    if (!mult.empty()) {
      w.put("free_surface/viscosity_multiplier", mult);
      w.put("free_surface/fluid_density", dens);
    }
    if (!yield.empty()) w.put("free_surface/yield_stress", yield);
    if (coupled) coupled->save_state(w, "coupling");
  }
  void restore(const io::StateReader& r) override {
    solver.restore_state(r, "free_surface");
    if (!mult.empty()) {  // in place: the solver and the relaxation hold pointers to them
      r.get("free_surface/viscosity_multiplier", mult.data(), mult.size());
      r.get("free_surface/fluid_density", dens.data(), dens.size());
    }
    if (!yield.empty()) r.get("free_surface/yield_stress", yield.data(), yield.size());
    if (coupled) coupled->restore_state(r, "coupling");
  }
  // Capped / clamped cells of the last step among the liquid and interface cells (the state byte
  // of a cell is written by the step that visited it), when the provider records them.
  lbm::RheologyStats rheology() const override {
    lbm::RheologyStats r;
    if (state.empty()) return r;
    solver.for_each_active([&](std::size_t c, int, int, int) {
      const std::uint8_t v = state[c];
      r.capped += (v & lbm::rheology::kCapped) != 0;
      r.clamped_high += (v & lbm::rheology::kClampedHigh) != 0;
      r.clamped_low += (v & lbm::rheology::kClampedLow) != 0;
    });
    r.cells = solver.active_cells();
    return r;
  }

  void fill(Record& r, const lbm::UnitConverter& uc, int nwalls) const override {
    double ke = 0, ux = 0, umax = 0, front = 0;
    std::size_t n = 0;
    FluidCellCheck check;
    solver.for_each_active([&](std::size_t c, int x, int y, int z) {
      const double rho = solver.density(c);
      const auto u = solver.velocity(c);
      const double s2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
      const double fill = solver.fill(c);
      if (!check.ok(rho, s2, x, y, z, fill)) return;
      const double eps = std::clamp(fill, 0.0, 1.0);
      ke += 0.5 * rho * eps * s2;
      ux += u[0];
      if (s2 > umax * umax) {
        umax = std::sqrt(s2);
        r.max_speed_at = {uc.length_to_si(x - 0.5), uc.length_to_si(y - 0.5), uc.length_to_si(z - 0.5)};
        r.max_speed_fill = fill;
      }
      if (eps >= 0.5) front = std::max(front, double(x) - 0.5);
      ++n;
    });
    check.throw_if_bad(solver.steps_done(), uc.steps_to_time(double(solver.steps_done())), "liquid/interface cells");
    const double dv = uc.dx() * uc.dx() * uc.dx();
    r.kinetic_energy = ke * rho_ref * dv * std::pow(uc.dx() / uc.dt(), 2);
    r.mean_velocity_x = n ? uc.velocity_to_si(ux / double(n)) : 0.0;
    r.max_speed = uc.velocity_to_si(umax);
    r.speed_limited = double(solver.speed_limited());
    r.front_x_liquid = uc.length_to_si(front);
    r.water_volume = (coupled ? coupled->water_volume() : solver.total_mass()) * dv;
    r.wall_forces.resize(nwalls);
    const auto forces = solver.wall_forces(std::min(nwalls, solver.geometry().wall_count()));  // one pass
    for (std::size_t w = 0; w < forces.size(); ++w)
      r.wall_forces[w] = {uc.force_to_si(forces[w][0]), uc.force_to_si(forces[w][1]), uc.force_to_si(forces[w][2])};
    r.wall_impulses.assign(std::size_t(nwalls), {0.0, 0.0, 0.0});
    const auto& imp = solver.wall_impulse();
    for (std::size_t w = 0; w < imp.size() && w < std::size_t(nwalls); ++w)
      for (int d = 0; d < 3; ++d) r.wall_impulses[w][std::size_t(d)] = uc.force_to_si(imp[w][std::size_t(d)]) * uc.dt();
    if (coupled && coupled->fines().mode() != fines::Mode::off) {
      record_fines(r, coupled->fines());
      if (!yield.empty()) {
        double sum = 0.0;
        std::size_t n = 0;
        solver.for_each_active([&](std::size_t c, int, int, int) {
          if (!(coupled->fines().fraction(c) > 0.0)) return;
          sum += double(yield[c]);
          ++n;
        });
        r.fines_mean_yield = n ? uc.pressure_to_si(sum / double(n)) : 0.0;
      }
    }
  }

  FluidFrame frame(const lbm::UnitConverter& uc) const override {
    FluidFrame f;
    f.dx = uc.dx();
    f.origin = {0.5 * uc.dx(), 0.5 * uc.dx(), 0.5 * uc.dx()};  // centre of cell 1; walls at 0
    solver.for_each_active([&](std::size_t c, int x, int y, int z) {
      f.ijk.push_back({x - 1, y - 1, z - 1});
      f.fill.push_back(float(std::clamp(solver.fill(c), 0.0, 1.0)));
      const auto u = solver.velocity(c);
      f.velocity.push_back({float(uc.velocity_to_si(u[0])), float(uc.velocity_to_si(u[1])), float(uc.velocity_to_si(u[2]))});
      f.density.push_back(float(rho_ref * solver.fluid_density(c)));  // rho_f of the cell (fines)
      f.pressure.push_back(float(probe_pressure(solver.density(c), uc) * solver.fluid_density(c)));
    });
    if (coupled) {  // fines fraction v and solid fraction E per active voxel
      const std::vector<float> E = solid_fraction_field(coupled->psm().coverage(), solver.grid().cells());
      solver.for_each_active([&](std::size_t c, int, int, int) {
        f.solid.push_back(E[c]);
        f.fines.push_back(float(coupled->fines().fraction(c)));
      });
    }
    return f;
  }

  // Gas cells read as the atmosphere: pressure 0, velocity 0.
  void probe(const scene::Probe& p, const lbm::UnitConverter& uc, std::vector<double>& out) const override {
    const lbm::Grid& g = solver.grid();
    const auto q = probe_cell(g, p.position, uc.dx());
    if (p.kind == "level") {
      double sum = 0.0;
      for (int z = 1; z <= g.nz; ++z) {
        const std::size_t c = g.index(q[0], q[1], z);
        if (solver.flag(c) & (lbm::fs::kLiquid | lbm::fs::kInterface)) sum += std::clamp(solver.fill(c), 0.0, 1.0);
      }
      out.push_back(uc.length_to_si(sum));
      return;
    }
    const std::size_t c = g.index(q[0], q[1], q[2]);
    const bool wet = (solver.flag(c) & (lbm::fs::kLiquid | lbm::fs::kInterface)) != 0;
    // kinematic formulation (docs/psm.md): the populations carry p / rho_f; a patch is the mean
    // over its non-wall cells, gas reading the atmosphere's 0
    if (p.kind == "pressure")
      out.push_back(probe_patch_mean(
          g, p, uc.dx(), [&](std::size_t k) { return solver.geometry().wall(k) != lbm::Geometry::kFluid; },
          [&](std::size_t k) {
            const bool w = (solver.flag(k) & (lbm::fs::kLiquid | lbm::fs::kInterface)) != 0;
            return w ? probe_pressure(solver.density(k), uc) * solver.fluid_density(k) : 0.0;
          }));
    else if (p.kind == "velocity") {
      const auto u = wet ? solver.velocity(c) : std::array<double, 3>{0, 0, 0};
      for (double v : u) out.push_back(uc.velocity_to_si(v));
    } else if (p.kind == "fines") out.push_back(coupled && wet && coupled->fines().mode() != fines::Mode::off ? coupled->fines().fraction(c) : 0.0);
  }

  Profile profile(const lbm::UnitConverter& uc) const override {
    const lbm::Grid& g = solver.grid();
    std::vector<double> sum(g.nz, 0.0);
    std::vector<int> cnt(g.nz, 0);
    solver.for_each_active([&](std::size_t c, int, int, int z) {
      sum[z - 1] += solver.velocity(c)[0];
      ++cnt[z - 1];
    });
    Profile p;
    for (int z = 1; z <= g.nz; ++z) {
      p.z.push_back(uc.length_to_si(z - 0.5));
      p.u_x.push_back(cnt[z - 1] ? uc.velocity_to_si(sum[z - 1] / cnt[z - 1]) : 0.0);
    }
    return p;
  }
};



// The initial liquid of the scene and the coupled step, for a run already constructed.
template <class Run>
void finish_free_surface_run(std::unique_ptr<Run> run, const FreeSurfaceRunSpec& spec, std::unique_ptr<Simulation::FluidRun>& out) {
  const scene::Scene& s = *spec.scene;
  const lbm::UnitConverter& uc = *spec.units;
  const double dx = s.domain.dx;
  const std::array<double, 3> u0{uc.velocity_to_lattice(s.fluid.initial_velocity[0]), uc.velocity_to_lattice(s.fluid.initial_velocity[1]),
                                 uc.velocity_to_lattice(s.fluid.initial_velocity[2])};
  // The liquid starts at rest: hydrostatic along the bed normal under the top of its box, rho = 1 +
  // 3 |g_z| (z_top - z) (lattice; the atmosphere's datum rho_G = 1 at the surface, along the normal
  // part of gravity as the free surface reconstructs it), so a resting column does not slosh.
  const double gz = -spec.params.gravity[2];
  run->solver.initialize([&](int x, int y, int z, double& fill, double& rho, std::array<double, 3>& u) {
    const double c[3] = {(x - 0.5) * dx, (y - 0.5) * dx, (z - 0.5) * dx};
    fill = 0.0;
    double top = c[2];
    for (const auto& b : s.fluid.liquid)
      if (c[0] > b[0][0] && c[0] < b[1][0] && c[1] > b[0][1] && c[1] < b[1][1] && c[2] > b[0][2] && c[2] < b[1][2]) {
        fill = 1.0;
        top = std::max(top, b[1][2]);
      }
    rho = 1.0 + 3.0 * std::max(gz, 0.0) * (top - c[2]) / dx;
    u = fill > 0 ? u0 : std::array<double, 3>{0.0, 0.0, 0.0};
  });
  std::vector<int> walls(std::size_t(std::max(spec.walls, 0)));  // every wall's impulse (Record::wall_impulses)
  for (std::size_t w = 0; w < walls.size(); ++w) walls[w] = int(w);
  run->solver.track_wall_impulse(walls);
  if (spec.dem) run->coupled = std::make_unique<CoupledStepT<typename Run::Solver>>(run->solver, *spec.dem, uc, spec.coupling);
  out = std::move(run);
}

// A run whose relaxation is the constitutive law Law (lbm/rheology/select_law.hpp) of the lattice
// parameters p, with LES and per-cell fields as p and the fines ask (compose_relaxation.hpp).
// A law with a yield stress takes it per cell whenever per-cell fields exist (the fines set it:
// FinesModel::push); the field starts at the law's own yield stress.
// Instantiated per law in free_surface_run_<law>.cpp (DEBRIS_FS_LAW_RUN below).
template <class T, class Law>
void build_law_run(lbm::Geometry geo, const FreeSurfaceRunSpec& spec, const lbm::RheologyParams& p,
                   std::unique_ptr<Simulation::FluidRun>& out) {
  namespace rh = lbm::rheology;
  using PerCell = std::conditional_t<requires(Law l) { l.tau0; }, rh::PerCellYieldFields<T>, rh::PerCellFields<T>>;
  const RunFields want{p.per_cell_fields, p.per_cell_fields && PerCell::own_yield, true, p.yield_stress};
  rh::compose_relaxation<PerCell, T, true>(rh::make_law<Law>(p, spec.params.tau), p, p.per_cell_fields, [&](const auto& make) {
    using R = decltype(make(rh::CellFieldPointers<T>{}));
    finish_free_surface_run(std::make_unique<FreeSurfaceRunT<T, R>>(std::move(geo), spec.params, want, make, spec.scene->fluid.density,
                                                                    spec.walls),
                            spec, out);
  });
}

// KW = extern (declaration) or nothing (the instantiation, in the law's own file). Double
// populations only: a law's Newton solve per cell wants them, and each instantiation costs about a
// minute of compile time (coupling/free_surface_run.cpp refuses float with a law).
#define DEBRIS_FS_LAW_RUN(KW, Law)                                                                              \
  KW template void build_law_run<double, lbm::rheology::Law<double>>(lbm::Geometry, const FreeSurfaceRunSpec&, \
                                                                     const lbm::RheologyParams&,               \
                                                                     std::unique_ptr<Simulation::FluidRun>&);
DEBRIS_FS_LAW_RUN(extern, Bingham)
DEBRIS_FS_LAW_RUN(extern, PowerLaw)
DEBRIS_FS_LAW_RUN(extern, HerschelBulkley)
DEBRIS_FS_LAW_RUN(extern, HerschelBulkleyPapanastasiou)

}  // namespace coupling
