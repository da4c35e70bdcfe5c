#pragma once
// The fluid solver of a Simulation behind one plain interface (coupling/simulation.cpp): one
// virtual call per step, never per cell. Implementations: the plain core (simulation.cpp) and the
// free surface with or without particles (free_surface_run.cpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>
#include <string>

#include "coupling/coupled_step.hpp"
#include "coupling/simulation.hpp"  // also declares io::StateWriter / StateReader
#include "lbm/rheology/rheology_fields.hpp"
#include "lbm/units.hpp"

namespace coupling {

// The fines columns of a record (coupled runs with effects.fines).
inline void record_fines(Record& r, const fines::FinesModel& m) {
  if (m.mode() == fines::Mode::off) return;
  const auto st = m.stats();
  r.fines_volume = m.fines_volume();
  r.fines_mean_v = st.mean_v;
  r.fines_max_v = st.max_v;
  r.fines_cells = double(st.cells);
}

struct Simulation::FluidRun {
  virtual ~FluidRun() = default;
  virtual void step() = 0;
  virtual long steps() const = 0;
  virtual std::size_t cells() const = 0;
  virtual std::size_t memory() const = 0;
  virtual double mass() const = 0;
  virtual lbm::RheologyStats rheology() const = 0;
  virtual void fill(Record& r, const lbm::UnitConverter& uc, int walls) const = 0;
  virtual Profile profile(const lbm::UnitConverter& uc) const = 0;
  virtual FluidFrame frame(const lbm::UnitConverter&) const { return {}; }
  virtual void save(io::StateWriter&) const { throw SimulationError("checkpoints of this fluid are not available yet"); }
  virtual void restore(const io::StateReader&) { throw SimulationError("checkpoints of this fluid are not available yet"); }
  // The walls whose impulse the run sums every step (Record::wall_impulses; default every wall).
  virtual void track_walls(const std::vector<int>&) {}
  // Coupled to the particles: step() then also advances the DEM (sub-cycled) and the fines.
  virtual bool couples_particles() const { return false; }
  // Wall time per stage of the coupled step so far (empty when not coupled).
  virtual StageTimes stage_times() const { return {}; }
  // Free surface: liquid depth [m] in the column at lattice x index (sum of fill, mean over y).
  virtual double liquid_depth(int, const lbm::UnitConverter&) const { return 0.0; }
  // Appends the values of a [[probe]] (scene::Probe; its columns: Simulation::probe_columns).
  virtual void probe(const scene::Probe& p, const lbm::UnitConverter& uc, std::vector<double>& out) const = 0;
  // The relaxation the run binds, for the run log (lbm::RheologyParams::describe and what the fines add).
  std::string relaxation;
};

// The PSM solid fraction E of every cell of the grid from a coverage (0 where no particle is), for frames.
template <class Coverage>
std::vector<float> solid_fraction_field(const Coverage& cov, std::size_t cells) {
  std::vector<float> E(cells, 0.0f);
  for (const auto& sp : cov.covered)
    for (std::uint32_t k = 0; k < sp.length; ++k) E[sp.start + k] = float(cov.E[sp.slot + k]);
  return E;
}

// The interior cell (1-based lattice coordinates) holding the point p [m, channel frame].
inline std::array<int, 3> probe_cell(const lbm::Grid& g, const std::array<double, 3>& p, double dx) {
  auto c = [&](double x, int n) { return std::clamp(int(std::floor(x / dx)) + 1, 1, n); };
  return {c(p[0], g.nx), c(p[1], g.ny), c(p[2], g.nz)};
}

// The cells of a pressure probe's patch: those whose centres lie in the box of size `patch` centred
// at the point, [lo, hi] per axis (1-based, clamped to the grid); the cell holding the point when
// the box holds no centre along an axis.
inline std::array<std::array<int, 2>, 3> probe_box(const lbm::Grid& g, const scene::Probe& p, double dx) {
  const auto c = probe_cell(g, p.position, dx);
  const int n[3] = {g.nx, g.ny, g.nz};
  std::array<std::array<int, 2>, 3> b{};
  for (int d = 0; d < 3; ++d) {
    const double h = 0.5 * p.patch[d];
    int lo = int(std::ceil((p.position[d] - h) / dx + 0.5 - 1e-9)), hi = int(std::floor((p.position[d] + h) / dx + 0.5 + 1e-9));
    lo = std::max(lo, 1);
    hi = std::min(hi, n[d]);
    if (lo > hi) lo = hi = c[d];
    b[d] = {lo, hi};
  }
  return b;
}

// The mean of pressure(cell) over the non-wall cells of the probe's patch (probe_box).
template <class IsWall, class Pressure>
double probe_patch_mean(const lbm::Grid& g, const scene::Probe& p, double dx, IsWall is_wall, Pressure pressure) {
  const auto b = probe_box(g, p, dx);
  double sum = 0.0;
  long n = 0;
  for (int z = b[2][0]; z <= b[2][1]; ++z)
    for (int y = b[1][0]; y <= b[1][1]; ++y)
      for (int x = b[0][0]; x <= b[0][1]; ++x) {
        const std::size_t k = g.index(x, y, z);
        if (is_wall(k)) continue;
        sum += pressure(k);
        ++n;
      }
  return n ? sum / double(n) : 0.0;
}

// Gauge pressure [Pa] of a lattice density: rho_ref c_s^2 (rho - 1) in SI.
inline double probe_pressure(double rho_lb, const lbm::UnitConverter& uc) {
  return uc.pressure_to_si((rho_lb - 1.0) / 3.0);
}

}  // namespace coupling
