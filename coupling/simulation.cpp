#include "coupling/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "coupling/coupled_step_state.hpp"
#include "coupling/dem_setup.hpp"
#include "coupling/fluid_run.hpp"
#include "coupling/fluid_watchdog.hpp"
#include "coupling/free_surface_run.hpp"
#include "coupling/overlap_watchdog.hpp"
#include "coupling/scene_memory.hpp"
#include "dem/system_state.hpp"
#include "io/state_archive.hpp"
#include "lbm/fluid_solver_state.hpp"
#include "lbm/fluid_solver.hpp"
#include "lbm/free_surface/free_surface_solver.hpp"
#include "lbm/rheology/smagorinsky.hpp"

namespace coupling {

namespace {

[[noreturn]] void unavailable(const scene::Scene& s, const std::string& key, const std::string& what) {
  throw SimulationError(s.file + ": key '" + key + "': " + what +
                        " is not available in this version of the engine; remove it from the scene (see README, status)");
}

// Density of the breakable material (rho_s of Eq. 2 by default), or 0 without one.
double breakable_density(const dem::System& d) {
  for (const auto& m : d.materials())
    if (m.name == "breakable") return m.density;
  return 0.0;
}

// The bulk's granular front: the 90th percentile of the particle x (count based), so that the few
// spheres running ahead of the mixture do not set the front velocity of Eq. 5-6 (docs/slope_impact.md).
template <class Particles>
double bulk_front(const Particles& P) {
  if (P.size() == 0) return 0.0;
  std::vector<double> x(P.size());  // once per record, not per step
  for (std::size_t i = 0; i < P.size(); ++i) x[i] = P.x[i].x;
  const std::size_t k = std::min(P.size() - 1, std::size_t(0.9 * double(P.size())));
  std::nth_element(x.begin(), x.begin() + std::ptrdiff_t(k), x.end());
  return x[k];
}

// Face walls keep fixed ids 0..5 so records name them; obstacles follow.
const char* kFaceNames[6] = {"x_min", "x_max", "y_min", "y_max", "bed", "lid"};

}  // namespace


// The plain core (no free surface), alone or coupled to the particles through the PSM
// (coupling/coupled_step.hpp: closed or periodic boxes, e.g. settling and fluidised beds).
template <class T>
struct Simulation::FluidRunT final : Simulation::FluidRun {
  lbm::FluidSolver<T> solver;
  double rho_ref;
  using value_type = T;
  std::unique_ptr<CoupledStep<T>> coupled;  // particles, or none
  FluidRunT(lbm::Geometry g, const lbm::FluidParams& p, double rho) : solver(std::move(g), p), rho_ref(rho) {}
  void step() override {
    if (coupled) coupled->step();
    else solver.step();
  }
  bool couples_particles() const override { return bool(coupled); }
  StageTimes stage_times() const override { return coupled ? coupled->times() : StageTimes{}; }
  long steps() const override { return solver.steps_done(); }
  std::size_t cells() const override { return solver.fluid_cells(); }
  std::size_t memory() const override { return solver.memory_bytes(); }
  double mass() const override { return solver.total_mass(); }
  lbm::RheologyStats rheology() const override { return solver.rheology_stats(); }
  // Checkpoints: the solver (its per-cell fields included) and the coupled step's own state; the
  // particles are the Simulation's (dem/).
  void save(io::StateWriter& w) const override {
    solver.save_state(w, "fluid");
    if (coupled) coupled->save_state(w, "coupling");
  }
  void restore(const io::StateReader& r) override {
    solver.restore_state(r, "fluid");
    if (coupled) coupled->restore_state(r, "coupling");
  }

