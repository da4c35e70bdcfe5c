#pragma once
// coupling/ side of the partially saturated cells (DESIGN 7.1, issue 6): particles -> per-cell
// solid moments (lbm::psm::SolidCoverage), and the kernel's per-cell outputs -> hydrodynamic force
// and torque per particle.
//
//   PsmCoupler c(fluid.geometry(), fluid.fluid_spans(), units, {.subcells = 5});
//   fluid.attach_coverage(&c.coverage());
//   each fluid step:  c.build(dem.particles());  fluid.step();  c.forces(dem.particles(), fluid);
//                     -> dem.particles().ext_force / ext_torque (SI), held over the DEM sub-steps.
//
// Frame: the SI position of lattice cell (x, y, z) (1-based interior indices) is its centre
//   origin + ((x - 1/2) dx, (y - 1/2) dx, (z - 1/2) dx)
// (the lattice's lower corner sits at `origin`). Periodic axes wrap cells; the lever arm of the
// torque uses the unwrapped position. Solid velocity of a cell u_s = v_p + omega_p x r, with r the
// cell centre minus the particle centre clipped to the sphere (|r| <= R: a boundary cell whose
// centre lies outside the particle moves at most as the particle's surface). The same r is the
// lever arm of the torque. Without the clip a sphere of about one cell (the coarse slope-impact
// lattice) is unstable: lever arms of ~1 cell on a moment of inertia 0.4 m R^2 with R ~ 0.3-0.5
// cell amplify the explicit rotational feedback ~10-30 fold (tests/psm/test_free_surface_psm.cpp,
// SubCellSpheresInWaterStayStable: lattice speed 106 after 10 steps without it).
//
// Force on particle s (kinematic formulation, DESIGN 5.6): in lattice units
//   F_s = sum_cells rho_f(cell) [B_s rho (u - u_s) - eps_s F] = sum_cells rho_f eps_s (m - q u_s)
// (q, m = (B/E) rho u - F from the PSM kernel; the -eps_s F term is the buoyancy, see lbm/psm/psm_kernel.hpp; rho_f = rho_f/rho_ref of the cell, 1 without per-cell density), then
// SI through lbm::UnitConverter::force_to_si; torque T_s = sum_cells (x - x_p) x F_s,cell.
// Several particles in a cell: fractions summed, and scaled by 1/E when E = sum eps_s > 1
// (Owen et al. 2011). Particles only cover fluid cells (wall cells are never partially saturated).
//
// Cost: one pass over the cells of each particle's bounding box (parallel over particles), one
// pass over the static spans of rows that hold a covered cell (untouched rows are copied as one
// span), and passes over the covered cells. No allocation after warm-up.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "coupling/psm/drag_closure.hpp"
#include "coupling/psm/voidage_field.hpp"
#include "dem/particles.hpp"
#include "lbm/geometry.hpp"
#include "lbm/parallel_thresholds.hpp"
#include "lbm/psm/solid_coverage.hpp"
#include "lbm/units.hpp"

