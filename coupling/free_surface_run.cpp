#include "coupling/free_surface_run.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "coupling/coupled_step_state.hpp"
#include "coupling/fluid_watchdog.hpp"
#include "coupling/fluid_run.hpp"
#include "io/state_archive.hpp"
#include "lbm/free_surface/free_surface_state.hpp"
#include "lbm/rheology/smagorinsky.hpp"

namespace coupling {

namespace {

// Only liquid and interface cells are counted and checked; gas costs nothing. Relax is the
// Newtonian or the Smagorinsky provider, with per-cell fields when the fines need them.
template <class T, class Relax>
struct FreeSurfaceRunT final : Simulation::FluidRun {
  using Solver = lbm::FreeSurfaceSolver<T, Relax>;
  std::vector<T> mult, dens;  // viscosity multiplier and rho_f/rho_ref per cell (fines), else empty
  Solver solver;
  double rho_ref;
  int walls;
  std::unique_ptr<CoupledStepT<Solver>> coupled;  // particles, or none
  template <class MakeRelax>
  FreeSurfaceRunT(lbm::Geometry g, const lbm::FreeSurfaceParams& p, bool fields, MakeRelax make_relax, double rho, int nwalls)
      : mult(fields ? g.grid().cells() : 0, T(1)), dens(fields ? g.grid().cells() : 0, T(1)),
        solver(std::move(g), p, make_relax(mult.data(), dens.data())), rho_ref(rho), walls(nwalls) {
    if (fields) solver.attach_fluid_fields(mult.data(), dens.data());
  }
  void step() override {
    if (coupled) coupled->step();
    else solver.step();
  }
  bool couples_particles() const override { return bool(coupled); }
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
  double mass() const override { return solver.total_mass(); }
  // Checkpoints: the solver, the per-cell fields the fines set (caller-owned, so not the solver's)
  // and the coupled step's own state; the particles are the Simulation's (dem/).
  void save(io::StateWriter& w) const override {
    solver.save_state(w, "free_surface");
    if (!mult.empty()) {
      w.put("free_surface/viscosity_multiplier", mult);
      w.put("free_surface/fluid_density", dens);
    }
    if (coupled) coupled->save_state(w, "coupling");
  }
  void restore(const io::StateReader& r) override {
    solver.restore_state(r, "free_surface");
    if (!mult.empty()) {  // in place: the solver and the relaxation hold pointers to them
      r.get("free_surface/viscosity_multiplier", mult.data(), mult.size());
      r.get("free_surface/fluid_density", dens.data(), dens.size());
    }
    if (coupled) coupled->restore_state(r, "coupling");
  }
  lbm::RheologyStats rheology() const override { return {}; }