  void fill(Record& r, const lbm::UnitConverter& uc, int walls) const override {
    const lbm::Grid& g = solver.grid();
    double ke = 0, ux = 0, umax = 0;
    std::size_t n = 0;
    FluidCellCheck check;
    for (int z = 1; z <= g.nz; ++z)
      for (int y = 1; y <= g.ny; ++y)
        for (int x = 1; x <= g.nx; ++x) {
          const std::size_t c = g.index(x, y, z);
          if (solver.geometry().wall(c) != lbm::Geometry::kFluid) continue;
          const double rho = solver.density(c);
          const auto u = solver.velocity(c);
          const double s2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
          if (!check.ok(rho, s2, x, y, z)) continue;
          ke += 0.5 * rho * s2;
          ux += u[0];
          if (s2 > umax * umax) {
            umax = std::sqrt(s2);
            r.max_speed_at = {uc.length_to_si(x - 0.5), uc.length_to_si(y - 0.5), uc.length_to_si(z - 0.5)};
          }
          ++n;
        }
    check.throw_if_bad(solver.steps_done(), uc.steps_to_time(double(solver.steps_done())), "cells");
    const double dv = uc.dx() * uc.dx() * uc.dx();
    r.kinetic_energy = ke * rho_ref * dv * std::pow(uc.dx() / uc.dt(), 2);
    r.mean_velocity_x = n ? uc.velocity_to_si(ux / double(n)) : 0.0;
    r.max_speed = uc.velocity_to_si(umax);
    r.wall_forces.resize(walls);
    r.wall_impulses.assign(std::size_t(walls), {0.0, 0.0, 0.0});
    for (int w = 0; w < walls && w < solver.geometry().wall_count(); ++w) {
      const auto& f = solver.wall_force(w);
      r.wall_forces[w] = {uc.force_to_si(f[0]), uc.force_to_si(f[1]), uc.force_to_si(f[2])};
      const auto& i = solver.wall_impulse(w);
      r.wall_impulses[std::size_t(w)] = {uc.force_to_si(i[0]) * uc.dt(), uc.force_to_si(i[1]) * uc.dt(), uc.force_to_si(i[2]) * uc.dt()};
    }
    if (coupled) record_fines(r, coupled->fines());
  }

  // Every fluid cell (fill 1), with the solid fraction and fines of a coupled run.
  FluidFrame frame(const lbm::UnitConverter& uc) const override {
    const lbm::Grid& g = solver.grid();
    FluidFrame f;
    f.dx = uc.dx();
    f.origin = {0.5 * uc.dx(), 0.5 * uc.dx(), 0.5 * uc.dx()};  // centre of cell 1; walls at 0
    std::vector<float> E;
    if (coupled) E = solid_fraction_field(coupled->psm().coverage(), g.cells());
    const bool fines = coupled && coupled->fines().mode() != fines::Mode::off;
    for (int z = 1; z <= g.nz; ++z)
      for (int y = 1; y <= g.ny; ++y)
        for (int x = 1; x <= g.nx; ++x) {
          const std::size_t c = g.index(x, y, z);
          if (solver.geometry().wall(c) != lbm::Geometry::kFluid) continue;
          f.ijk.push_back({x - 1, y - 1, z - 1});
          f.fill.push_back(1.0f);
          const auto u = solver.velocity(c);
          f.velocity.push_back({float(uc.velocity_to_si(u[0])), float(uc.velocity_to_si(u[1])), float(uc.velocity_to_si(u[2]))});
          f.density.push_back(float(rho_ref * solver.fluid_density(c)));
          f.pressure.push_back(float(probe_pressure(solver.density(c), uc) * solver.fluid_density(c)));
          if (coupled) {
            f.solid.push_back(E[c]);
            f.fines.push_back(fines ? float(coupled->fines().fraction(c)) : 0.0f);
          }
        }
    return f;
  }

  void probe(const scene::Probe& p, const lbm::UnitConverter& uc, std::vector<double>& out) const override {
    const lbm::Grid& g = solver.grid();
    const auto q = probe_cell(g, p.position, uc.dx());
    const std::size_t c = g.index(q[0], q[1], q[2]);
    const bool fluid = solver.geometry().wall(c) == lbm::Geometry::kFluid;
    if (p.kind == "pressure")  // mean over the patch's fluid cells (the one cell without a patch)
      out.push_back(probe_patch_mean(
          g, p, uc.dx(), [&](std::size_t k) { return solver.geometry().wall(k) != lbm::Geometry::kFluid; },
          [&](std::size_t k) { return probe_pressure(solver.density(k), uc) * solver.fluid_density(k); }));
    else if (p.kind == "velocity") {
      const auto u = fluid ? solver.velocity(c) : std::array<double, 3>{0, 0, 0};
      for (double v : u) out.push_back(uc.velocity_to_si(v));
    } else if (p.kind == "fines") out.push_back(coupled && fluid && coupled->fines().mode() != fines::Mode::off ? coupled->fines().fraction(c) : 0.0);
  }

