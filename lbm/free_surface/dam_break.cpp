#include "lbm/free_surface/dam_break.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "lbm/free_surface/free_surface_solver.hpp"
#include "lbm/rheology/select_newtonian.hpp"

namespace lbm::fs {

UnitConverter dam_break_units(const DamBreakSetup& s) {
  if (!(s.a > 0) || !(s.cells_per_a >= 2)) throw std::invalid_argument("dam break: a must be positive and cells_per_a >= 2");
  const double dx = s.a / s.cells_per_a;
  return UnitConverter::from_lattice_velocity(dx, s.max_velocity, s.lattice_velocity, s.density);
}

namespace {

template <class Solver>
DamBreakSample measure(const Solver& sv, const DamBreakSetup& s, const UnitConverter& uc, double m0) {
  const Grid& g = sv.grid();
  DamBreakSample r;
  r.step = sv.steps_done();
  r.t = uc.steps_to_time(double(r.step));
  const double n = std::sqrt(s.n2);
  r.tau = r.t * std::sqrt(s.gravity / s.a);
  r.T = n * r.tau;
  double front = 0.0, h = 0.0;
  for (int y = 1; y <= g.ny; ++y) {
    // front: farthest bed cell with fill >= 1/2, interpolated to the 1/2 crossing
    double pos = 0.0;
    for (int x = g.nx; x >= 1; --x) {
      const double e = sv.fill(g.index(x, y, 1));
      if (e < 0.5) continue;
      pos = x - 0.5;  // centre of cell x, measured from the back wall at x = 1/2
      if (x < g.nx) {
        const double e1 = sv.fill(g.index(x + 1, y, 1));
        pos += (e - 0.5) / std::max(e - e1, 1e-12);
        pos = std::min(pos, double(x) + 0.5);
      } else {
        pos = x;  // touching the far wall
      }
      break;
    }
    front += pos;
    double col = 0.0;
    for (int z = 1; z <= g.nz; ++z) col += sv.fill(g.index(1, y, z));
    h += col;
  }
  front /= g.ny;
  h /= g.ny;
  for (const DamBreakGauge& q : s.gauges) {  // the gauges, each the mean over the span
    const int x = std::clamp(int(std::floor(uc.length_to_lattice(q.x))) + 1, 1, g.nx);
    const int z = std::clamp(int(std::floor(uc.length_to_lattice(q.z))) + 1, 1, g.nz);
    if (q.kind == DamBreakGauge::Kind::level) {  // liquid column height at x (sum of fill)
      double col = 0.0;
      for (int y = 1; y <= g.ny; ++y)
        for (int zz = 1; zz <= g.nz; ++zz) col += std::clamp(sv.fill(g.index(x, y, zz)), 0.0, 1.0);
      r.gauge_values.push_back(uc.length_to_si(col / g.ny));
      continue;
    }
    double p = 0.0, u[3] = {0.0, 0.0, 0.0};
    for (int y = 1; y <= g.ny; ++y) {
      const std::size_t c = g.index(x, y, z);
      if (!(sv.flag(c) & (kLiquid | kInterface))) continue;  // gas: the atmosphere, at rest
      p += uc.pressure_to_si((sv.density(c) - 1.0) / 3.0);
      const auto v = sv.velocity(c);
      for (int d = 0; d < 3; ++d) u[d] += uc.velocity_to_si(v[std::size_t(d)]);
    }
    if (q.kind == DamBreakGauge::Kind::pressure) r.gauge_values.push_back(p / g.ny);
    else
      for (double v : u) r.gauge_values.push_back(v / g.ny);
  }
  r.Z = uc.length_to_si(front) / s.a;
  r.H = uc.length_to_si(h) / (s.n2 * s.a);
  r.mass = sv.total_mass();
  r.mass_drift = (r.mass - m0) / m0;
  const auto inv = sv.invariants();
  r.liquid = inv.liquid;
  r.interface = inv.interface;
  r.liquid_touching_gas = inv.liquid_touching_gas;
  r.min_fill = inv.min_interface_fill;
  r.max_fill = inv.max_interface_fill;
  r.max_held_excess = inv.max_held_excess;
  r.finite = inv.finite;
  double umax = 0.0;
  sv.for_each_active([&](std::size_t cell, int, int, int) {
    const auto u = sv.velocity(cell);
    umax = std::max(umax, std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
  });
  r.max_speed = uc.velocity_to_si(umax);
  return r;
}

template <class Solver>
ActiveCells snapshot(const Solver& sv, const UnitConverter& uc) {
  ActiveCells a;
  a.dx = uc.dx();
  a.origin = {0.5 * uc.dx(), 0.5 * uc.dx(), 0.5 * uc.dx()};  // cell 1 centre, back wall / bed at 0
  sv.for_each_active([&](std::size_t cell, int x, int y, int z) {
    a.ijk.push_back({x - 1, y - 1, z - 1});
    a.fill.push_back(float(sv.flag(cell) == kLiquid ? 1.0 : sv.fill(cell)));
    const auto u = sv.velocity(cell);
    a.velocity.push_back({float(uc.velocity_to_si(u[0])), float(uc.velocity_to_si(u[1])), float(uc.velocity_to_si(u[2]))});
    a.density.push_back(float(uc.density_to_si(sv.density(cell))));
    a.type.push_back(sv.flag(cell));
  });
  return a;
}

// make: the selector's factory of the relaxation provider (lbm/rheology/select_newtonian.hpp), given
// the run's state bytes (clamp counts).
template <class T, class MakeRelax>
DamBreakResult run_impl(const DamBreakSetup& s, const UnitConverter& uc, const StabilityReport& rep, const MakeRelax& make,
                        const SampleCallback& on_sample, const FrameCallback& on_frame) {
  DamBreakResult res;
  res.stability = rep;
  res.dx = uc.dx();
  res.dt = uc.dt();
  res.tau0 = rep.tau;
  const int nx = int(std::lround(s.length / uc.dx())), nz = int(std::lround(s.height / uc.dx()));
  const int ny = s.span_cells;
  res.nx = nx; res.ny = ny; res.nz = nz;
  const double col_w = s.a / uc.dx(), col_h = s.n2 * s.a / uc.dx();
  if (nx < col_w + 2 || nz < col_h + 1) throw std::invalid_argument("dam break: the tank must be longer than a and higher than n^2 a");
  FreeSurfaceParams p;
  p.model = s.model;
  p.magic = s.magic;
  p.tau = rep.tau;
  p.gravity = {0.0, 0.0, -uc.acceleration_to_lattice(s.gravity)};
  p.reconstruction = s.reconstruction;
  p.hysteresis = s.hysteresis;
  p.isolated_fill = s.isolated_fill;
  p.isolated_liquid_neighbours = s.isolated_liquid_neighbours;
  p.interface_speed_limit = uc.velocity_to_lattice(s.interface_max_speed);
  p.surface_at_fill = s.surface_at_fill;
  p.stress_at_surface = s.stress_at_surface;
  p.free_slip_bed = s.free_slip_bed;
  // Walls: back x_min (0), far x_max (1), bed z_min (2), lid z_max (3); periodic span.
  Geometry geo(Grid(nx, ny, nz), {false, true, false}, {0, 1, 2, 2, 2, 3});
  std::vector<std::uint8_t> state(geo.grid().cells(), std::uint8_t(0));  // rheology::CellState per cell
  const auto relax = make(rheology::CellFieldPointers<T>{nullptr, nullptr, nullptr, state.data()});
  using Relax = std::remove_const_t<decltype(relax)>;
  FreeSurfaceSolver<T, Relax> sv(std::move(geo), p, relax);
  const double g_lb = -p.gravity[2];
  sv.initialize([&](int x, int, int z, double& fill, double& rho, std::array<double, 3>& u) {
    const double fx = std::clamp(col_w - (x - 1), 0.0, 1.0), fz = std::clamp(col_h - (z - 1), 0.0, 1.0);
    fill = fx * fz;
    // Hydrostatic column at rest before the release: p = p_G + rho g (h - z), p = c_s^2 rho.
    rho = 1.0 + 3.0 * g_lb * std::max(0.0, col_h - (z - 0.5));
    u = {0.0, 0.0, 0.0};
  });
  const double m0 = sv.total_mass();
  const double T_per_step = std::sqrt(s.n2) * uc.dt() * std::sqrt(s.gravity / s.a);
  const long end = long(std::ceil(s.end_T / T_per_step));
  const long sample_every = std::max(1L, long(std::lround(s.sample_dT / T_per_step)));
  const long frame_every = s.frame_dT > 0 ? std::max(1L, long(std::lround(s.frame_dT / T_per_step))) : 0;
  auto record = [&] {
    DamBreakSample m = measure(sv, s, uc, m0);
    if constexpr (records_state<Relax>::value) {
      const std::size_t nc = state.size();
      std::size_t clamped = 0;
#pragma omp parallel for reduction(+ : clamped) schedule(static)
      for (std::size_t c = 0; c < nc; ++c)
        clamped += (sv.flag(c) & (kLiquid | kInterface)) && (state[c] & (rheology::kClampedHigh | rheology::kClampedLow));
      m.clamped = clamped;
    }
    res.max_mass_drift = std::max(res.max_mass_drift, std::fabs(m.mass_drift));
    res.max_liquid_touching_gas = std::max(res.max_liquid_touching_gas, m.liquid_touching_gas);
    if (m.interface > 0) {
      res.min_fill = std::min(res.min_fill, m.min_fill);
      res.max_fill = std::max(res.max_fill, m.max_fill);
    }
    res.finite = res.finite && m.finite;
    res.samples.push_back(m);
    if (on_sample) on_sample(m);
    if (on_frame && frame_every > 0 && sv.steps_done() % frame_every == 0) on_frame(m, snapshot(sv, uc));
    return m.finite;
  };
  const auto t0 = std::chrono::steady_clock::now();
  record();
  for (long n = 1; n <= end; ++n) {
    sv.step();
    if (n % sample_every == 0 || n == end || (frame_every > 0 && n % frame_every == 0))
      if (!record()) break;
  }
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.steps = sv.steps_done();
  return res;
}

template <class T>
DamBreakResult run_precision(const DamBreakSetup& s, const UnitConverter& uc, const StabilityReport& rep,
                             const SampleCallback& on_sample, const FrameCallback& on_frame) {
  // the relaxation by the selector of every solver (lbm/rheology/select_newtonian.hpp), tau bounds
  // from the scene ([rheology] tau_min, tau_max), clamp counts from the state bytes
  RheologyParams rp;
  rp.smagorinsky = s.smagorinsky;
  rp.smagorinsky_constant = s.smagorinsky_constant;
  rp.tau_min = s.tau_min;
  rp.tau_max = s.tau_max;
  DamBreakResult res;
  rheology::select_newtonian<T, rheology::CellFlags, false>(rp, rep.tau, [&](const auto& make) {
    res = run_impl<T>(s, uc, rep, make, on_sample, on_frame);
  });
  return res;
}

}  // namespace

DamBreakResult run_dam_break(const DamBreakSetup& s, const SampleCallback& on_sample, const FrameCallback& on_frame) {
  if (s.span_cells < 1) throw std::invalid_argument("dam break: span_cells must be >= 1");
  if (!(s.end_T > 0) || !(s.sample_dT > 0)) throw std::invalid_argument("dam break: end_T and sample_dT must be positive");
  const UnitConverter uc = dam_break_units(s);
  const StabilityReport rep = check_stability(uc, s.viscosity / s.density, s.max_velocity, s.model, s.smagorinsky);
  return s.single_precision ? run_precision<float>(s, uc, rep, on_sample, on_frame)
                            : run_precision<double>(s, uc, rep, on_sample, on_frame);
}

std::string DamBreakResult::summary() const {
  std::ostringstream o;
  o << "grid " << nx << " x " << ny << " x " << nz << ", dx = " << dx << " m, dt = " << dt << " s, " << steps
    << " steps in " << wall_seconds << " s; " << stability.summary() << "; max |mass drift| = " << max_mass_drift
    << ", liquid cells touching gas (max) = " << max_liquid_touching_gas << ", interface fill in [" << min_fill << ", "
    << max_fill << "]" << (finite ? "" : ", NOT FINITE");
  return o.str();
}

std::vector<std::array<double, 2>> read_reference(const std::string& path, const std::string& dataset,
                                                  const std::string& x_col, const std::string& y_col) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("reference: cannot open " + path);
  std::string line;
  std::vector<std::string> header;
  auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::string cur;
    for (char ch : l) {
      if (ch == ',') { out.push_back(cur); cur.clear(); }
      else cur += ch;
    }
    out.push_back(cur);
    return out;
  };
  std::vector<std::array<double, 2>> rows;
  int ix = -1, iy = -1, id = -1;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    auto f = split(line);
    if (header.empty()) {
      header = f;
      for (int k = 0; k < int(f.size()); ++k) {
        if (f[k] == x_col) ix = k;
        if (f[k] == y_col) iy = k;
        if (f[k] == "dataset") id = k;
      }
      if (ix < 0 || iy < 0 || id < 0) throw std::runtime_error("reference: " + path + " lacks column " + x_col + " or " + y_col);
      continue;
    }
    if (int(f.size()) <= std::max({ix, iy, id}) || f[id] != dataset) continue;
    rows.push_back({std::stod(f[ix]), std::stod(f[iy])});
  }
  if (rows.empty()) throw std::runtime_error("reference: no rows of dataset " + dataset + " in " + path);
  return rows;
}

