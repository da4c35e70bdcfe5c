#pragma once
// Mass-conserving free surface on the D3Q19 lattice (DESIGN 5.4): Koerner, Thies, Hofmann, Thuerey
// & Ruede (2005), "Lattice Boltzmann model for free surface flow for modeling foaming", J. Stat.
// Phys. 121:179-196; Thuerey (2007), "Physically based animation of free surface flows with the
// lattice Boltzmann method", PhD thesis, Erlangen, chapter 4.
//
// This is an *effect*: it has its own solver with its own kernel, so the plain FluidSolver stays
// flag-free. Cells are liquid / interface / gas / wall (cell_flags.hpp); each liquid or interface
// cell carries populations, a mass m and a fill level eps. One step is, in the literature order:
//
//   0. periodic_exchange()         ghost copy of flags, fill and populations (periodic axes only,
//                                  rows holding liquid only)
//   1. stream_exchange_collide()   fused: pull streaming with half-way bounce-back at walls;
//                                  (1a) mass exchange over every link (Koerner eq. 7-9):
//                                       liquid-liquid / liquid-interface: dm = f_i(x-c_i) - f_ibar(x),
//                                       interface-interface: the same times (eps_x + eps_n)/2,
//                                       gas and wall links: 0; a liquid cell's mass is its density
//                                       (m = rho), whose change is the sum of its exchanges (the
//                                       collision conserves mass): with double populations only
//                                       interface cells hold an m (liquid_run_simd.hpp);
//                                  (1b) gas-side reconstruction (Koerner eq. 10):
//                                       f_i(x) = f_i^eq(rho_G,u) + f_ibar^eq(rho_G,u) - f_ibar(x),
//                                       for links from gas, and optionally for links arriving
//                                       against the normal (Reconstruction::gas_and_normal);
//                                       rho_G is taken at the surface inside the cell and
//                                       extrapolated hydrostatically to the link (surface_at_fill);
//                                  (1c) collision with gravity (Guo forcing) through any collision
//                                       model (BGK/TRT) and any relaxation provider.
//   2. mark_conversions()          interface -> liquid if m > (1+kappa) rho, -> gas if m < -kappa rho
//                                  (hysteresis kappa, Thuerey 2007 sec. 4.4); forced conversion of
//                                  isolated interface cells: no gas neighbour -> liquid, at most
//                                  `isolated_liquid_neighbours` liquid neighbours (and fill below
//                                  `isolated_fill`) -> gas.
//   3. convert_cells()             a cell marked to fill cancels the emptying of its neighbours (no
//                                  cell is filled and emptied in one step); gas neighbours of filled
//                                  cells become interface with f^eq(rho_avg, u_avg) of their
//                                  liquid/interface neighbours; liquid neighbours of emptied cells
//                                  become interface. No liquid cell then touches a gas cell.
//   4. distribute_excess()         the excess m - rho of a filled cell (m of an emptied one) goes to
//                                  its interface neighbours weighted by max(0, +-c_i.n), n = -grad eps
//                                  (Thuerey 2007 eq. 4.9), equally if all weights vanish, and to the
//                                  global pool ("in flight") if it has no interface neighbour; the
//                                  pool is spread equally over the interface cells.
//   5. finish_step()               eps = clamp(m / rho, 0, 1) for interface cells; the part of m that
//                                  does not fit (|m - eps rho|, at most ~kappa rho by the hysteresis)
//                                  is held by the cell as excess in flight until it converts.
//                                  Work lists (spans of liquid+interface cells along x in rows that
//                                  hold any) are rebuilt: rows of pure gas are never visited.
//
// Total mass = sum over liquid+interface cells of m, plus the pool: conserved to round-off, because
// every link's exchange is computed antisymmetrically (a liquid cell's density change is its links'
// sum) and every conversion moves mass, never makes it.
// Partially saturated cells (DESIGN 7.1; lbm/psm/psm_kernel.hpp), when a coverage is attached: the
// owner (coupling/) fills it over the static fluid spans (fluid_spans()) before each step. Covered
// liquid and interface cells take the general path of the kernel with the PSM collision
// (psm::collide_cell); their kernel outputs q, m, fb are weighted by the cell's fluid share
// phi = 1 (liquid) or its fill (interface), so a particle receives force only from the liquid
// around it, and a partially emerged particle from its submerged part (gas cells: nothing; the
// coupler zeroes their slots). The fluid itself feels the full solid term in every covered cell.
// Streaming, mass exchange and conversions are unchanged: particles are porous to the free surface.
// Per-cell fluid density (fines, DESIGN 5.6): attach_fluid_fields() gives rho_f/rho_ref and the
// viscosity multiplier M per cell (arrays owned by the caller, shared with its relaxation
// provider); wall forces are then weighted by rho_f of the cell the link starts from.
// Small boxes run single-threaded: OpenMP regions are entered only above FreeSurfaceParams::parallel
// (a few 10^4 active cells by default; tests/threads force them on small boxes).
// All quantities in lattice units; mass, fill and excess in double whatever T is (DESIGN 5.1).
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <type_traits>
#include <variant>
#include <vector>

#include "lbm/cell_update.hpp"
#include "lbm/collision.hpp"
#include "lbm/d3q19.hpp"
#include "lbm/equilibrium.hpp"
#include "lbm/forcing.hpp"
#include "lbm/free_surface/cell_flags.hpp"
#include "lbm/free_surface/interface_run_simd.hpp"
#include "lbm/free_surface/surface_stress.hpp"
#include "lbm/free_surface/liquid_run_simd.hpp"
#include "lbm/geometry.hpp"
#include "lbm/parallel_thresholds.hpp"
#include "lbm/populations.hpp"
#include "lbm/ordered_sum.hpp"
#include "lbm/psm/psm_kernel.hpp"
#include "lbm/relaxation.hpp"
#include "lbm/stream_collide_simd.hpp"
#include "lbm/streaming_store.hpp"

namespace lbm {

struct FreeSurfaceParams {
  CollisionModel model = CollisionModel::trt;
  double magic = 3.0 / 16.0;                     // TRT Lambda
  double tau = 0.6;                              // used only by the ConstantOmega provider
  std::array<double, 3> gravity{0.0, 0.0, 0.0};  // lattice units
  double rho_gas = 1.0;                          // atmospheric density rho_G (no surface tension)
  double hysteresis = 1e-3;                      // kappa
  fs::Reconstruction reconstruction = fs::Reconstruction::gas_links;
  double isolated_fill = 1.0;  // an isolated interface cell (below) empties if eps < this
  // An interface cell with at most this many liquid neighbours is isolated (Thuerey 2007, sec. 4.4:
  // none). At 1 a cell joined to the liquid by a single link (the tip of a filament, a bump on the
  // surface) empties too: its momentum is set almost wholly by its gas-side reconstruction, and at
  // tau near 1/2 (water at 1 cm) such cells ran away to 4-13 m/s in resting ponds (docs/free_surface.md,
  // "isolated cells").
  int isolated_liquid_neighbours = 0;
  // Bound on the speed of interface cells (lattice units; 0: none, the exact path). After each step
  // an interface cell faster than this has its populations set to the equilibrium at its density
  // and its velocity scaled to the bound (step 6): its mass is kept, momentum is taken out. Meant
  // for the runaway cells of a surface at tau near 1/2 (docs/free_surface.md, "Interface speed
  // bound"), set well above every speed of the flow so that only they meet it; counted
  // (speed_limited()).
  double interface_speed_limit = 0.0;
  // Where the atmosphere's pressure acts (1b): true: at the surface inside the interface cell,
  // x_s = x + n (eps - 1/2) (n the unit normal), the gas density of each reconstructed link being
  // rho_G extrapolated hydrostatically from x_s to the link's midpoint x - c_i/2,
  //   rho_G,i = rho_G (1 + 3 g.(x - c_i/2 - x_s));
  // false: rho_G at every link midpoint (Koerner 2005), which puts the pressure datum at the gas
  // face of the interface cell, i.e. (1 - eps) cells above the surface: the hydrostatic pressure
  // under a layer is then too high by rho g (1 - eps) dx, first order in dx (tests/free_surface/test_rest.cpp).
  bool surface_at_fill = true;
  // Where the stress-free condition acts (1b): false: at the link midpoint (Koerner 2005), the gas
  // face of the interface cell whatever its fill; true: at the surface x + n (eps - 1/2) along each
  // gas link, by interpolated anti-bounce-back (lbm/free_surface/surface_stress.hpp), the gas
  // density taken at that point of the link.
  bool stress_at_surface = false;
  // The bed (the z_min face) reflects specularly instead of bouncing back: no tangential stress
  // (free slip; the dam break's bed, docs/free_surface_front_diagnosis.md). The bed row's cells then
  // take the kernel's general path; the bed's wall force keeps only its normal component.
  bool free_slip_bed = false;
  ParallelThresholds parallel;  // sizes from which the loops are threaded (lbm/parallel_thresholds.hpp)
};

// Invariants of the model, measured over the whole domain (tests and run logs).
struct FreeSurfaceInvariants {
  std::size_t liquid = 0, interface = 0, gas = 0;
  std::size_t liquid_touching_gas = 0;   // must be 0
  double min_interface_fill = 1.0, max_interface_fill = 0.0;  // must lie in [0,1]
  double max_held_excess = 0.0;          // max |m - eps rho| over interface cells (in flight)
  bool finite = true;                    // all populations, masses finite
};

struct ConversionCounts {
  std::size_t filled = 0, emptied = 0, created = 0, cancelled = 0, forced = 0;
  std::size_t speed_limited = 0;  // interface cells brought down to FreeSurfaceParams::interface_speed_limit
};

template <class T, class Relax = ConstantOmega<T>>
class FreeSurfaceSolver {
 public:
  using value_type = T;  // the population type
  using InitFn = std::function<void(int, int, int, double& fill, double& rho, std::array<double, 3>& u)>;