  Profile profile(const lbm::UnitConverter& uc) const override {
    const lbm::Grid& g = solver.grid();
    Profile p;
    for (int z = 1; z <= g.nz; ++z) {
      double s = 0;
      int n = 0;
      for (int y = 1; y <= g.ny; ++y)
        for (int x = 1; x <= g.nx; ++x) {
          const std::size_t c = g.index(x, y, z);
          if (solver.geometry().wall(c) != lbm::Geometry::kFluid) continue;
          s += solver.velocity(c)[0];
          ++n;
        }
      p.z.push_back(uc.length_to_si(z - 0.5));
      p.u_x.push_back(n ? uc.velocity_to_si(s / n) : 0.0);
    }
    return p;
  }
};

Simulation::Simulation(const scene::Scene& s) : scene_(s) {
  const auto& e = s.effects;
  if (e.fluid && e.particles && !e.free_surface && e.fines != "off" && s.coupling.fines_rheology == "viscosity_and_yield")
    unavailable(s, "fines.rheology", "\"viscosity_and_yield\" without effects.free_surface (the plain core holds no per-cell "
                                     "yield stress; fines.rheology = \"viscosity\" is available)");

  const auto cap = scene::memory_cap();  // before anything is allocated (coupling/scene_memory.hpp)
  scene::check_size(s, cap.bytes, "of " + cap.source);
  if (e.particles) {
    auto d = build_dem(s);
    dem_ = std::move(d.system);
    dem_dt_ = d.dt;
    packing_report_ = d.packing_report;
    for (const auto& w : dem_->walls()) solid_wall_names_.push_back(w.name);
  }
  if (!e.fluid) {
    total_steps_ = long(std::ceil(s.time.end / dem_dt_ - 1e-9));
    return;
  }
  const double nu = s.fluid.kinematic_viscosity();
  units_ = std::make_unique<lbm::UnitConverter>(
      s.time.dt > 0 ? lbm::UnitConverter(s.domain.dx, s.time.dt, s.fluid.density)
                    : lbm::UnitConverter::from_lattice_velocity(s.domain.dx, s.time.max_velocity, s.time.lattice_velocity,
                                                                s.fluid.density));
  const auto model = s.collision.model == "bgk" ? lbm::CollisionModel::bgk : lbm::CollisionModel::trt;
  try {
    stability_ = lbm::check_stability(*units_, nu, s.time.max_velocity, model, s.rheology.smagorinsky);
  } catch (const lbm::UnitsError& err) {
    throw SimulationError(s.file + ": " + err.what());
  }
  total_steps_ = long(std::ceil(units_->time_to_steps(s.time.end) - 1e-9));

  const auto n = s.cells();
  lbm::Geometry geo(lbm::Grid(n[0], n[1], n[2]), s.domain.periodic, {0, 1, 2, 3, 4, 5});
  wall_names_.assign(kFaceNames, kFaceNames + 6);
  for (std::size_t k = 0; k < s.domain.obstacles.size(); ++k) {
    const auto& o = s.domain.obstacles[k];
    int lo[3], hi[3];
    for (int d = 0; d < 3; ++d) {  // cells whose centres lie inside the box
      lo[d] = int(std::ceil(o.min[d] / s.domain.dx - 0.5)) + 1;
      hi[d] = int(std::floor(o.max[d] / s.domain.dx - 0.5)) + 1;
      if (hi[d] < lo[d]) throw SimulationError(s.file + ": obstacle '" + o.name + "' covers no cell centre at dx = " +
                                               std::to_string(s.domain.dx) + " m; make it at least one cell thick");
    }
    geo.set_solid_box(lo[0], hi[0], lo[1], hi[1], lo[2], hi[2], std::uint16_t(6 + k));
    wall_names_.push_back(o.name);
  }

  lbm::FluidParams p;
  p.model = model;
  p.magic = s.collision.magic;
  p.tau = stability_.tau;
  p.gravity = units_->acceleration_to_lattice(s.domain.gravity_vector());
  // Plain fluid, fluid.hydrostatic = "in_pressure": gravity along walled axes goes into the pressure
  std::array<double, 3> g_in_pressure{};
  if (!e.free_surface && s.fluid.hydrostatic == "in_pressure")
    for (int d = 0; d < 3; ++d)
      if (!s.domain.periodic[d]) {
        g_in_pressure[d] = s.domain.gravity_vector()[d];
        p.gravity[d] = 0.0;
      }
  if (e.rheology != "newtonian") {
    p.rheology = scene::to_lattice(s.rheology, *units_, s.file);
  } else if (s.rheology.smagorinsky) {  // Newtonian + LES: the molecular viscosity comes from tau
    p.rheology.smagorinsky = true;
    p.rheology.smagorinsky_constant = s.rheology.smagorinsky_constant;
  }
  const bool plain_coupled = dem_ && !e.free_surface;
  if (plain_coupled && e.fines != "off") {  // the fines set rho_f and the viscosity multiplier per cell
    p.rheology.per_cell_fields = true;
    p.rheology.tau_min = s.rheology.tau_min;
    p.rheology.tau_max = s.rheology.tau_max;
  }
  const std::array<double, 3> u0{units_->velocity_to_lattice(s.fluid.initial_velocity[0]),
                                 units_->velocity_to_lattice(s.fluid.initial_velocity[1]),
                                 units_->velocity_to_lattice(s.fluid.initial_velocity[2])};
  // At rest under gravity: the hydrostatic density along each walled axis (rho = 1 + 3 g.(r - r_c),
  // p = rho / 3; its mean is 1), so that a closed tank starts in balance and not with a pressure
  // wave; a periodic axis carries no gradient (its component of g drives the flow).
  const auto nc = s.cells();
  std::array<double, 3> g_static{};
  for (int d = 0; d < 3; ++d) g_static[d] = s.domain.periodic[d] ? 0.0 : p.gravity[d];
  auto init = [&](auto& run) {
    run->solver.initialize([&](int x, int y, int z, double& rho, std::array<double, 3>& u) {
      const double r[3] = {x - 0.5 * (nc[0] + 1), y - 0.5 * (nc[1] + 1), z - 0.5 * (nc[2] + 1)};
      rho = 1.0 + 3.0 * (g_static[0] * r[0] + g_static[1] * r[1] + g_static[2] * r[2]);
      u = u0;
    });
    if (run->solver.geometry().wall_count() > 5)
      run->solver.set_wall_velocity(5, {units_->velocity_to_lattice(s.fluid.lid_velocity[0]),
                                      units_->velocity_to_lattice(s.fluid.lid_velocity[1]),
                                      units_->velocity_to_lattice(s.fluid.lid_velocity[2])});
  };
  if (e.free_surface) {
    lbm::FreeSurfaceParams fp;
    fp.model = model;
    fp.magic = s.collision.magic;
    fp.tau = stability_.tau;
    fp.gravity = p.gravity;
    fp.reconstruction = s.free_surface.reconstruction;
    fp.hysteresis = s.free_surface.hysteresis;
    fp.isolated_fill = s.free_surface.isolated_fill;
    fp.isolated_liquid_neighbours = s.free_surface.isolated_liquid_neighbours;
    fp.interface_speed_limit = units_->velocity_to_lattice(s.free_surface.interface_max_speed);
    fp.surface_at_fill = s.free_surface.surface_at_fill;
    fp.stress_at_surface = s.free_surface.stress_at_surface;
    fp.free_slip_bed = s.free_surface.free_slip_bed;
    if (s.parallel.always) fp.parallel = lbm::ParallelThresholds::always();
    FreeSurfaceRunSpec spec;
    spec.scene = &s;
    spec.units = units_.get();
    spec.params = fp;
    spec.rheology = p.rheology;
    spec.rheology.tau_min = s.rheology.tau_min;  // the scene's bounds in every path
    spec.rheology.tau_max = s.rheology.tau_max;
    spec.walls = int(wall_names_.size());
    if (dem_) {
      spec.dem = dem_.get();
      spec.coupling = scene::coupling_params(s.coupling, s.fluid.density, breakable_density(*dem_), s.fluid.viscosity);
      if (!(spec.coupling.dem_dt_max > 0.0)) spec.coupling.dem_dt_max = dem_dt_;  // the scene's DEM step at most
      spec.coupling.psm.parallel = fp.parallel;
      spec.coupling.fines.parallel_cells = fp.parallel.fines_cells;
      if (s.rheology.model == lbm::RheologyModel::bingham || s.rheology.model == lbm::RheologyModel::herschel_bulkley)
        spec.coupling.fines.base_yield = s.rheology.yield_stress;
    }
    fluid_ = make_free_surface_run(std::move(geo), spec);
  } else {
    auto plain = [&](auto run) {
      init(run);
      run->relaxation = p.rheology.active() ? p.rheology.describe() : "newtonian, constant tau";
      if (plain_coupled) {
        auto cp = scene::coupling_params(s.coupling, s.fluid.density, breakable_density(*dem_), s.fluid.viscosity);
        if (!(cp.dem_dt_max > 0.0)) cp.dem_dt_max = dem_dt_;  // the scene's DEM step at most
        cp.gravity_in_pressure = g_in_pressure;
        if (s.parallel.always) cp.psm.parallel = lbm::ParallelThresholds::always();
        cp.fines.parallel_cells = cp.psm.parallel.fines_cells;
        using Run = typename decltype(run)::element_type;
        run->coupled = std::make_unique<CoupledStep<typename Run::value_type>>(run->solver, *dem_, *units_, cp);
      }
      fluid_ = std::move(run);
    };
    if (s.collision.precision == "float") plain(std::make_unique<FluidRunT<float>>(std::move(geo), p, s.fluid.density));
    else plain(std::make_unique<FluidRunT<double>>(std::move(geo), p, s.fluid.density));
  }
  mass0_ = fluid_->mass();
}

Simulation::~Simulation() = default;

std::string Simulation::relaxation() const { return fluid_ ? fluid_->relaxation : std::string(); }

long Simulation::steps_done() const { return fluid_ ? fluid_->steps() : dem_steps_; }
double Simulation::time() const { return fluid_ ? units_->steps_to_time(double(steps_done())) : dem_->time(); }
std::size_t Simulation::cells() const { return fluid_ ? fluid_->cells() : dem_->particles().size(); }
std::size_t Simulation::memory_bytes() const { return fluid_ ? fluid_->memory() : 0; }

void Simulation::step() {
  if (fluid_) {
    fluid_->step();  // coupled: also the sub-cycled DEM steps and the fines
  } else {
    dem_->step(dem_dt_);
    ++dem_steps_;
  }
}

std::vector<ProbeColumn> Simulation::probe_columns() const {
  std::vector<ProbeColumn> c;
  for (const auto& p : scene_.probes) {
    const std::string at = " at (" + std::to_string(p.position[0]) + ", " + std::to_string(p.position[1]) +
                           (p.kind == "level" ? "" : ", " + std::to_string(p.position[2])) + ") m, channel frame";
    const std::string n = "probe_" + p.name;
    if (p.kind == "level") c.push_back({n + "_level", "m", "liquid column height (sum of fill, normal to the bed)" + at});
    else if (p.kind == "pressure") c.push_back({n + "_p", "Pa", "gauge pressure of the cell" + at});
    else if (p.kind == "fines") c.push_back({n + "_fines", "1", "fines volume fraction of the cell" + at});
    else
      for (const char* ax : {"x", "y", "z"}) c.push_back({n + "_u" + ax, "m/s", std::string("fluid velocity u_") + ax + at});
  }
  return c;
}

void Simulation::track_wall_impulse(const std::vector<std::string>& walls) {
  std::vector<int> ids;
  for (const auto& n : walls) {
    const auto it = std::find(wall_names_.begin(), wall_names_.end(), n);
    if (it == wall_names_.end()) throw SimulationError(scene_.file + ": no wall named '" + n + "' to track");
    ids.push_back(int(it - wall_names_.begin()));
  }
  if (fluid_) fluid_->track_walls(ids);
}

std::vector<double> Simulation::probe_values() const {
  std::vector<double> v;
  if (fluid_)
    for (const auto& p : scene_.probes) fluid_->probe(p, *units_, v);
  return v;
}

Record Simulation::record() const {
  Record r;
  r.time = time();
  r.probes = probe_values();
  if (fluid_) {
    fluid_->fill(r, *units_, int(wall_names_.size()));
    r.mass_error = (fluid_->mass() - mass0_) / mass0_;
    const auto rs = fluid_->rheology();
    r.tau_capped = double(rs.capped);
    r.tau_clamped = double(rs.clamped());
    std::ostringstream o;
    if (!(std::fabs(r.mass_error) <= scene_.watchdog.max_mass_drift))
      o << "watchdog: t = " << r.time << " s (step " << steps_done() << "): the fluid mass drifted by " << r.mass_error
        << " (relative), beyond watchdog.max_mass_drift = " << scene_.watchdog.max_mass_drift
        << ". Likely cause: a leak through the boundaries or an instability starting (check max_speed in the series)";
    else if (rs.cells > 0 && r.tau_clamped > scene_.watchdog.max_clamped_share * double(rs.cells))
      o << "watchdog: t = " << r.time << " s (step " << steps_done() << "): tau was clamped in " << r.tau_clamped << " of "
        << rs.cells << " cells, more than watchdog.max_clamped_share = " << scene_.watchdog.max_clamped_share
        << ". Likely cause: the rheology asks for viscosities the lattice cannot hold at this dt and dx "
           "(raise rheology.tau_max, lower the viscosity cap, or refine dt)";
    if (!o.str().empty()) throw WatchdogError(o.str());
  }
  if (dem_) {
    const auto& P = dem_->particles();
    for (const auto& w : dem_->walls()) {
      r.solid_wall_forces.push_back({w.force.x, w.force.y, w.force.z});
      r.solid_wall_impulses.push_back({w.impulse.x, w.impulse.y, w.impulse.z});
    }
    r.kinetic_energy_solid = dem_->kinetic_energy();
    r.particles = double(P.size());
    r.broken_volume = dem_->broken_volume();
    r.solid_volume = dem_->solid_volume();
    double fx = 0;
    std::size_t bad = P.size();
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (!std::isfinite(P.x[i].x + P.x[i].y + P.x[i].z + P.v[i].x + P.v[i].y + P.v[i].z)) { bad = i; break; }
      fx = std::max(fx, P.x[i].x);
    }
    if (bad < P.size()) {
      std::ostringstream o;
      o << "watchdog: t = " << r.time << " s: particle id " << P.id[bad] << " has a non-finite position or velocity. "
        << "Likely cause: the DEM step is too large for the contact stiffness (lower particles.dt or particles.young_scale)";
      throw WatchdogError(o.str());
    }
    r.front_x = fx;
    r.front_x_bulk = bulk_front(P);
    const std::string ov = overlap_message(deepest_overlap(*dem_), scene_.watchdog.max_overlap, steps_done(), r.time);
    if (!ov.empty()) throw WatchdogError(ov);
  }
  return r;
}

