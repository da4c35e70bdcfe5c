#pragma once
// Fines exchange (DESIGN 7.2; seed paper Eq. 1-3; issue 6). When a breakable particle breaks, its
// volume V_j becomes fines in the fluid. Per fluid cell k, with V_fluid,k = (1 - E_k) dx^3 the
// volume of its (original) fluid and E_k the PSM solid fraction of the cell:
//   v_k   = V_fines,k / (V_fines,k + V_fluid,k)                              (Eq. 1)
//   rho_f = rho_s v + rho_ff (1 - v)                                         (Eq. 2)
//   mu_f  = mu_ff (1 + 2.5 v + 10.05 v^2 + 0.00273 exp(16.6 v))              (Eq. 3)
// and the fluid core gets, per cell, the density rho_f/rho_ref and the viscosity multiplier
// M = mu_f/mu_ff (FluidSolver::set_fluid_density / set_viscosity_multiplier; the rheology provider
// then relaxes with nu = M mu(gamma_dot)/rho_f, so for Herschel-Bulkley M scales yield stress and
// consistency alike, as the paper's "effective viscosity" does).
// Modes (docs/fines.md):
//   off        nothing is allocated, nothing runs;
//   seed       the paper's Fig. 1: every step the total fines volume V_total is spread over the
//              fluid cells "with particles inside" (cells of the coarse blocks of `seed_block`^3
//              lattice cells that hold a particle-covered cell) at one common fraction
//              v = V_total/(V_total + sum_k V_fluid,k); V_fines,k = v/(1 - v) V_fluid,k; all other
//              cells are original fluid;
//   transport  fines are a conserved volume carried by the fluid's own net mass flux over every link,
//              phi_i(x) = f_i(x) - f_ibar(x + c_i) (the mass the next streaming moves from x to
//              x + c_i), upwind: dV = phi C_upwind with C = V_fines/rho per unit lattice mass; a
//              broken particle's volume is deposited on the fluid cells its sphere overlaps.
//              With the free surface the flux is the solver's own mass exchange (link weight 1,
//              (eps_x + eps_n)/2 between interface cells, 0 to gas and walls; concentration per unit
//              of the cell's mass m), V_fluid,k = (1 - E_k) phi_k dx^3 with phi the fluid share (1
//              liquid, fill interface), and a cell that empties hands its fines to its fluid
//              neighbours: fines go where the liquid goes.
//              `transport_interval` k > 1 (an approximation, docs/fines.md): the transport runs
//              every k-th fluid step with k times that step's flux (multirate splitting: the
//              scalar takes one upwind step of k dt on the fluid's instantaneous flux; CFL k u_lb).
//              k = 1 is the exact path.
// Fines volume is conserved to round-off in every mode: fines() + the volume of unbroken
// breakable particles is constant (tests/psm).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dem/vec3.hpp"
#include "lbm/geometry.hpp"
#include "lbm/ordered_collect.hpp"
#include "lbm/psm/solid_coverage.hpp"
#include "lbm/units.hpp"

namespace coupling::fines {

enum class Mode { off, seed, transport };

// What the fines change in the fluid's rheology (issue 21):
//   viscosity            M = Eq. 3 multiplies the whole apparent viscosity (yield stress and
//                        consistency alike: the paper's "effective viscosity");
//   viscosity_and_yield  Eq. 3 multiplies the consistency, and the cell's yield stress is the base
//                        fluid's plus the fines' tau_y(v) = alpha1 exp(beta1 v) (O'Brien & Julien
//                        1988; data/materials/obrien_julien_1988.toml); a cell without fines keeps
//                        the base fluid's.
enum class FinesRheology { viscosity, viscosity_and_yield };

struct FinesParams {
  Mode mode = Mode::off;
  double rho_ff = 1000.0;   // density of the original fluid [kg/m^3]
  double rho_s = 2000.0;    // density of the fines' solid [kg/m^3] (the breakable material's)
  int seed_block = 4;       // seed: side of the coarse block ("fluid cell" of the paper), lattice cells
  std::array<double, 3> origin{0, 0, 0};  // SI position of the lattice's lower corner (as the PSM)
  std::size_t parallel_cells = 2048;  // transport passes threaded above this many work-list cells
                                      // (lbm::ParallelThresholds::fines_cells)
  FinesRheology rheology = FinesRheology::viscosity;
  double base_yield = 0.0;     // Pa: the base fluid's own yield stress (its rheology's)
  double yield_alpha1 = 0.0;   // Pa, tau_y(v) = alpha1 exp(beta1 v) (viscosity_and_yield)
  double yield_beta1 = 0.0;
  double yield_v_max = 1.0;    // the law's fraction is held at this value beyond it (its measured range)
  double viscosity_cap = 0.0;  // Pa s: cap of the apparent viscosity when a Newtonian base gains a yield stress
  int transport_interval = 1;  // transport: fluid steps per transport step (1: every step, exact)
  // transport: where the holders are >= 90% of a free surface's active cells, those cells are the
  // work list (no marks; the same bits, fines_model_impl.hpp); false keeps the marked list (tests)
  bool dense_work_list = true;
};

// The yield stress [Pa] of a cell with fines fraction v and Eq. 3 multiplier M (FinesRheology).
inline double cell_yield_stress(const FinesParams& p, double v, double M) {
  if (p.rheology == FinesRheology::viscosity) return M * p.base_yield;
  return p.base_yield + (v > 0.0 ? p.yield_alpha1 * std::exp(p.yield_beta1 * std::min(v, p.yield_v_max)) : 0.0);
}

// Eq. 2 and Eq. 3.
inline double mixture_density(double v, double rho_s, double rho_ff) { return rho_s * v + rho_ff * (1.0 - v); }
inline double viscosity_ratio(double v) { return 1.0 + 2.5 * v + 10.05 * v * v + 0.00273 * std::exp(16.6 * v); }

struct FinesStats {
  double in_cells = 0;      // m^3 of fines placed in cells
  double pending = 0;       // m^3 broken but with no cell to go to (seed with no particle-laden cell)
  double mean_v = 0;        // mean v over cells holding fines
  double max_v = 0;
  std::size_t cells = 0;    // cells holding fines
  std::size_t dense_transports = 0;  // transport steps that took the fluid's active cells as the work list
};

class FinesModel {
 public:
  FinesModel(const lbm::Geometry& geometry, const std::vector<lbm::Span>& fluid_spans, const lbm::UnitConverter& units,
             const FinesParams& params);