  FreeSurfaceSolver(Geometry geometry, const FreeSurfaceParams& params, Relax relax)
      : geo_(std::move(geometry)), p_(params), relax_(relax) {
    setup();
  }
  // With the Newtonian provider the relaxation time comes from params.tau.
  template <class R = Relax, std::enable_if_t<std::is_same_v<R, ConstantOmega<T>>, int> = 0>
  FreeSurfaceSolver(Geometry geometry, const FreeSurfaceParams& params)
      : FreeSurfaceSolver(std::move(geometry), params, ConstantOmega<T>{T(1.0 / params.tau)}) {
    if (!(params.tau > 0.5)) throw std::invalid_argument("FreeSurfaceSolver: tau must exceed 1/2");
  }

  // Sets fill (>= 1 liquid, <= 0 gas, else interface), density and velocity per interior cell; the
  // populations start at equilibrium. Liquid cells next to gas are demoted to interface (fill 1).
  void initialize(const InitFn& field);
  void step();
  long steps_done() const { return steps_; }

  const Grid& grid() const { return geo_.grid(); }
  const Geometry& geometry() const { return geo_; }
  const FreeSurfaceParams& params() const { return p_; }
  Relax& relaxation() { return relax_; }

  std::uint8_t flag(std::size_t cell) const { return flags_[cell]; }
  const std::uint8_t* flags_data() const { return flags_.data(); }
  double fill(std::size_t cell) const { return fill_[cell]; }
  // m = rho for liquid cells with double populations (liquid_run_simd.hpp), else the held mass
  double mass(std::size_t cell) const {
    return (!fs::liquid_holds_mass<T> && (flags_[cell] & fs::kLiquid)) ? double(rho_[cell]) : mass_[cell];
  }
  double density(std::size_t cell) const { return double(rho_[cell]); }
  std::array<double, 3> velocity(std::size_t cell) const {
    return {double(u_[0][cell]), double(u_[1][cell]), double(u_[2][cell])};
  }
  double population(int i, std::size_t cell) const { return double(f_[i][cell]) + d3q19::w[i]; }
  const Populations<T>& populations() const { return f_; }  // current, shifted (f - w)

  double total_mass() const;       // sum of m over liquid+interface cells plus the pool
  double excess_in_flight() const { return pool_; }
  // Adds dm (lattice mass, either sign) to the excess in flight, which the next step spreads equally
  // over the interface cells (step 5): the water that particles displace (coupling/water_volume.hpp).
  void add_mass_in_flight(double dm) { pool_ += dm; }
  std::size_t active_cells() const { return active_cells_; }  // liquid + interface
  // The liquid and interface cells as spans along x, in memory order (the work lists of the step).
  const std::vector<Span>& active_spans() const { return spans_; }
  std::size_t visited_rows() const { return spans_rows_; }
  const ConversionCounts& last_conversions() const { return conv_; }
  std::size_t speed_limited() const { return speed_limited_; }  // FreeSurfaceParams::interface_speed_limit, all steps
  FreeSurfaceInvariants invariants() const;

  // Gauge force (atmosphere rho_G subtracted) that the liquid exerts on wall w through the coming
  // streaming step, by momentum exchange: F = sum_links 2 phi(x) rho_f(x) (f_i(x) - w_i rho_G) c_i
  // (lattice units; rho_f = rho_f/rho_ref of the cell, 1 without per-cell density; phi the fluid
  // share, 1 liquid, eps interface).
  std::array<double, 3> wall_force(int w) const { return wall_forces(w + 1)[std::size_t(w)]; }
  // The same for walls 0 .. count-1 in one pass over the cells next to a wall (each wall's sum in
  // the order wall_force takes: the same bits).
  std::vector<std::array<double, 3>> wall_forces(int count) const;
  // The momentum given to walls 0 .. count-1, summed over every step from now on (wall_forces of
  // each step's end state, lattice units x steps; issue 24, cause 5). The force of one step
  // alternates from step to step: where the flow is resolved little (tau near 1/2) the
  // non-equilibrium part flips sign with omega near 2, and on the slope case the barrier's force of
  // one step lay -340 N and the next +1650 N around a pressure load of 600 N. A record every n-th
  // step saw one phase only, which biased the load by hundreds of newtons (the "suction" of earlier
  // slope runs). The impulse over a record interval is the momentum the wall took, without that
  // bias. `walls` lists the walls to track (the others stay 0): the cost is a pass over their cells.
  void track_wall_impulse(const std::vector<int>& walls);
  const std::vector<std::array<double, 3>>& wall_impulse() const { return impulse_; }

  // Calls fn(cell, x, y, z) for every liquid and interface cell (interior coordinates).
  template <class Fn>
  void for_each_active(Fn&& fn) const {
    for (const auto& sp : spans_)
      for (std::uint32_t k = 0; k < sp.length; ++k) {
        const std::size_t cell = sp.start + k;
        const auto c = grid().coords(cell);
        fn(cell, c[0], c[1], c[2]);
      }
  }

  // The named steps (public so that tests can check the invariants between them).
  void periodic_exchange();
  void stream_exchange_collide();

  // Partially saturated cells: the coverage (nullptr detaches) and the static spans over which the
  // owner builds it (every interior non-wall cell, whatever its free-surface type).
  void attach_coverage(psm::SolidCoverageOf<T>* coverage) {
    coverage_ = coverage;
    if (coverage_ && slot_.empty()) slot_.assign(grid().cells(), 0);
  }
  const std::vector<Span>& fluid_spans() const { return static_spans_; }
  // Per-cell density rho_f/rho_ref and viscosity multiplier (caller-owned, n = grid().cells()).
  void attach_fluid_fields(T* multiplier, T* density) { multiplier_ = multiplier; density_ = density; }
  bool has_rheology_fields() const { return density_ != nullptr; }
  double fluid_density(std::size_t cell) const { return density_ ? double(density_[cell]) : 1.0; }
  double viscosity_multiplier(std::size_t cell) const { return multiplier_ ? double(multiplier_[cell]) : 1.0; }
  void set_fluid_density(std::size_t cell, double r) { density_[cell] = T(r); }
  void set_viscosity_multiplier(std::size_t cell, double m) { multiplier_[cell] = T(m); }
  // Per-cell yield stress (lattice stress, caller-owned; lbm/rheology/cell_policies.hpp
  // PerCellYieldFields), only when the relaxation provider reads one.
  void attach_yield_field(T* yield) { yield_ = yield; }
  bool has_yield_field() const { return yield_ != nullptr; }
  void set_yield_stress(std::size_t cell, double y) { yield_[cell] = T(y); }
  double yield_stress(std::size_t cell) const { return yield_ ? double(yield_[cell]) : 0.0; }
  // Hooks of the fines transport (coupling/fines): the share of the mass exchange over the link
  // cell -> nb (Koerner eq. 7-9 weights; 0 unless both hold fluid), the lattice mass of a cell,
  // whether it holds fluid, and its fluid share phi (1 liquid, fill interface, 0 gas).
  double link_weight(std::size_t cell, std::size_t nb) const {
    const std::uint8_t a = flags_[cell] & fs::kTypeMask, b = flags_[nb] & fs::kTypeMask;
    if (!((a | b) & fs::kLiquid)) return (a == fs::kInterface && b == fs::kInterface) ? 0.5 * (fill_[cell] + fill_[nb]) : 0.0;
    return ((a & (fs::kLiquid | fs::kInterface)) && (b & (fs::kLiquid | fs::kInterface))) ? 1.0 : 0.0;
  }
  double cell_mass(std::size_t cell) const { return mass(cell); }
  // Whether every link of the cell to a non-wall neighbour has weight 1: a liquid cell (its
  // neighbours hold fluid; between steps no liquid cell touches a gas cell, Koerner et al. 2005).
  bool full_links(std::size_t cell) const { return (flags_[cell] & fs::kTypeMask) == fs::kLiquid; }
  bool holds_fluid(std::size_t cell) const { return (flags_[cell] & (fs::kLiquid | fs::kInterface)) != 0; }
  double fluid_share(std::size_t cell) const {
    const std::uint8_t a = flags_[cell] & fs::kTypeMask;
    return a == fs::kLiquid ? 1.0 : (a == fs::kInterface ? std::clamp(fill_[cell], 0.0, 1.0) : 0.0);
  }
  void mark_conversions();
  void convert_cells();
  void distribute_excess();
  void finish_step();
  void limit_interface_speed();