  void fill(Record& r, const lbm::UnitConverter& uc, int nwalls) const override {
    double ke = 0, ux = 0, umax = 0, front = 0;
    std::size_t n = 0;
    FluidCellCheck check;
    solver.for_each_active([&](std::size_t c, int x, int y, int z) {
      const double rho = solver.density(c);
      const auto u = solver.velocity(c);
      const double s2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
      if (!check.ok(rho, s2, x, y, z)) return;
      const double eps = std::clamp(solver.fill(c), 0.0, 1.0);
      ke += 0.5 * rho * eps * s2;
      ux += u[0];
      umax = std::max(umax, std::sqrt(s2));
      if (eps >= 0.5) front = std::max(front, double(x) - 0.5);
      ++n;
    });
    check.throw_if_bad(solver.steps_done(), uc.steps_to_time(double(solver.steps_done())), "liquid/interface cells");
    const double dv = uc.dx() * uc.dx() * uc.dx();
    r.kinetic_energy = ke * rho_ref * dv * std::pow(uc.dx() / uc.dt(), 2);
    r.mean_velocity_x = n ? uc.velocity_to_si(ux / double(n)) : 0.0;
    r.max_speed = uc.velocity_to_si(umax);
    r.front_x_liquid = uc.length_to_si(front);
    r.wall_forces.resize(nwalls);
    for (int w = 0; w < nwalls && w < solver.geometry().wall_count(); ++w) {
      const auto f = solver.wall_force(w);
      r.wall_forces[w] = {uc.force_to_si(f[0]), uc.force_to_si(f[1]), uc.force_to_si(f[2])};
    }
    if (coupled && coupled->fines().mode() != fines::Mode::off) {
      const auto st = coupled->fines().stats();
      r.fines_volume = coupled->fines().fines_volume();
      r.fines_mean_v = st.mean_v;
      r.fines_max_v = st.max_v;
      r.fines_cells = double(st.cells);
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
    });
    if (coupled) {  // fines fraction v and solid fraction E per active voxel
      std::vector<float> E(solver.grid().cells(), 0.0f);
      const auto& cov = coupled->psm().coverage();
      for (const auto& sp : cov.covered)
        for (std::uint32_t k = 0; k < sp.length; ++k) E[sp.start + k] = float(cov.E[sp.slot + k]);
      solver.for_each_active([&](std::size_t c, int, int, int) {
        f.solid.push_back(E[c]);
        f.fines.push_back(float(coupled->fines().fraction(c)));
      });
    }
    return f;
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


// Relaxation providers: Newtonian (constant tau) or Smagorinsky; with per-cell fields the
// Smagorinsky form with the cell scale a = M / rho_f (C_s = 0: Newtonian with per-cell viscosity).
template <class T>
void build(lbm::Geometry geo, const FreeSurfaceRunSpec& spec, std::unique_ptr<Simulation::FluidRun>& out) {
  const scene::Scene& s = *spec.scene;
  const lbm::UnitConverter& uc = *spec.units;
  const auto& fp = spec.params;
  const double dx = s.domain.dx;
  const std::array<double, 3> u0{uc.velocity_to_lattice(s.fluid.initial_velocity[0]), uc.velocity_to_lattice(s.fluid.initial_velocity[1]),
                                 uc.velocity_to_lattice(s.fluid.initial_velocity[2])};
  auto liquid_init = [&](int x, int y, int z, double& fill, double& rho, std::array<double, 3>& u) {
    const double c[3] = {(x - 0.5) * dx, (y - 0.5) * dx, (z - 0.5) * dx};
    fill = 0.0;
    for (const auto& b : s.fluid.liquid)
      if (c[0] > b[0][0] && c[0] < b[1][0] && c[1] > b[0][1] && c[1] < b[1][1] && c[2] > b[0][2] && c[2] < b[1][2]) fill = 1.0;
    rho = 1.0;
    u = fill > 0 ? u0 : std::array<double, 3>{0.0, 0.0, 0.0};
  };
  const bool fields = spec.dem && spec.coupling.fines.mode != fines::Mode::off;
  auto finish = [&](auto run) {
    run->solver.initialize(liquid_init);
    if (spec.dem) run->coupled = std::make_unique<CoupledStepT<typename decltype(run)::element_type::Solver>>(
                      run->solver, *spec.dem, uc, spec.coupling);
    out = std::move(run);
  };
  const double cs = s.rheology.smagorinsky ? s.rheology.smagorinsky_constant : 0.0;
  if (fields) {
    using R = lbm::SmagorinskyOmega<T, lbm::rheology::PerCellFields<T>>;
    auto make = [&](T* m, T* d) { return R{T((fp.tau - 0.5) / 3.0), T(3.0 * cs * cs), T(0.5 + 1e-9), T(1e3), {m, d}, {}}; };
    finish(std::make_unique<FreeSurfaceRunT<T, R>>(std::move(geo), fp, true, make, s.fluid.density, spec.walls));
  } else if (s.rheology.smagorinsky) {
    auto make = [&](T*, T*) { return lbm::make_smagorinsky<T>(fp.tau, cs); };
    finish(std::make_unique<FreeSurfaceRunT<T, decltype(make(nullptr, nullptr))>>(std::move(geo), fp, false, make, s.fluid.density,
                                                                                  spec.walls));
  } else {
    auto make = [&](T*, T*) { return lbm::ConstantOmega<T>{T(1.0 / fp.tau)}; };
    finish(std::make_unique<FreeSurfaceRunT<T, lbm::ConstantOmega<T>>>(std::move(geo), fp, false, make, s.fluid.density, spec.walls));
  }
}

}  // namespace

std::unique_ptr<Simulation::FluidRun> make_free_surface_run(lbm::Geometry geometry, const FreeSurfaceRunSpec& spec) {
  std::unique_ptr<Simulation::FluidRun> out;
  if (spec.scene->collision.precision == "float") build<float>(std::move(geometry), spec, out);
  else build<double>(std::move(geometry), spec, out);
  return out;
}

}  // namespace coupling