  Mode mode() const { return p_.mode; }
  const FinesParams& params() const { return p_; }

  // A broken particle: volume V [m^3] at position x [m].
  void add_broken(double volume, const dem::Vec3& x);

  // One fines step, after the fluid step and the DEM sub-steps. `cov` is the PSM coverage of the
  // step (its E gives V_fluid,k), `slot_of(cell)` its slot or -1. `population(i, cell)` reads the
  // post-collision populations (transport). Then pushes rho_f and M to the fluid through
  // set_density(cell, rho_f/rho_ref) and set_multiplier(cell, M).
  template <class S, class Fluid>
  void update(const lbm::psm::SolidCoverageOf<S>& cov, Fluid& fluid);

  // Totals (m^3): fines in cells + pending = total broken volume, to round-off.
  double fines_volume() const;
  double broken_volume() const { return broken_; }
  double fines_in_cell(std::size_t cell) const { return vf_.empty() ? 0.0 : vf_[cell] * cell_volume_; }
  double fraction(std::size_t cell) const;  // v of the cell (Eq. 1)
  FinesStats stats() const;

  // Checkpoints (coupling/fines/fines_state.hpp): fines per cell, the fractions last pushed, the
  // work lists, pending events and totals. E per cell and the scratch are rebuilt by update().
  template <class Archive>
  void save_state(Archive& a, const std::string& prefix) const;
  template <class Archive>
  void restore_state(const Archive& a, const std::string& prefix);

 private:
  template <class Fluid>
  void push(Fluid& fluid, std::size_t cell, double v);
  template <class Fluid>
  void transport(Fluid& fluid);
  void deposit_pending(const std::function<bool(std::size_t)>& holds_fluid);

  const lbm::Geometry& geo_;
  lbm::Grid grid_;
  std::vector<lbm::Span> spans_;
  lbm::UnitConverter units_;
  FinesParams p_;
  double cell_volume_;                 // dx^3
  std::vector<double> vf_;             // fines volume per cell, in cell volumes
  std::vector<double> v_;              // fines fraction v per cell (Eq. 1) as last pushed
  std::vector<double> efrac_;          // solid fraction E of the last coverage, per cell
  std::vector<double> scale_;          // transport scratch (0 outside the work list)
  std::vector<std::size_t> holders_;   // transport: cells holding fines (vf != 0)
  std::vector<std::size_t> touched_;   // transport: this step's work list
  std::vector<std::uint8_t> mark_;     // transport: in the work list
  // transport, per cell: kBulk, all 18 neighbours interior fluid cells; kDirect, every neighbour
  // that is not a wall is the cell at its offset (no periodic image); kImage, some neighbour is one
  enum : std::uint8_t { kImage = 0, kDirect = 1, kBulk = 2 };
  std::vector<std::uint8_t> bulk_;
  // transport, per kDirect cell: bit i-1 set where link i ends in a wall (static; a wall link
  // carries no flux), so that a cell beside a wall needs no geometry lookups per link
  std::vector<std::uint32_t> wall_links_;
  std::vector<double> link_phi_;         // transport scratch: per chunk of the work list, each link's mass flux
  std::vector<std::ptrdiff_t> link_nb_;  // ... and, next to a periodic image, its neighbour (-1: none)
  std::size_t off_min_ = 0, off_max_ = 0;  // transport: -min and max of the 18 neighbour offsets
  std::vector<std::size_t> seeded_, seeded_now_;   // seed: cells of the last / current region
  std::vector<std::pair<std::size_t, std::uint32_t>> covered_prev_;  // spans of the last coverage (efrac_ reset)
  lbm::OrderedCollect<std::size_t> collect_;        // transport: ordered parallel filters (scratch)
  std::vector<std::size_t> stranded_;               // transport: cells that emptied, holding fines
  std::vector<std::size_t> strays_;                 // transport, dense list: holders without fluid
  int phase_ = 0;                                   // transport: fluid steps since the last transport
  std::vector<std::uint8_t> block_on_;
  std::size_t nbx_ = 0, nby_ = 0, nbz_ = 0;
  std::vector<std::pair<double, dem::Vec3>> pending_events_;
  double pending_ = 0;                 // seed: total broken volume, m^3, all re-spread each step
  double broken_ = 0;
  std::size_t stranded_moves_ = 0;     // free surface: fines handed on by cells that emptied
  std::size_t dense_transports_ = 0;   // transport steps on the dense work list
};

}  // namespace coupling::fines

#include "coupling/fines/fines_model_impl.hpp"