namespace {
double interp(const std::vector<std::array<double, 2>>& c, double x, bool& ok) {
  ok = !c.empty() && x >= c.front()[0] && x <= c.back()[0];
  if (!ok) return 0.0;
  auto it = std::lower_bound(c.begin(), c.end(), x, [](const std::array<double, 2>& p, double v) { return p[0] < v; });
  if (it == c.begin()) return (*it)[1];
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double w = (x - a[0]) / std::max(b[0] - a[0], 1e-300);
  return a[1] + w * (b[1] - a[1]);
}
}  // namespace

double rms_error(const std::vector<std::array<double, 2>>& sim, const std::vector<std::array<double, 2>>& ref,
                 double x_max, double shift) {
  double s2 = 0.0;
  int n = 0;
  for (const auto& r : ref) {
    if (r[0] > x_max) continue;
    bool ok = false;
    const double y = interp(sim, r[0] - shift, ok);
    if (!ok) continue;
    s2 += (y - r[1]) * (y - r[1]);
    ++n;
  }
  return n ? std::sqrt(s2 / n) : std::numeric_limits<double>::quiet_NaN();
}

double rms_difference(const std::vector<std::array<double, 2>>& a, const std::vector<std::array<double, 2>>& b,
                      double x_min, double x_max, double step) {
  double s2 = 0.0;
  int n = 0;
  for (double x = x_min; x <= x_max + 1e-12; x += step) {
    bool oa = false, ob = false;
    const double ya = interp(a, x, oa), yb = interp(b, x, ob);
    if (!oa || !ob) continue;
    s2 += (ya - yb) * (ya - yb);
    ++n;
  }
  return n ? std::sqrt(s2 / n) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace lbm::fs