 private:
  struct Excess {
    std::size_t cell;
    double amount;
    double n[3];
    bool filled;
  };
  void setup();
  template <class Col>
  void kernel(const Col& col);
  void rebuild_spans();
  // The offset of the first interface cell of span sp from k on, or the span's length.
  std::size_t next_interface(std::size_t sp, std::size_t k) const {
    return fs::find_flag(flags_.data() + spans_[sp].start, k, spans_[sp].length, fs::kInterface, true);
  }
  std::size_t resolve(std::size_t n) const {
    if (geo_.wall(n) != Geometry::kPeriodic) return n;
    const auto c = grid().coords(n);
    return geo_.periodic_image(c[0], c[1], c[2]);
  }
  // n = -grad eps by central differences; walls take the cell's own fill (no gradient into walls).
  void normal(std::size_t cell, double* n) const {
    const Grid& g = grid();
    const std::ptrdiff_t o[3] = {g.offset(1, 0, 0), g.offset(0, 1, 0), g.offset(0, 0, 1)};
    const double e0 = fill_[cell];
    for (int d = 0; d < 3; ++d) {
      const std::size_t lo = cell - o[d], hi = cell + o[d];
      const double el = (flags_[lo] & fs::kWall) ? e0 : fill_[lo];
      const double eh = (flags_[hi] & fs::kWall) ? e0 : fill_[hi];
      n[d] = 0.5 * (el - eh);
    }
  }

  Geometry geo_;
  FreeSurfaceParams p_;
  Relax relax_;
  Populations<T> f_, g_;
  std::vector<std::uint8_t> flags_;
  std::vector<double> mass_, fill_;
  std::vector<T> rho_;
  std::array<std::vector<T>, 3> u_;
  std::vector<std::uint8_t> row_active_;  // per (y,z) row of the grid
  std::vector<std::uint8_t> near_wall_;   // 1 where a link may end in a wall (static; see setup)
  // Tracked walls (track_wall_impulse): their links, grouped by cell, and the momentum so far.
  struct ImpulseCell {
    std::size_t cell;
    std::uint32_t first, count;  // into impulse_links_
  };
  struct ImpulseLink {
    std::uint8_t i;
    std::array<std::uint16_t, 3> receiver;  // wall taking each component (kPadding: none)
  };
  std::vector<ImpulseCell> impulse_cells_;
  std::vector<ImpulseLink> impulse_links_;
  std::vector<std::array<double, 3>> impulse_;
  std::vector<std::array<double, 3>> impulse_part_;  // per block of impulse_cells_ and wall: one step's sums
  void accumulate_wall_impulse();
  // The wall receiving component d of link i of the cell at x (Geometry::kPadding: none), and the
  // gauge momentum the link carries to it in one step (wall_forces and the impulse share them).
  std::uint16_t link_receiver(const std::array<int, 3>& x, int i, int d) const;
  double link_momentum(std::size_t cell, int i) const {
    return 2.0 * (double(f_[i][cell]) + d3q19::w[i] * (1.0 - p_.rho_gas)) * fluid_density(cell) * fluid_share(cell);
  }
  std::vector<Span> spans_;
  std::size_t spans_rows_ = 0, active_cells_ = 0;
  // Periodic ghosts in blocks of consecutive ghosts with consecutive images along x and the same
  // pulled populations; runs of blocks by the (y,z) row of their images.
  struct PeriodicBlock {
    std::size_t ghost, image, length;
    std::uint32_t pulled;  // bit i: population i of the ghosts is pulled by an interior cell
  };
  std::vector<PeriodicBlock> periodic_blocks_;  // by image row
  struct PeriodicRun {
    std::size_t begin, end, row;  // blocks [begin, end)
    bool was_active;
  };
  std::vector<PeriodicRun> periodic_runs_;
  std::size_t periodic_ghosts_ = 0;
  std::vector<std::size_t> to_fill_, to_empty_, created_;
  std::vector<Excess> excess_;
  std::vector<std::vector<std::size_t>> tl_fill_, tl_empty_;
  double pool_ = 0.0;
  ConversionCounts conv_;
  std::size_t speed_limited_ = 0;  // interface cells brought down to the speed bound, all steps
  std::variant<BGK, TRT> collision_;
  std::vector<Span> static_spans_;             // interior non-wall cells (PSM coverage domain)
  psm::SolidCoverageOf<T>* coverage_ = nullptr;     // owned by coupling/, or none
  std::vector<std::uint32_t> slot_;            // covered slot per cell (valid where kSolid is set)
  T* multiplier_ = nullptr;                    // caller-owned per-cell fields, or none
  T* density_ = nullptr;
  T* yield_ = nullptr;
  long steps_ = 0;