namespace coupling::psm {

struct PsmParams {
  int subcells = 5;                        // sub-cells per axis in a boundary cell (n^3 samples)
  // Spheres of radius <= cic_radius cells (smaller than a cell: the coarse slope-impact lattice)
  // put their volume on the 8 nearest cell centres with trilinear weights instead of the sampled
  // overlap: exact volume, smooth in position, 8 contributions (the sampled overlap of a sphere of
  // d = 1 cell costs ~50 cells x n^3 samples). 0 switches it off.
  double cic_radius = 0.5;
  // Coverage snap h [cells]: the overlaps of a sampled sphere, or the cube of a sphere under the
  // drag closure (since session 24), are taken at its centre rounded to the nearest multiple of h on
  // each lattice axis (0: at its centre, the exact path). A sphere whose
  // snapped centre is that of the last build reuses its overlaps (cells, fractions, lever arms) and
  // only its solid velocities are formed anew; the coverage is a function of the particles' present
  // state alone (the same bits with or without the reuse, after a restart, on any thread count).
  // The error: a centre displaced by at most h/2 per axis (docs/psm.md, "coverage snap").
  double snap = 0.0;
  // With the snap: a build in which every sphere keeps the snapped centre, particle and radius of the
  // last build (a deposit at rest) keeps that build's cells, slots, fractions and caps, and forms
  // only the moments anew (solid velocities, the closure's weights): the bits of a full build, as a
  // function of the present particles alone. false: the full build every time (tests).
  bool keep_geometry = true;
  std::array<double, 3> origin{0, 0, 0};   // SI position of the lattice's lower corner
  lbm::ParallelThresholds parallel;         // sizes from which the passes are threaded
  // Drag of the spheres the lattice does not resolve (drag_closure.hpp); resolved: B = E for all.
  DragClosure drag{};
  double viscosity = 1e-3;                  // Pa s: the liquid's (the closure's mu_f, times the cell's factor)
  std::array<double, 3> gravity{0, 0, 0};   // lattice: the fluid's body acceleration (the closure's buoyancy)
};

// What the closure reads of the fluid at a particle (CoupledStepT fills one per particle).
struct ClosureSample {
  double u[3];       // lattice velocity of the liquid at the sphere's centre
  double rho_f;      // rho_f / rho_ref there
  double mu_factor;  // viscosity / the liquid's there (fines)
};

// One (cell, particle) overlap.
struct Contribution {
  std::size_t cell;      // linear cell index
  std::uint32_t particle;  // slot in dem::Particles at build time
  std::int32_t slot;     // covered slot of the cell
  double eps;            // fraction of the cell covered by this particle (after the cap)
  double r[3];           // cell centre - particle centre, SI (unwrapped)
  // (the solid velocity at the cell centre is not stored: PsmCouplerOf::solid_velocity forms it
  // from the particle's v and omega, 24 of 72 bytes a contribution less to write and read)
};

// One overlap of a sphere as the coverage snap keeps it between builds (PsmParams::snap).
struct CachedOverlap {
  std::size_t cell, row;  // row: z sy + y of the cell
  double eps, r[3];       // fraction (before the cap), lever arm (SI)
};

struct CoverageStats {
  std::size_t covered_cells = 0, contributions = 0, capped_cells = 0;
  std::size_t reused = 0;       // sampled spheres whose overlaps were reused (coverage snap)
  bool geometry_kept = false;   // the last build kept the geometry of the one before (keep_geometry)
  std::size_t kept_builds = 0;  // builds that kept it, since construction
  std::size_t mixed_cells = 0;  // cells shared by two or more contributions
  std::size_t closure_spheres = 0;  // spheres under the drag closure
  double closure_weight_mean = 0;   // their mean weight k (drag_closure.hpp)
  double closure_porosity_mean = 0; // and voidage
  double solid_volume = 0;  // sum of eps over cells, in cells (lattice volume)
};

// S: the slot type of the coverage (the fluid's population type, lbm/psm/solid_coverage.hpp).
template <class S>
class PsmCouplerOf {
 public:
  PsmCouplerOf(const lbm::Geometry& geometry, const std::vector<lbm::Span>& fluid_spans, const lbm::UnitConverter& units,
             const PsmParams& params = {});

  lbm::psm::SolidCoverageOf<S>& coverage() { return cov_; }
  const lbm::psm::SolidCoverageOf<S>& coverage() const { return cov_; }
  const std::vector<Contribution>& contributions() const { return contrib_; }
  const CoverageStats& stats() const { return stats_; }
  const PsmParams& params() const { return prm_; }

