#pragma once
// The dam break of Martin & Moyce (1952) on the free-surface solver: case set-up from SI inputs,
// the two measured quantities, and the comparison with the tabulated experiment.
//
// Martin, J.C. & Moyce, W.J. (1952), Phil. Trans. R. Soc. Lond. A 244:312-324. A column of water
// of width a and height n^2 a stands against the back wall of a tank and collapses when released.
// Measured: the surge front z (from the back wall) as Z = z/a against T = n t sqrt(g/a), and the
// residual column height h at the back wall as H = h/(n^2 a) against tau = t sqrt(g/a).
//
// Tank: x from the back wall (x = 0) to the far wall (x = length), z up from the bed to a lid,
// a thin span of `span_cells` periodic cells in y (the experiment is two-dimensional). All walls
// are half-way bounce-back (no slip).
// Measurements, per y row, averaged over the span:
//   front  = the farthest bed-row cell (z = 1) with fill >= 1/2, refined by linear interpolation
//            of the fill between cell centres to the point where it crosses 1/2;
//   height = sum of the fill over the column of cells next to the back wall (x = 1).
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "lbm/collision.hpp"
#include "lbm/free_surface/cell_flags.hpp"
#include "lbm/units.hpp"

namespace lbm::fs {

// A gauge of the tank (scene [[probe]]): at (x, z) [m from the back wall, up from the bed], the
// mean over the span. level: liquid column height at x (sum of fill; z unused), 1 value;
// pressure: gauge pressure of the cell, rho_ref c_s^2 (rho - 1) (the atmosphere 0, gas cells 0),
// 1 value; velocity: u_x, u_y, u_z of the cell (gas cells 0), 3 values.
struct DamBreakGauge {
  enum class Kind { level, pressure, velocity } kind = Kind::level;
  double x = 0, z = 0;
  int values() const { return kind == Kind::velocity ? 3 : 1; }
};

struct DamBreakSetup {
  // Geometry (SI)
  double a = 0.05715;            // column width [m] (2.25 in)
  double n2 = 2.0;               // column height / width
  double length = 5 * 0.05715;   // tank length from the back wall [m]
  double height = 2.5 * 0.05715; // tank height [m]
  int span_cells = 2;            // cells across the thin span (periodic)
  double cells_per_a = 16;       // resolution a/dx
  // Fluid and gravity (SI)
  double density = 1000.0;       // kg/m^3
  double viscosity = 1.0e-3;     // Pa s (dynamic); water at 20 C
  double gravity = 9.81;         // m/s^2
  // Time
  double max_velocity = 2.0;     // m/s, expected maximum (sets dt with lattice_velocity)
  double lattice_velocity = 0.1; // target u_lb at max_velocity
  double end_T = 3.0;            // end time in T = n t sqrt(g/a)
  std::vector<DamBreakGauge> gauges;  // scene [[probe]] entries, sampled with every sample
  double sample_dT = 0.02;       // sampling interval in T
  // Model
  CollisionModel model = CollisionModel::trt;
  double magic = 3.0 / 16.0;
  bool smagorinsky = true;
  double smagorinsky_constant = 0.17;  // Lilly (1967) value
  double tau_min = 0.5 + 1e-6, tau_max = 1e3;  // clamp of tau (RheologyParams' defaults; scene [rheology])
  Reconstruction reconstruction = Reconstruction::gas_links;
  double hysteresis = 1e-3;
  double isolated_fill = 1.0;
  int isolated_liquid_neighbours = 0;  // FreeSurfaceParams::isolated_liquid_neighbours
  double interface_max_speed = 0.0;    // m/s; FreeSurfaceParams::interface_speed_limit (0: none)
  bool surface_at_fill = true;  // FreeSurfaceParams::surface_at_fill
  bool stress_at_surface = false;  // FreeSurfaceParams::stress_at_surface
  bool free_slip_bed = false;   // FreeSurfaceParams::free_slip_bed
  bool single_precision = false;
  // Frames: every frame_dT in T (0: none), passed to the frame callback.
  double frame_dT = 0.0;
};

struct DamBreakSample {
  long step = 0;
  double t = 0, T = 0, Z = 0, tau = 0, H = 0;  // t [s]; T, Z, tau, H normalised as in the header
  double mass = 0, mass_drift = 0;               // lattice mass incl. excess in flight; relative drift
  std::size_t liquid = 0, interface = 0, liquid_touching_gas = 0;
  double min_fill = 0, max_fill = 0, max_held_excess = 0;
  bool finite = true;
  double max_speed = 0;                          // m/s over liquid+interface cells
  std::size_t clamped = 0;                       // liquid+interface cells whose tau was clamped (LES)
  std::vector<double> gauge_values;              // DamBreakSetup::gauges in order (m; Pa; m/s x 3)
};

// What a frame writer needs, in plain numbers (world coordinates: voxel (i,j,k) has its centre at
// origin + (i,j,k) * dx, with i = x - 1 etc. for interior cell (x,y,z)).
struct ActiveCells {
  double dx = 0;
  std::array<double, 3> origin{};
  std::vector<std::array<int, 3>> ijk;
  std::vector<float> fill;
  std::vector<std::array<float, 3>> velocity;  // m/s
  std::vector<float> density;                  // kg/m^3 (rho_lb * rho_ref)
  std::vector<std::uint8_t> type;              // CellFlag (liquid / interface)
};

struct DamBreakResult {
  std::vector<DamBreakSample> samples;
  StabilityReport stability;
  double dx = 0, dt = 0, tau0 = 0;
  int nx = 0, ny = 0, nz = 0;
  long steps = 0;
  double wall_seconds = 0;
  double max_mass_drift = 0;
  std::size_t max_liquid_touching_gas = 0;
  double min_fill = 1, max_fill = 0;
  bool finite = true;
  std::string summary() const;
};

using SampleCallback = std::function<void(const DamBreakSample&)>;
using FrameCallback = std::function<void(const DamBreakSample&, const ActiveCells&)>;

// Runs the case. Throws UnitsError (from check_stability) when the scene is unstable, and
// std::invalid_argument for a bad set-up, before any step.
DamBreakResult run_dam_break(const DamBreakSetup& setup, const SampleCallback& on_sample = {},
                             const FrameCallback& on_frame = {});

// The unit converter of a set-up (dx from a / cells_per_a, dt from max_velocity / lattice_velocity).
UnitConverter dam_break_units(const DamBreakSetup& setup);

// Tabulated reference: rows (x, y) of `dataset` in the CSV (columns named by x_col, y_col).
std::vector<std::array<double, 2>> read_reference(const std::string& csv_path, const std::string& dataset,
                                                  const std::string& x_col, const std::string& y_col);

// RMS of y_sim(x_ref - shift) - y_ref over reference points with x_ref <= x_max (and inside the
// simulated range), y_sim linearly interpolated. Returns NaN if no point qualifies.
double rms_error(const std::vector<std::array<double, 2>>& sim, const std::vector<std::array<double, 2>>& ref,
                 double x_max, double shift = 0.0);
// The same comparison between two simulated curves at the points of `ref_curve` (self-convergence).
double rms_difference(const std::vector<std::array<double, 2>>& a, const std::vector<std::array<double, 2>>& b,
                      double x_min, double x_max, double step);

}  // namespace lbm::fs