 public:
  // Checkpoints (lbm/free_surface/free_surface_state.hpp): restore into a solver built from the same scene.
  template <class Archive>
  void save_state(Archive& a, const std::string& prefix) const;
  template <class Archive>
  void restore_state(const Archive& a, const std::string& prefix);
};

// ---------------------------------------------------------------------------------------------

template <class T, class Relax>
void FreeSurfaceSolver<T, Relax>::setup() {
  const Grid& g = grid();
  if (!(p_.hysteresis >= 0.0 && p_.hysteresis < 0.5)) throw std::invalid_argument("FreeSurfaceSolver: hysteresis must be in [0, 0.5)");
  if (!(p_.rho_gas > 0.0)) throw std::invalid_argument("FreeSurfaceSolver: rho_gas must be positive");
  f_.allocate(g.cells(), 0);
  g_.allocate(g.cells(), 2048 + 128);  // half a page (+2 lines) off f_, 64-byte aligned
  flags_.assign(g.cells() + simd::bytes, fs::kWall);  // padded: the register path loads a register's width of flags
  mass_.assign(g.cells(), 0.0);
  fill_.assign(g.cells(), 0.0);
  rho_.assign(g.cells(), T(p_.rho_gas));
  for (auto& u : u_) u.assign(g.cells(), T(0));
  row_active_.assign(g.sy * g.sz, 0);
  std::vector<PeriodicBlock> pairs;  // one per ghost, merged into blocks below
  for (int z = 0; z <= g.nz + 1; ++z)
    for (int y = 0; y <= g.ny + 1; ++y)
      for (int x = 0; x <= g.nx + 1; ++x) {
        const std::size_t c = g.index(x, y, z);
        const auto w = geo_.wall(c);
        if (w == Geometry::kFluid) flags_[c] = fs::kGas;
        else if (w == Geometry::kPeriodic) {
          flags_[c] = fs::kGas;
          // an interior cell pulls f_i from this ghost only if c_i points inwards on every axis
          // on which the ghost lies outside
          const int p[3] = {x, y, z}, n[3] = {g.nx, g.ny, g.nz};
          std::uint32_t pulled = 0;
          for (int i = 1; i < d3q19::Q; ++i) {
            bool in = true;
            for (int a = 0; a < 3; ++a) {
              if (p[a] == 0) in = in && d3q19::c[i][a] == 1;
              if (p[a] == n[a] + 1) in = in && d3q19::c[i][a] == -1;
            }
            if (in) pulled |= std::uint32_t(1) << i;
          }
          pairs.push_back({c, geo_.periodic_image(x, y, z), 1, pulled});
        }
      }
  auto image_row = [&](std::size_t cell) { return cell / g.sx; };  // = z * sy + y
  std::sort(pairs.begin(), pairs.end(), [&](const auto& a, const auto& b) {
    return image_row(a.image) != image_row(b.image) ? image_row(a.image) < image_row(b.image) : a.ghost < b.ghost;
  });
  periodic_ghosts_ = pairs.size();
  for (std::size_t k = 0; k < pairs.size();) {
    const std::size_t first = periodic_blocks_.size(), row = image_row(pairs[k].image);
    for (; k < pairs.size() && image_row(pairs[k].image) == row; ++k) {
      PeriodicBlock* b = periodic_blocks_.size() > first ? &periodic_blocks_.back() : nullptr;
      if (b && pairs[k].ghost == b->ghost + b->length && pairs[k].image == b->image + b->length && pairs[k].pulled == b->pulled) ++b->length;
      else periodic_blocks_.push_back(pairs[k]);
    }
    periodic_runs_.push_back({first, periodic_blocks_.size(), row, true});
  }
  if (p_.model == CollisionModel::bgk) collision_ = BGK{};
  else collision_ = TRT{p_.magic};
  tl_fill_.resize(omp_get_max_threads());
  tl_empty_.resize(omp_get_max_threads());
  static_spans_ = geo_.fluid_spans();
  // Cells none of whose links can end in a wall (walls are static; a periodic ghost is a wall only
  // if its image is): their liquid runs take the kernel's bulk path, without per-link flag tests.
  near_wall_.assign(g.cells() + simd::bytes, 1);  // padded like flags_
  auto may_be_wall = [&](std::size_t nb) {
    const auto w = geo_.wall(nb);
    if (w == Geometry::kFluid) return false;
    if (w != Geometry::kPeriodic) return true;
    const auto q = g.coords(nb);
    return geo_.wall(geo_.periodic_image(q[0], q[1], q[2])) != Geometry::kFluid;
  };
  for (const auto& sp : static_spans_)
    for (std::uint32_t k = 0; k < sp.length; ++k) {
      const std::size_t cell = sp.start + k;
      bool w = false;
      for (int i = 1; i < d3q19::Q; ++i) w = w || may_be_wall(cell + g.offset(d3q19::c[i][0], d3q19::c[i][1], d3q19::c[i][2]));
      near_wall_[cell] = w;
    }
}

template <class T, class Relax>
void FreeSurfaceSolver<T, Relax>::initialize(const InitFn& field) {
  using namespace d3q19;
  const Grid& g = grid();
  std::fill(row_active_.begin(), row_active_.end(), 0);
  for (int z = 1; z <= g.nz; ++z)
    for (int y = 1; y <= g.ny; ++y)
      for (int x = 1; x <= g.nx; ++x) {
        const std::size_t c = g.index(x, y, z);
        if (geo_.wall(c) != Geometry::kFluid) continue;
        double eps = 0.0, rho = 1.0;
        std::array<double, 3> u{0.0, 0.0, 0.0};
        field(x, y, z, eps, rho, u);
        eps = std::clamp(eps, 0.0, 1.0);
        flags_[c] = eps >= 1.0 ? fs::kLiquid : (eps <= 0.0 ? fs::kGas : fs::kInterface);
        if (flags_[c] == fs::kGas) { rho = p_.rho_gas; u = {0.0, 0.0, 0.0}; }
        fill_[c] = eps;
        mass_[c] = eps * rho;
        rho_[c] = T(rho);
        T ut[3] = {T(u[0]), T(u[1]), T(u[2])}, seq[Q];
        for (int d = 0; d < 3; ++d) u_[d][c] = ut[d];
        equilibrium_shifted(T(rho - 1.0), T(rho), ut, seq);
        for (int i = 0; i < Q; ++i) f_[i][c] = flags_[c] == fs::kGas ? T(0) : seq[i];
      }
  periodic_exchange();
  // No liquid cell may touch gas: demote such cells to interface (fill 1).
  for (int z = 1; z <= g.nz; ++z)
    for (int y = 1; y <= g.ny; ++y)
      for (int x = 1; x <= g.nx; ++x) {
        const std::size_t c = g.index(x, y, z);
        if (flags_[c] != fs::kLiquid) continue;
        for (int i = 1; i < Q; ++i)
          if (flags_[c + g.offset(d3q19::c[i][0], d3q19::c[i][1], d3q19::c[i][2])] == fs::kGas) {
            flags_[c] = fs::kInterface;
            break;
          }
      }
  for (int z = 1; z <= g.nz; ++z)
    for (int y = 1; y <= g.ny; ++y)
      for (int x = 1; x <= g.nx; ++x)
        if (flags_[g.index(x, y, z)] & (fs::kLiquid | fs::kInterface)) row_active_[std::size_t(z) * g.sy + y] = 1;
  pool_ = 0.0;
  steps_ = 0;
  rebuild_spans();
}

template <class T, class Relax>
void FreeSurfaceSolver<T, Relax>::step() {
  periodic_exchange();
  stream_exchange_collide();
  mark_conversions();
  convert_cells();
  distribute_excess();
  finish_step();
  if (p_.interface_speed_limit > 0.0) limit_interface_speed();
  if (!impulse_cells_.empty()) accumulate_wall_impulse();
  ++steps_;
}

// Step 6 (with FreeSurfaceParams::interface_speed_limit): an interface cell faster than the bound
// takes the equilibrium of its density at its velocity scaled to the bound. The density is the sum
// of its populations, so its mass and density stay; only momentum (and the non-equilibrium part)
// goes. The cells are counted in the step's conversion counts and in speed_limited().
template <class T, class Relax>
void FreeSurfaceSolver<T, Relax>::limit_interface_speed() {
  const double lim = p_.interface_speed_limit, lim2 = lim * lim;
  std::size_t n = 0;
  const std::size_t nspans = spans_.size();
#pragma omp parallel for schedule(dynamic, 64) reduction(+ : n) if (active_cells_ > p_.parallel.free_surface_cells)
  for (std::size_t sp = 0; sp < nspans; ++sp)
    for (std::uint32_t k = 0; k < spans_[sp].length; ++k) {
      const std::size_t cell = spans_[sp].start + k;
      if (!(flags_[cell] & fs::kInterface)) continue;
      const double u2 = double(u_[0][cell]) * double(u_[0][cell]) + double(u_[1][cell]) * double(u_[1][cell]) +
                        double(u_[2][cell]) * double(u_[2][cell]);
      if (!(u2 > lim2)) continue;
      const double f = lim / std::sqrt(u2);
      T s[d3q19::Q];
      T drho = T(0);
      for (int i = 0; i < d3q19::Q; ++i) drho += f_[i][cell];
      const T u[3] = {T(double(u_[0][cell]) * f), T(double(u_[1][cell]) * f), T(double(u_[2][cell]) * f)};
      equilibrium_shifted(drho, T(1) + drho, u, s);
      for (int i = 0; i < d3q19::Q; ++i) f_[i][cell] = s[i];
      for (int d = 0; d < 3; ++d) u_[d][cell] = u[d];
      ++n;
    }
  conv_.speed_limited = n;
  speed_limited_ += n;
}

// Step 0: periodic ghosts mirror their images (flags and fill always; populations only for
// liquid/interface images, so gas costs one byte per ghost, and only those the interior pulls:
// no kernel, conversion or fines pass reads a ghost's other populations, all resolve to the image).
template <class T, class Relax>
void FreeSurfaceSolver<T, Relax>::periodic_exchange() {
  // Ghosts are grouped by the (y,z) row of their image: only rows that hold liquid now, or held it
  // at the previous exchange (so that their ghosts learn they became gas), are copied, a block of
  // consecutive ghosts at a time; the populations over the stretch of the block from its first to
  // its last liquid/interface image (gas ghosts in between receive stale values that nothing reads).
  const std::size_t nruns = periodic_runs_.size();
#pragma omp parallel for schedule(static) if (periodic_ghosts_ > p_.parallel.periodic_ghosts)
  for (std::size_t r = 0; r < nruns; ++r) {
    PeriodicRun& run = periodic_runs_[r];
    const bool active = row_active_[run.row] != 0;
    if (!active && !run.was_active) continue;
    run.was_active = active;
    for (std::size_t k = run.begin; k < run.end; ++k) {
      const PeriodicBlock& b = periodic_blocks_[k];
      std::uint8_t* fg = flags_.data() + b.ghost;
      const std::uint8_t* fi = flags_.data() + b.image;
      for (std::size_t q = 0; q < b.length; ++q) fg[q] = fi[q] & fs::kTypeMask;
      std::memcpy(fill_.data() + b.ghost, fill_.data() + b.image, b.length * sizeof(double));
      constexpr std::uint8_t held = fs::kLiquid | fs::kInterface;
      std::size_t lo = 0, hi = b.length;
      while (lo < hi && !(fg[lo] & held)) ++lo;
      while (hi > lo && !(fg[hi - 1] & held)) --hi;
      if (lo == hi) continue;
      for (int i = 1; i < d3q19::Q; ++i)
        if (b.pulled >> i & 1) std::memcpy(f_[i] + b.ghost + lo, f_[i] + b.image + lo, (hi - lo) * sizeof(T));
    }
  }
}

// Step 1 (1a mass exchange, 1b gas-side reconstruction, 1c collision), fused in one pull pass.
template <class T, class Relax>
void FreeSurfaceSolver<T, Relax>::stream_exchange_collide() {
  // Covered liquid/interface cells are flagged for the kernel only (kSolid), then unflagged.
  auto mark = [this](bool on) {
    const auto& covered = coverage_->covered;
    const std::size_t n = covered.size();
#pragma omp parallel for schedule(static) if (coverage_->slots > p_.parallel.psm_slots)
    for (std::size_t s = 0; s < n; ++s) {
      const auto& sp = covered[s];
      for (std::uint32_t k = 0; k < sp.length; ++k) {
        const std::size_t cell = sp.start + k;
        if (!(flags_[cell] & (fs::kLiquid | fs::kInterface))) continue;
        if (on) { flags_[cell] |= fs::kSolid; slot_[cell] = sp.slot + k; }
        else flags_[cell] &= std::uint8_t(~fs::kSolid);
      }
    }
  };
  if (coverage_) mark(true);
  std::visit([this](const auto& col) { kernel(col); }, collision_);
  if (coverage_) mark(false);
  f_.swap(g_);
}

template <class T, class Relax>
template <class Col>
void FreeSurfaceSolver<T, Relax>::kernel(const Col& col) {
  using namespace d3q19;
  const Grid& g = grid();
  const std::size_t nspans = spans_.size();
  const bool use_normal = p_.reconstruction == fs::Reconstruction::gas_and_normal;
  const bool datum = p_.surface_at_fill && (p_.gravity[0] != 0.0 || p_.gravity[1] != 0.0 || p_.gravity[2] != 0.0);
  const bool surf = p_.stress_at_surface;
  const T grav[3] = {T(p_.gravity[0]), T(p_.gravity[1]), T(p_.gravity[2])};
  // gas density at the midpoint of link i of a cell whose surface lies at x_s along its unit
  // normal n: rho_G (1 + 3 g.(x - x_s)) + rho_G (1 - 1.5 c_i.g_n), g_n = (g.n) n (without the datum:
  // rho_G; without a normal, g_n = g)
  psm::SolidCoverageOf<T>* cov = coverage_;
  const bool stream = register_store_mode(g, g_, true) == Store::stream;  // outputs aligned alike
#pragma omp parallel if (active_cells_ > p_.parallel.free_surface_cells)
  {
    const Col col_t = col;
    auto rates = bind_rates<T>(col_t, relax_);  // lbm/cell_update.hpp (state writes bounded per span below)
    const UniformAcceleration<T> gravity{{grav[0], grav[1], grav[2]}};
    std::ptrdiff_t off[Q], off_h[Q];  // off_h: the link's horizontal part (free-slip bed)
    int mirror[Q];                    // the link mirrored in the bed plane
    const T* in[Q];
    T* out[Q];
    for (int i = 0; i < Q; ++i) {
      off[i] = g.offset(c[i][0], c[i][1], c[i][2]);
      off_h[i] = g.offset(c[i][0], c[i][1], 0);
      for (int m = 0; m < Q; ++m)
        if (c[m][0] == c[i][0] && c[m][1] == c[i][1] && c[m][2] == -c[i][2]) mirror[i] = m;
      in[i] = f_[i];
      out[i] = g_[i];
    }
    const std::uint8_t* flags = flags_.data();
    const std::uint8_t* near_wall = near_wall_.data();
    const double* fill = fill_.data();
    double* mass = mass_.data();
    T* rho_p = rho_.data();
    T* const u_p[3] = {u_[0].data(), u_[1].data(), u_[2].data()};
    constexpr std::size_t W = std::size_t(simd::Vec<T>::width);
    psm::SlotArrays<T> slots{};  // the coverage's slot arrays (lbm/psm/solid_term.hpp)
    if (cov) slots = psm::SlotArrays<T>(*cov);
    const std::size_t aligned_cell = g.index(1, 1, 1);  // 64-byte aligned in every array (Populations)
    auto liquid_run = [&](std::size_t c0, std::size_t n, auto walls) __attribute__((always_inline)) {
#pragma GCC ivdep
      for (std::size_t q = 0; q < n; ++q) {
        const std::size_t cell = c0 + q;
        T s[Q];
        double dm = 0.0;  // (1a) full exchange; double: m = rho (liquid_run_simd.hpp)
        s[0] = in[0][cell];
#pragma GCC unroll 18
        for (int i = 1; i < Q; ++i) {
          const T fin = in[i][cell - off[i]];
          if constexpr (decltype(walls)::value) {
            const bool wall = (flags[cell - off[i]] & fs::kWall) != 0;  // half-way bounce-back
            const T fo = in[opp[i]][cell];
            s[i] = wall ? fo : fin;
            if constexpr (fs::liquid_holds_mass<T>) dm += wall ? 0.0 : double(fin) - double(fo);
          } else {
            s[i] = fin;
            if constexpr (fs::liquid_holds_mass<T>) dm += double(fin) - double(in[opp[i]][cell]);
          }
        }
        if constexpr (fs::liquid_holds_mass<T>) mass_[cell] += dm;
        const CellMoments<T> cm = update_cell(s, cell, col_t, rates, gravity);  // lbm/cell_update.hpp
#pragma GCC unroll 19
        for (int i = 0; i < Q; ++i) out[i][cell] = s[i];
        rho_[cell] = cm.rho;
        u_[0][cell] = cm.u[0]; u_[1][cell] = cm.u[1]; u_[2][cell] = cm.u[2];
      }
    };
    // Runs of liquid cells a register at a time (providers with a register form): a partial
    // register up to the alignment of the outputs, whole registers with streaming stores, a partial
    // tail; a register with a cell next to a wall takes the form with the wall tests. The source
    // rows of the span kAhead on are prefetched, one line per array and register (as in the plain
    // core, lbm/stream_collide_simd.hpp), with its density and velocity.
    const T* rpf[Q];
    std::size_t pf_len = 0, pf_start = 0;
    // The end cells of span a, interface cells as a rule: the lines of their outgoing populations,
    // which no liquid neighbour's register loads, and of their fields.
    auto prefetch_span_ends = [&](std::size_t a) __attribute__((always_inline)) {
      const std::size_t first = spans_[a].start, last = first + spans_[a].length - 1;
      for_q<Q>([&](auto i) __attribute__((always_inline)) { __builtin_prefetch(in[i] + last, 0, 3); });
      if (last - first >= W) for_q<Q>([&](auto i) __attribute__((always_inline)) { __builtin_prefetch(in[i] + first, 0, 3); });
      __builtin_prefetch(mass + last, 1, 3);
      __builtin_prefetch(fill + last, 0, 3);
      __builtin_prefetch(rho_p + last, 1, 3);
      for (int d = 0; d < 3; ++d) __builtin_prefetch(u_p[d] + last, 1, 3);
    };
    // n cells from q in one register: with the wall tests if one of them is next to a wall;
    // covered: the PSM collision with the slots of cs. A provider that writes every lane's state
    // byte (records_state) keeps to the span (bound_state_writes, set per span): the lanes of a
    // partial register past n within the span are cells this thread updates later, in order.
    auto register_cells = [&](std::size_t q, std::size_t n, auto streamed, auto covered,
                              const fs::CoveredSlots<T>* cs) __attribute__((always_inline)) {
      constexpr bool st = decltype(streamed)::value, cv = decltype(covered)::value;
      if constexpr (has_register_form<Relax>::value) {
        if (fs::any_byte_set(near_wall + q, int(n)))
          fs::liquid_register<true, st, cv>(in, out, off, q, int(n), flags, fs::kWall, mass, rho_p, u_p, col_t, rates, gravity, cs);
        else fs::liquid_register<false, st, cv>(in, out, off, q, int(n), flags, fs::kWall, mass, rho_p, u_p, col_t, rates, gravity, cs);
      }
    };
    const std::false_type plain{};
    // Runs of interface cells (double populations): a register at a time from this length on.
    constexpr std::size_t kInterfaceRun = 4;
    const std::ptrdiff_t axis[3] = {g.offset(1, 0, 0), g.offset(0, 1, 0), g.offset(0, 0, 1)};
    auto register_run = [&](std::size_t base, std::size_t k, std::size_t k1) __attribute__((always_inline)) {
      std::size_t q = base + k;
      const std::size_t e = base + k1;
      if (stream) {
        const std::size_t head = std::min(e - q, (W - (q - aligned_cell) % W) % W);
        if (head) register_cells(q, head, std::false_type{}, plain, nullptr);
        q += head;
      }
      for (; q + W <= e; q += W) {
        if (q - base < pf_len) {
          for_q<Q>([&](auto i) __attribute__((always_inline)) { __builtin_prefetch(rpf[i] + (q - base), 0, 3); });
          const std::size_t pq = pf_start + (q - base);
          if constexpr (fs::liquid_holds_mass<T>) __builtin_prefetch(mass + pq, 1, 3);
          __builtin_prefetch(rho_p + pq, 1, 3);
          for (int d = 0; d < 3; ++d) __builtin_prefetch(u_p[d] + pq, 1, 3);
        }
        if (stream) register_cells(q, W, std::true_type{}, plain, nullptr);
        else register_cells(q, W, std::false_type{}, plain, nullptr);
      }
      if (q < e) register_cells(q, e - q, std::false_type{}, plain, nullptr);
    };
#pragma omp for schedule(dynamic, 16)
    for (std::size_t sp = 0; sp < nspans; ++sp) {
      const std::size_t base = spans_[sp].start, len = spans_[sp].length;
      const std::size_t a = sp + kAhead < nspans ? sp + kAhead : sp;
      prefetch_span_ends(a);
      if constexpr (has_register_form<Relax>::value) {
        for (int i = 0; i < Q; ++i) rpf[i] = in[i] + (std::ptrdiff_t(spans_[a].start) - off[i]);
        pf_len = spans_[a].length;
        pf_start = spans_[a].start;
      }
      std::size_t k = 0;
      bound_state_writes(rates, base + len);
      const bool slip_span = p_.free_slip_bed && g.coords(base)[2] == 1;
      while (k < len) {
        // Runs of liquid cells go a register of cells at a time when the provider has a register
        // form (liquid_run_simd.hpp; covered liquid cells too), else through a branch-free loop
        // that the compiler vectorises across cells, bulk runs (no link can end in a wall) without
        // the per-link wall tests; interface cells and the rest take the general path.
        std::size_t k1 = k;
        if (!slip_span) {  // bed row with free slip: every cell by the general path
        if constexpr (has_register_form<Relax>::value) {
          while (k1 < len && flags[base + k1] == fs::kLiquid) ++k1;
          if (k1 > k) {
            register_run(base, k, k1);
            k = k1;
            continue;
          }
          // liquid cells covered by particles: registers of cells with consecutive slots (a partial
          // one for the run's end); a slot break one cell at a time by the general path below
          while (k1 < len && flags[base + k1] == (fs::kLiquid | fs::kSolid)) ++k1;
          bool done = false;
          while (k < k1) {
            const std::size_t q = base + k, n = std::min(W, k1 - k);
            if (slot_[q + n - 1] - slot_[q] != n - 1) break;
            const fs::CoveredSlots<T> cs{&slots, slot_[q]};
            if (n == W && stream && (q - aligned_cell) % W == 0) register_cells(q, W, std::true_type{}, std::true_type{}, &cs);
            else register_cells(q, n, std::false_type{}, std::true_type{}, &cs);
            k += n;
            done = true;
          }
          if (done) continue;
          if constexpr (std::is_same_v<T, double>) {
            if (k1 == k) {
              while (k1 < len && flags[base + k1] == fs::kInterface) ++k1;
              const std::size_t run = k1 - k;
              if (run >= kInterfaceRun) {
                const fs::InterfaceInputs iface{flags, fill, mass, rho_p, u_p, axis, p_.rho_gas, p_.gravity.data(), use_normal, datum, surf};
                for (const std::size_t e = k + run; k < e; k += std::min(W, e - k))
                  fs::interface_register(in, out, off, base + k, int(std::min(W, e - k)), iface, col_t, rates, gravity);
                continue;
              }
            }
            if (k1 == k) {  // interface cells covered by particles, consecutive slots: the same with the solid term
              while (k1 < len && flags[base + k1] == (fs::kInterface | fs::kSolid)) ++k1;
              const std::size_t run = k1 - k;
              if (run >= kInterfaceRun && slot_[base + k + run - 1] - slot_[base + k] == run - 1) {
                const fs::InterfaceInputs iface{flags, fill, mass, rho_p, u_p, axis, p_.rho_gas, p_.gravity.data(), use_normal, datum, surf};
                for (const std::size_t e = k + run; k < e; k += std::min(W, e - k)) {
                  const fs::CoveredSlots<T> cs{&slots, slot_[base + k]};
                  fs::interface_register<true>(in, out, off, base + k, int(std::min(W, e - k)), iface, col_t, rates, gravity, &cs);
                }
                continue;
              }
            }
          }
        } else {
          while (k1 < len && flags[base + k1] == fs::kLiquid && !near_wall[base + k1]) ++k1;
          if (k1 > k) {
            liquid_run(base + k, k1 - k, std::false_type{});
            k = k1;
            continue;
          }
          while (k1 < len && flags[base + k1] == fs::kLiquid && near_wall[base + k1]) ++k1;
          if (k1 > k) {
            liquid_run(base + k, k1 - k, std::true_type{});
            k = k1;
            continue;
          }
        }
        }  // !slip_span
        const std::size_t cell = base + k;
        ++k;
        // General path: interface cells, and liquid cells covered by particles (kSolid).
        const std::uint8_t self = flags[cell];
        const bool self_liquid = (self & fs::kLiquid) != 0;
        T s[Q];
        double dm = 0.0;
        s[0] = in[0][cell];
        {
          // Reconstruction uses this cell's velocity of the previous step.
          const T uo[3] = {u_[0][cell], u_[1][cell], u_[2][cell]};
          const T usq = T(1.5) * (uo[0] * uo[0] + uo[1] * uo[1] + uo[2] * uo[2]);
          const bool normal_rule = use_normal && !self_liquid;
          double nrm[3] = {0.0, 0.0, 0.0};
          if (normal_rule || ((datum || surf) && !self_liquid)) normal(cell, nrm);
          const double ex = fill[cell];
          // hydrostatic gas density at link midpoints: rho_G (1 + 3 g.(-c_i/2 - n (eps - 1/2)))
          double gs = 0.0;  // rho_G 3 g.(x - x_s)
          // the gravity of the link term: its part along the normal, g_n = (g.n) n (the pressure is
          // uniform along the surface, so the liquid's pressure gradient there is rho g_n; with the
          // whole g a sheet on an incline would feel a spurious pressure gradient along the slope)
          double gl[3] = {p_.gravity[0], p_.gravity[1], p_.gravity[2]};
          const double nn = self_liquid ? 0.0 : std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
          const double e = std::clamp(ex, 0.0, 1.0) - 0.5;
          if (datum && !self_liquid) {
            if (nn > 1e-9) {
              double gn = 0.0;
              for (int d = 0; d < 3; ++d) gs -= 3.0 * p_.rho_gas * p_.gravity[d] * nrm[d] / nn * e;
              for (int d = 0; d < 3; ++d) gn += p_.gravity[d] * (nrm[d] / nn);
              for (int d = 0; d < 3; ++d) gl[d] = gn * (nrm[d] / nn);
            }
          }
          for (int i = 1; i < Q; ++i) {
            const std::size_t nb = cell - off[i];
            const std::uint8_t fn = flags[nb];
            const T fo = in[opp[i]][cell];
            // (1b) f_i = f_i^eq(rho_G,u) + f_ibar^eq(rho_G,u) - f_ibar, in shifted form
            auto reconstruct = [&] {
              const T cu = T(c[i][0]) * uo[0] + T(c[i][1]) * uo[1] + T(c[i][2]) * uo[2];
              const T rg = T(gs + (datum ? p_.rho_gas * (1.0 - 1.5 * (c[i][0] * gl[0] + c[i][1] * gl[1] + c[i][2] * gl[2])) : p_.rho_gas));
              return T(2 * w[i]) * (rg * (T(1) + T(4.5) * cu * cu - usq) - T(1)) - fo;
            };
            if (fn & fs::kWall) {
              s[i] = fo;
              if (slip_span && c[i][2] == 1 && (c[i][0] != 0 || c[i][1] != 0)) {
                // specular reflection at the bed: f_(cx,cy,+1) from the cell's neighbour at the same
                // height, its post-collision f_(cx,cy,-1), when that neighbour holds fluid (else
                // bounce-back). Mass exchange as over a fluid link: the neighbour sees the mirror link.
                const std::size_t nb2 = resolve(cell - off_h[i]);
                const std::uint8_t f2 = flags[nb2];
                if (f2 & (fs::kLiquid | fs::kInterface)) {
                  const T fin = in[mirror[i]][nb2];
                  const double wgt = (self_liquid || (f2 & fs::kLiquid)) ? 1.0 : 0.5 * (ex + fill[nb2]);
                  dm += wgt * (double(fin) - double(fo));
                  s[i] = fin;
                }
              }
            } else if (fn & fs::kGas) {
              if (surf) {
                // the condition at the surface, q link lengths towards the gas (surface_stress.hpp);
                // the gas density there: rho_G (1 + 3 g.(x - q c_i - x_s)), g_n along the link
                const std::size_t behind = cell + off[i];
                const double q = fs::surface_link_distance(e, c[i][0] * nrm[0] + c[i][1] * nrm[1] + c[i][2] * nrm[2], nn,
                                                           (flags[behind] & fs::kLiquid) ? 1.0 : 0.0);
                const T cu = T(c[i][0]) * uo[0] + T(c[i][1]) * uo[1] + T(c[i][2]) * uo[2];
                const T rg = T(datum ? gs + p_.rho_gas * (1.0 - 3.0 * q * (c[i][0] * gl[0] + c[i][1] * gl[1] + c[i][2] * gl[2])) : p_.rho_gas);
                const T D = T(w[i]) * (rg * (T(1) + T(4.5) * cu * cu - usq) - T(1));
                s[i] = fs::surface_link_population<T>(T(q), fo, in[opp[i]][behind], in[i][cell], D);
              } else {
                s[i] = reconstruct();  // only interface cells touch gas
              }
            } else {
              const T fin = in[i][nb];
              const double wgt = (self_liquid || (fn & fs::kLiquid)) ? 1.0 : 0.5 * (ex + fill[nb]);
              dm += wgt * (double(fin) - double(fo));  // (1a) Koerner eq. 7-9
              const double cn = c[i][0] * nrm[0] + c[i][1] * nrm[1] + c[i][2] * nrm[2];
              s[i] = (normal_rule && cn < 0.0) ? reconstruct() : fin;
            }
          }
        }
        if (fs::liquid_holds_mass<T> || !self_liquid) mass_[cell] += dm;
        // (1c) the cell update with gravity (lbm/cell_update.hpp); a partially saturated cell
        // (kSolid) with the solid term, its outputs weighted by the cell's fluid share phi
        CellMoments<T> cm;
        if (self & fs::kSolid) {
          const std::size_t sl = slot_[cell];
          psm::SolidTerm<T> solid = slots.template load<T>(sl);
          cm = update_cell(s, cell, col_t, rates, gravity, solid);
          const T phi = self_liquid ? T(1) : T(std::clamp(fill[cell], 0.0, 1.0));
          slots.store(sl, solid.beta, cm.rho, cm.u, cm.F, phi);
        } else {
          cm = update_cell(s, cell, col_t, rates, gravity);
        }
        for (int i = 0; i < Q; ++i) out[i][cell] = s[i];
        rho_[cell] = cm.rho;
        u_[0][cell] = cm.u[0]; u_[1][cell] = cm.u[1]; u_[2][cell] = cm.u[2];
      }
    }
    if (stream) stream_fence();
  }
}

// Step 2: which interface cells convert (hysteresis kappa; forced conversion of isolated cells).
template <class T, class Relax>
void FreeSurfaceSolver<T, Relax>::mark_conversions() {
  using namespace d3q19;
  const Grid& g = grid();
  const double kappa = p_.hysteresis;
  const std::size_t nspans = spans_.size();
  std::size_t forced = 0;
#pragma omp parallel reduction(+ : forced) if (active_cells_ > p_.parallel.free_surface_cells)
  {
    auto& lf = tl_fill_[omp_get_thread_num()];
    auto& le = tl_empty_[omp_get_thread_num()];
    lf.clear();
    le.clear();
    std::ptrdiff_t off[Q];
    for (int i = 0; i < Q; ++i) off[i] = g.offset(c[i][0], c[i][1], c[i][2]);
#pragma omp for schedule(dynamic, 16)
    for (std::size_t sp = 0; sp < nspans; ++sp)
      for (std::size_t k = next_interface(sp, 0); k < spans_[sp].length; k = next_interface(sp, k + 1)) {
        const std::size_t cell = spans_[sp].start + k;
        if (flags_[cell] != fs::kInterface) continue;
        const double rho = double(rho_[cell]), m = mass_[cell];
        if (m > (1.0 + kappa) * rho) { flags_[cell] |= fs::kToFill; lf.push_back(cell); continue; }
        if (m < -kappa * rho) { flags_[cell] |= fs::kToEmpty; le.push_back(cell); continue; }
        bool gas = false;
        int liquid = 0;
        for (int i = 1; i < Q; ++i) {
          const std::uint8_t fn = flags_[cell + off[i]] & fs::kTypeMask;
          gas |= fn == fs::kGas;
          liquid += fn == fs::kLiquid;
        }
        if (!gas) { flags_[cell] |= fs::kToFill; lf.push_back(cell); ++forced; }
        else if (liquid <= p_.isolated_liquid_neighbours && m < p_.isolated_fill * rho) { flags_[cell] |= fs::kToEmpty; le.push_back(cell); ++forced; }
      }
  }
  to_fill_.clear();
  to_empty_.clear();
  for (auto& v : tl_fill_) to_fill_.insert(to_fill_.end(), v.begin(), v.end());
  for (auto& v : tl_empty_) to_empty_.insert(to_empty_.end(), v.begin(), v.end());
  std::sort(to_fill_.begin(), to_fill_.end());  // deterministic order whatever the thread count
  std::sort(to_empty_.begin(), to_empty_.end());
  conv_ = ConversionCounts{};
  conv_.forced = forced;
}

// Step 3: neighbour conversions (Thuerey 2007 sec. 4.4.2). Sequential: the lists are short.
template <class T, class Relax>
void FreeSurfaceSolver<T, Relax>::convert_cells() {
  using namespace d3q19;
  const Grid& g = grid();
  std::ptrdiff_t off[Q];
  for (int i = 0; i < Q; ++i) off[i] = g.offset(c[i][0], c[i][1], c[i][2]);
  // (a) filling wins: a neighbour of a filled cell is not emptied in the same step.
  for (const std::size_t x : to_fill_)
    for (int i = 1; i < Q; ++i) {
      const std::size_t nb = resolve(x + off[i]);
      if (flags_[nb] & fs::kToEmpty) { flags_[nb] &= std::uint8_t(~fs::kToEmpty); ++conv_.cancelled; }
    }
  to_empty_.erase(std::remove_if(to_empty_.begin(), to_empty_.end(),
                                 [this](std::size_t x) { return !(flags_[x] & fs::kToEmpty); }),
                  to_empty_.end());
  // Excess of the converting cells, with their normals taken before any fill changes.
  excess_.clear();
  for (const std::size_t x : to_fill_) {
    Excess e{x, mass_[x] - double(rho_[x]), {0, 0, 0}, true};
    normal(x, e.n);
    excess_.push_back(e);
  }
  for (const std::size_t x : to_empty_) {
    Excess e{x, mass_[x], {0, 0, 0}, false};
    normal(x, e.n);
    excess_.push_back(e);
  }
  // (b) gas neighbours of filled cells become interface cells.
  created_.clear();
  for (const std::size_t x : to_fill_)
    for (int i = 1; i < Q; ++i) {
      const std::size_t nb = resolve(x + off[i]);
      if (flags_[nb] != fs::kGas) continue;
      flags_[nb] = fs::kInterface | fs::kNew;
      mass_[nb] = 0.0;
      fill_[nb] = 0.0;
      created_.push_back(nb);
    }
  // ... initialised with the equilibrium of the average density and velocity of their
  // liquid/interface neighbours (not other new cells).
  for (const std::size_t x : created_) {
    double r = 0.0, uu[3] = {0.0, 0.0, 0.0};
    int n = 0;
    for (int i = 1; i < Q; ++i) {
      const std::size_t nb = resolve(x + off[i]);
      const std::uint8_t fn = flags_[nb];
      if (!(fn & (fs::kLiquid | fs::kInterface)) || (fn & fs::kNew)) continue;
      r += double(rho_[nb]);
      for (int d = 0; d < 3; ++d) uu[d] += double(u_[d][nb]);
      ++n;
    }
    if (n > 0) { r /= n; for (double& v : uu) v /= n; }
    else r = p_.rho_gas;
    T ut[3] = {T(uu[0]), T(uu[1]), T(uu[2])}, seq[Q];
    equilibrium_shifted(T(r - 1.0), T(r), ut, seq);
    for (int i = 0; i < Q; ++i) f_[i][x] = seq[i];
    rho_[x] = T(r);
    for (int d = 0; d < 3; ++d) u_[d][x] = ut[d];
    const auto cc = g.coords(x);
    row_active_[std::size_t(cc[2]) * g.sy + cc[1]] = 1;
  }
  // (c) liquid neighbours of emptied cells become interface cells (keeping their mass, rho).
  for (const std::size_t x : to_empty_)
    for (int i = 1; i < Q; ++i) {
      const std::size_t nb = resolve(x + off[i]);
      if (flags_[nb] == fs::kLiquid) { mass_[nb] = mass(nb); flags_[nb] = fs::kInterface; }
    }
  // (d) the converting cells take their new type.
  for (const std::size_t x : to_fill_) { flags_[x] = fs::kLiquid; fill_[x] = 1.0; }
  for (const std::size_t x : to_empty_) { flags_[x] = fs::kGas; fill_[x] = 0.0; }
  for (const std::size_t x : created_) flags_[x] = fs::kInterface;
  conv_.filled = to_fill_.size();
  conv_.emptied = to_empty_.size();
  conv_.created = created_.size();
}

// Step 4: excess mass along the normal (Thuerey 2007 eq. 4.9), to interface neighbours only.
template <class T, class Relax>
void FreeSurfaceSolver<T, Relax>::distribute_excess() {
  using namespace d3q19;
  const Grid& g = grid();
  std::ptrdiff_t off[Q];
  for (int i = 0; i < Q; ++i) off[i] = g.offset(c[i][0], c[i][1], c[i][2]);
  for (const Excess& e : excess_) {
    mass_[e.cell] = e.filled ? double(rho_[e.cell]) : 0.0;
    std::size_t nbs[Q];
    double wts[Q], wsum = 0.0;
    int n = 0;
    for (int i = 1; i < Q; ++i) {
      const std::size_t nb = resolve(e.cell + off[i]);
      if (flags_[nb] != fs::kInterface) continue;
      bool dup = false;  // a periodic image can be reached by two links on tiny spans
      for (int k = 0; k < n; ++k) dup |= nbs[k] == nb;
      if (dup) continue;
      const double cn = c[i][0] * e.n[0] + c[i][1] * e.n[1] + c[i][2] * e.n[2];
      nbs[n] = nb;
      wts[n] = std::max(0.0, e.filled ? cn : -cn);
      wsum += wts[n];
      ++n;
    }
    if (n == 0) { pool_ += e.amount; continue; }
    if (!(wsum > 1e-12)) { for (int k = 0; k < n; ++k) wts[k] = 1.0; wsum = n; }
    for (int k = 0; k < n; ++k) mass_[nbs[k]] += e.amount * (wts[k] / wsum);
  }
}

// Step 5: work lists, fill levels, and the pool spread over the interface cells.
template <class T, class Relax>
void FreeSurfaceSolver<T, Relax>::finish_step() {
  rebuild_spans();
  const std::size_t nspans = spans_.size();
  double share = 0.0;
  if (pool_ != 0.0) {
    std::size_t ni = 0;
#pragma omp parallel for reduction(+ : ni) schedule(static) if (active_cells_ > p_.parallel.free_surface_cells)
    for (std::size_t sp = 0; sp < nspans; ++sp)
      for (std::size_t k = next_interface(sp, 0); k < spans_[sp].length; k = next_interface(sp, k + 1))
        ni += flags_[spans_[sp].start + k] == fs::kInterface;
    if (ni > 0) { share = pool_ / double(ni); pool_ -= share * double(ni); }
  }
#pragma omp parallel for schedule(static) if (active_cells_ > p_.parallel.free_surface_cells)
  for (std::size_t sp = 0; sp < nspans; ++sp)
    for (std::size_t k = next_interface(sp, 0); k < spans_[sp].length; k = next_interface(sp, k + 1)) {
      const std::size_t cell = spans_[sp].start + k;
      if (flags_[cell] != fs::kInterface) continue;
      mass_[cell] += share;
      fill_[cell] = std::clamp(mass_[cell] / double(rho_[cell]), 0.0, 1.0);
    }
}

template <class T, class Relax>
void FreeSurfaceSolver<T, Relax>::rebuild_spans() {
  const Grid& g = grid();
  spans_.clear();
  spans_rows_ = 0;
  active_cells_ = 0;
  for (int z = 1; z <= g.nz; ++z)
    for (int y = 1; y <= g.ny; ++y) {
      auto& ra = row_active_[std::size_t(z) * g.sy + y];
      if (!ra) continue;
      ++spans_rows_;
      const std::size_t row = g.index(0, y, z), end = std::size_t(g.nx) + 1;
      const std::uint8_t* fl = flags_.data() + row;
      constexpr std::uint8_t held = fs::kLiquid | fs::kInterface;
      bool any = false;
      for (std::size_t x = 1; x < end;) {
        const std::size_t start = fs::find_flag(fl, x, end, held, true);
        x = fs::find_flag(fl, start, end, held, false);
        if (x > start) {
          spans_.push_back({row + start, std::uint32_t(x - start)});
          active_cells_ += x - start;
          any = true;
        }
      }
      if (!any) ra = 0;
    }
}

template <class T, class Relax>
double FreeSurfaceSolver<T, Relax>::total_mass() const {
  // Fixed association (lbm/ordered_sum.hpp): the sum does not depend on the thread count.
  const double m = ordered_sum(
      spans_.size(),
      [this](std::size_t s) {
        double r = 0.0;
        for (std::uint32_t k = 0; k < spans_[s].length; ++k) r += mass(spans_[s].start + k);
        return r;
      },
      active_cells_ > p_.parallel.free_surface_cells);
  return m + pool_;
}

template <class T, class Relax>
FreeSurfaceInvariants FreeSurfaceSolver<T, Relax>::invariants() const {
  using namespace d3q19;
  const Grid& g = grid();
  FreeSurfaceInvariants r;
  for (int z = 1; z <= g.nz; ++z)
    for (int y = 1; y <= g.ny; ++y)
      for (int x = 1; x <= g.nx; ++x) {
        const std::size_t cell = g.index(x, y, z);
        const std::uint8_t fl = flags_[cell];
        if (fl & fs::kWall) continue;
        if (fl == fs::kGas) { ++r.gas; continue; }
        if (fl == fs::kLiquid) {
          ++r.liquid;
          for (int i = 1; i < Q; ++i)
            if (flags_[resolve(cell + g.offset(c[i][0], c[i][1], c[i][2]))] == fs::kGas) { ++r.liquid_touching_gas; break; }
        } else {
          ++r.interface;
          r.min_interface_fill = std::min(r.min_interface_fill, fill_[cell]);
          r.max_interface_fill = std::max(r.max_interface_fill, fill_[cell]);
          r.max_held_excess = std::max(r.max_held_excess, std::fabs(mass_[cell] - fill_[cell] * double(rho_[cell])));
        }
        if (!std::isfinite(mass_[cell]) || !std::isfinite(double(rho_[cell]))) r.finite = false;
        for (int i = 0; i < Q; ++i)
          if (!std::isfinite(double(f_[i][cell]))) r.finite = false;
      }
  return r;
}

template <class T, class Relax>
std::uint16_t FreeSurfaceSolver<T, Relax>::link_receiver(const std::array<int, 3>& x, int i, int d) const {
  using namespace d3q19;
  const Grid& g = grid();
  const int n[3] = {g.nx, g.ny, g.nz};
  const int p[3] = {x[0] + c[i][0], x[1] + c[i][1], x[2] + c[i][2]};
  const std::uint16_t wid = geo_.wall(geo_.periodic_image(p[0], p[1], p[2]));
  if (wid >= Geometry::kPadding || c[i][d] == 0) return Geometry::kPadding;
  std::uint16_t rec = wid;
  if (!geo_.periodic()[d] && (p[d] == 0 || p[d] == n[d] + 1)) rec = geo_.face_wall(Face(2 * d + (p[d] == 0 ? 0 : 1)));
  const bool tangential_at_slip_bed = p_.free_slip_bed && rec == geo_.face_wall(Face::z_min) && d != 2 && p[2] == 0;
  return tangential_at_slip_bed ? Geometry::kPadding : rec;
}

template <class T, class Relax>
std::vector<std::array<double, 3>> FreeSurfaceSolver<T, Relax>::wall_forces(int count) const {
  using namespace d3q19;
  const Grid& g = grid();
  std::vector<std::array<double, 3>> F(std::size_t(std::max(count, 0)), std::array<double, 3>{0.0, 0.0, 0.0});
  for (const auto& sp : spans_)
    for (std::uint32_t k = 0; k < sp.length; ++k) {
      const std::size_t cell = sp.start + k;
      if (!near_wall_[cell]) continue;  // no link of this cell ends in a wall (setup)
      const auto x = g.coords(cell);
      // kinematic formulation: rho_f/rho_ref of the cell; an interface cell pushes with the wetted
      // share of its face, its fill (the side-wall hydrostatic force of a 2-cell layer within 4%,
      // against 13% with full populations: tests/free_surface/test_rest.cpp)
      for (int i = 1; i < Q; ++i) {
        const double mom = link_momentum(cell, i);
        for (int d = 0; d < 3; ++d) {
          const std::uint16_t rec = link_receiver(x, i, d);
          if (rec < count) F[rec][d] += mom * c[i][d];
        }
      }
    }
  return F;
}

template <class T, class Relax>
void FreeSurfaceSolver<T, Relax>::track_wall_impulse(const std::vector<int>& walls) {
  using namespace d3q19;
  const Grid& g = grid();
  int count = 0;
  for (int w : walls) count = std::max(count, w + 1);
  impulse_.assign(std::size_t(count), {0.0, 0.0, 0.0});
  impulse_cells_.clear();
  impulse_links_.clear();
  auto tracked = [&](std::uint16_t rec) { return std::find(walls.begin(), walls.end(), int(rec)) != walls.end(); };
  for (const auto& sp : static_spans_)  // walls are static: every cell that may ever hold fluid
    for (std::uint32_t k = 0; k < sp.length; ++k) {
      const std::size_t cell = sp.start + k;
      if (!near_wall_[cell]) continue;
      const auto x = g.coords(cell);
      const auto first = std::uint32_t(impulse_links_.size());
      for (int i = 1; i < Q; ++i) {
        ImpulseLink l{std::uint8_t(i), {Geometry::kPadding, Geometry::kPadding, Geometry::kPadding}};
        bool any = false;
        for (int d = 0; d < 3; ++d) {
          const std::uint16_t rec = link_receiver(x, i, d);
          if (rec != Geometry::kPadding && tracked(rec)) l.receiver[std::size_t(d)] = rec, any = true;
        }
        if (any) impulse_links_.push_back(l);
      }
      const auto n = std::uint32_t(impulse_links_.size()) - first;
      if (n) impulse_cells_.push_back({cell, first, n});
    }
}

template <class T, class Relax>
void FreeSurfaceSolver<T, Relax>::accumulate_wall_impulse() {
  using namespace d3q19;
  // This step's momentum per wall in kOrderedSumBlocks blocks of the cell list (lbm/ordered_sum.hpp:
  // the same bits on any thread count), added to the running sums in block order. Threaded with
  // the step's other loops (so the threaded tests, ParallelThresholds::always, run it): `simulate`
  // tracks every wall (the main job's 8 walls: 0.4-0.5 ms a step serial, docs/performance.md, session 20).
  const std::size_t nw = impulse_.size(), nc = impulse_cells_.size();
  impulse_part_.assign(std::size_t(kOrderedSumBlocks) * nw, {0.0, 0.0, 0.0});  // (capacity kept: no allocation)
#pragma omp parallel for schedule(static) if (active_cells_ > p_.parallel.free_surface_cells)
  for (int b = 0; b < kOrderedSumBlocks; ++b) {
    std::array<double, 3>* part = impulse_part_.data() + std::size_t(b) * nw;
    for (std::size_t q = nc * std::size_t(b) / kOrderedSumBlocks; q < nc * std::size_t(b + 1) / kOrderedSumBlocks; ++q) {
      const ImpulseCell& ic = impulse_cells_[q];
      if (!(flags_[ic.cell] & (fs::kLiquid | fs::kInterface))) continue;
      for (std::uint32_t k = ic.first; k < ic.first + ic.count; ++k) {
        const ImpulseLink& l = impulse_links_[k];
        const double mom = link_momentum(ic.cell, l.i);
        for (int d = 0; d < 3; ++d)
          if (l.receiver[std::size_t(d)] != Geometry::kPadding) part[l.receiver[std::size_t(d)]][std::size_t(d)] += mom * c[l.i][d];
      }
    }
  }
  for (int b = 0; b < kOrderedSumBlocks; ++b)
    for (std::size_t w = 0; w < nw; ++w)
      for (int d = 0; d < 3; ++d) impulse_[w][std::size_t(d)] += impulse_part_[std::size_t(b) * nw + w][std::size_t(d)];
}

}  // namespace lbm