  // Particles -> solid moments and the two work lists, for the coming fluid step. With a drag
  // closure (PsmParams::drag), `closure` holds the fluid at each particle (p.size() samples), and
  // the cells whose liquid_flags & liquid_mask is set are the liquid (null: every fluid cell).
  void build(const dem::Particles& p, const std::vector<ClosureSample>* closure = nullptr,
             const std::uint8_t* liquid_flags = nullptr, std::uint8_t liquid_mask = 0);
  // Per particle of the last build: its weight k in the solid term (1: B = E; empty without closure).
  const std::vector<double>& closure_weights() const { return kp_; }
  const std::vector<double>& closure_voidage() const { return epsp_; }  // per particle (1: resolved)

  // Kernel outputs of the last fluid step -> force and torque per particle, SI. `rho_f(cell)` gives
  // rho_f/rho_ref (e.g. FluidSolver::fluid_density); both vectors are resized to p.size().
  template <class DensityFn>
  void forces(const dem::Particles& p, DensityFn&& rho_f, std::vector<dem::Vec3>& force,
              std::vector<dem::Vec3>& torque) const;
  // The same, uniform fluid density (rho_f = rho_ref).
  void forces(const dem::Particles& p, std::vector<dem::Vec3>& force, std::vector<dem::Vec3>& torque) const {
    forces(p, [](std::size_t) { return 1.0; }, force, torque);
  }

  // The solid velocity at a contribution's cell centre, lattice units: v + omega x r of its particle
  // (p: the particles of the last build, unchanged since).
  std::array<double, 3> solid_velocity(const dem::Particles& p, const Contribution& c) const {
    const dem::Vec3 us = p.v[c.particle] + dem::cross(p.omega[c.particle], dem::Vec3{c.r[0], c.r[1], c.r[2]});
    return {units_.velocity_to_lattice(us.x), units_.velocity_to_lattice(us.y), units_.velocity_to_lattice(us.z)};
  }

  // Lattice index of a position (SI), and SI centre of a cell (interior coordinates).
  std::array<double, 3> to_lattice(const dem::Vec3& x) const;
  dem::Vec3 cell_centre(int x, int y, int z) const;