void Simulation::save_state(io::StateWriter& w) const {
  w.put_value("simulation/steps_done", std::int64_t(steps_done()));
  w.put_value("simulation/dem_steps", std::int64_t(dem_steps_));
  w.put_value("simulation/mass0", mass0_);
  if (fluid_) fluid_->save(w);
  if (dem_) dem_->save_state(w);
}

void Simulation::restore_state(const io::StateReader& r) {
  dem_steps_ = long(r.value<std::int64_t>("simulation/dem_steps"));
  mass0_ = r.value<double>("simulation/mass0");
  if (fluid_) fluid_->restore(r);
  if (dem_) dem_->restore_state(r);
  if (r.value<std::int64_t>("simulation/steps_done") != steps_done())
    throw SimulationError("checkpoint: restored step count differs from the stored one (damaged checkpoint)");
}

Simulation::Depth Simulation::flow_depth(double x) const {
  Depth d;
  if (fluid_ && has_free_surface()) d.liquid = fluid_->liquid_depth(int(std::floor(x / units_->dx())) + 1, *units_);
  if (dem_) {
    const auto& P = dem_->particles();
    double rmax = 0;
    for (std::size_t i = 0; i < P.size(); ++i) rmax = std::max(rmax, P.radius[i]);
    std::vector<double> top;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (std::fabs(P.x[i].x - x) <= rmax) top.push_back(P.x[i].z + P.radius[i]);
    if (!top.empty()) {
      const std::size_t k = top.size() - 1 - top.size() / 10;  // the 90th percentile
      std::nth_element(top.begin(), top.begin() + std::ptrdiff_t(k), top.end());
      d.granular = top[k];
    }
  }
  return d;
}

bool Simulation::couples_particles() const { return fluid_ && fluid_->couples_particles(); }
StageTimes Simulation::stage_times() const { return fluid_ ? fluid_->stage_times() : StageTimes{}; }

Profile Simulation::profile() const { return fluid_ ? fluid_->profile(*units_) : Profile{}; }

FluidFrame Simulation::fluid_frame() const { return fluid_ ? fluid_->frame(*units_) : FluidFrame{}; }

ParticleFrame Simulation::particle_frame() const {
  ParticleFrame f;
  if (!dem_) return f;
  const auto& P = dem_->particles();
  for (std::size_t i = 0; i < P.size(); ++i) {
    f.x.push_back(P.x[i].x); f.y.push_back(P.x[i].y); f.z.push_back(P.x[i].z);
    f.vx.push_back(P.v[i].x); f.vy.push_back(P.v[i].y); f.vz.push_back(P.v[i].z);
    f.radius.push_back(P.radius[i]);
    f.type.push_back(P.breakable[i] ? 1.0 : 0.0);
  }
  return f;
}

}  // namespace coupling