 private:
  const lbm::Geometry& geo_;
  lbm::Grid grid_;
  std::array<bool, 3> periodic_;
  std::vector<lbm::Span> spans_;  // static fluid spans
  lbm::UnitConverter units_;
  PsmParams prm_;
  lbm::psm::SolidCoverageOf<S> cov_;
  std::vector<Contribution> contrib_;             // in particle order
  std::vector<std::vector<Contribution>> local_;  // per thread
  std::vector<std::size_t> pstart_;               // particle -> first contribution
  std::vector<std::int32_t> slot_of_cell_;        // -1: not covered
  std::vector<std::size_t> local_offset_;         // per thread: where its list starts in contrib_
  // per particle slot, with the snap: the overlaps of its last build (reused while the slot holds
  // the same particle, of the same radius, at the same snapped centre)
  struct OverlapCache {
    std::uint64_t id = ~std::uint64_t(0);
    double radius = -1.0, c[3] = {0, 0, 0};
    std::vector<CachedOverlap> cells;
  };
  std::vector<OverlapCache> cache_;
  bool geometry_valid_ = false;                   // the caches hold the last full build's geometry
  std::size_t kept_builds_ = 0;
  std::vector<double> own_;                       // per particle: the sum of its fractions before the cap
  bool keeps_geometry(const dem::Particles& p) const;  // every sphere at its cached snapped centre
  void form_moments(const dem::Particles& p, bool cap);  // step 5 of build: caps, E, B, EU, EUU, q = m = 0
  std::size_t reused_ = 0;                        // spheres that reused their overlaps (last build)
  std::vector<std::size_t> block_start_;          // per thread: its first particle (equal shares of work_)
  std::vector<double> work_;                      // per particle: its estimated overlap work
  struct alignas(64) SplitPart {                  // per thread: its block of spans, split (a cache line
                                                  // of its own: the threads push to their vectors at once)
    std::vector<lbm::Span> uncovered;
    std::vector<lbm::psm::CoveredSpan> covered;
    std::uint32_t slots = 0;
    std::array<std::size_t, 3> offsets{0, 0, 0};  // in cov_.uncovered, cov_.covered, slots
  };
  std::vector<SplitPart> split_;
  std::vector<std::vector<std::uint32_t>> slot_count_;  // per thread and slot: counting-sort cursors
  std::vector<std::uint8_t> row_touched_;
  std::vector<std::uint32_t> by_slot_start_, by_slot_;  // contributions grouped by slot
  CoverageStats stats_;
  std::vector<double> kp_;    // per particle: the closure's weight k (empty: B = E for all)
  std::vector<double> epsp_;  // per particle: the voidage around it (closure)
  void closure_weights_of(const dem::Particles& p, const std::vector<ClosureSample>& cs, const std::uint8_t* flags,
                          std::uint8_t mask);
  BlockSums solid_blocks_, liquid_blocks_;  // the closure's voidage (voidage_field.hpp)
  // a sphere of radius r [cells] under the closure, and the side of its kernel [cells]
  bool unresolved(double r) const { return prm_.drag.active() && 2.0 * r < prm_.drag.resolved_diameter; }
  double kernel_side(double r) const { return std::max(prm_.drag.kernel_width * 2.0 * r, 2.0); }
  // a sphere of radius r [cells] whose overlaps the snap rounds and caches: a closure cube or a
  // sampled overlap (not a sub-cell sphere, whose trilinear weights are smooth and cheap)
  bool snapped(double r) const { return prm_.snap > 0.0 && (unresolved(r) || r > prm_.cic_radius); }
};

template <class S>
template <class DensityFn>
void PsmCouplerOf<S>::forces(const dem::Particles& p, DensityFn&& rho_f, std::vector<dem::Vec3>& force,
                        std::vector<dem::Vec3>& torque) const {
  const std::size_t np = p.size();
  force.assign(np, dem::Vec3{});
  torque.assign(np, dem::Vec3{});
  if (pstart_.size() != np + 1) return;  // not built for this particle set
  const S* q = cov_.q.data();
  const S* m[3] = {cov_.m[0].data(), cov_.m[1].data(), cov_.m[2].data()};
  const double fscale = units_.force_to_si(1.0);
  const bool closure = !kp_.empty();
  const double* g = prm_.gravity.data();
#pragma omp parallel for schedule(dynamic, 4) if (contrib_.size() > prm_.parallel.coverage_contributions)
  for (std::size_t i = 0; i < np; ++i) {
    dem::Vec3 F{}, Tq{};
    // weight k of the exchange; the buoyancy -eps_s F (F = rho g: q g with B/E = 1) in full (drag_closure.hpp)
    const double kw = closure ? kp_[i] : 1.0, kb = 1.0 - kw;
    for (std::size_t k = pstart_[i]; k < pstart_[i + 1]; ++k) {
      const Contribution& c = contrib_[k];
      const std::size_t sl = std::size_t(c.slot);
      const double w = c.eps * rho_f(c.cell) * fscale;
      const double qs = double(q[sl]);
      const auto us = solid_velocity(p, c);
      const dem::Vec3 f{w * (kw * (double(m[0][sl]) - qs * us[0]) - kb * qs * g[0]),
                        w * (kw * (double(m[1][sl]) - qs * us[1]) - kb * qs * g[1]),
                        w * (kw * (double(m[2][sl]) - qs * us[2]) - kb * qs * g[2])};
      F += f;
      Tq += dem::cross(dem::Vec3{c.r[0], c.r[1], c.r[2]}, f);
    }
    force[i] = F;
    torque[i] = Tq;
  }
}

extern template class PsmCouplerOf<double>;
extern template class PsmCouplerOf<float>;
using PsmCoupler = PsmCouplerOf<double>;

}  // namespace coupling::psm
