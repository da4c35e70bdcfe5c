#pragma once
// Template members of coupling::fines::FinesModel (included by fines_model.hpp).
#include <algorithm>
#include <stdexcept>

#include "coupling/psm/overlap.hpp"
#include "lbm/d3q19.hpp"

namespace coupling::fines {

template <class Fluid>
void FinesModel::push(Fluid& fluid, std::size_t cell, double v) {
  // Eq. 2-3 for a cell holding fines; a cell without fines is the original fluid (M = 1 exactly,
  // although Eq. 3 at v = 0 reads 1.00273: docs/fines.md)
  fluid.set_fluid_density(cell, units_.density_to_lattice(mixture_density(v, p_.rho_s, p_.rho_ff)));
  fluid.set_viscosity_multiplier(cell, v > 0.0 ? viscosity_ratio(v) : 1.0);
}

template <class Fluid>
void FinesModel::update(const lbm::psm::SolidCoverage& cov, Fluid& fluid) {
  if (p_.mode == Mode::off) return;
  if (!fluid.has_rheology_fields())
    throw std::invalid_argument("fines: the fluid needs its per-cell density and viscosity fields (rheology.per_cell_fields)");
  // E of this step's coverage, per cell (the cells of the previous coverage are reset first)
  for (std::size_t c : covered_prev_) efrac_[c] = 0.0;
  covered_prev_.clear();
  for (const auto& sp : cov.covered)
    for (std::uint32_t k = 0; k < sp.length; ++k) {
      efrac_[sp.start + k] = cov.E[sp.slot + k];
      covered_prev_.push_back(sp.start + k);
    }
  if (p_.mode == Mode::transport) {
    deposit_pending();
    transport(fluid);
    return;
  }
  // seed (Fig. 1 of the paper, docs/fines.md): the region is every fluid cell of a coarse block
  // that holds a particle-covered cell; one fraction v for the region.
  const int b = p_.seed_block;
  auto block_of = [&](std::size_t cell) {
    const auto q = grid_.coords(cell);
    return (std::size_t((q[2] - 1) / b) * nby_ + std::size_t((q[1] - 1) / b)) * nbx_ + std::size_t((q[0] - 1) / b);
  };
  std::fill(block_on_.begin(), block_on_.end(), 0);
  for (const auto& sp : cov.covered)
    for (std::uint32_t k = 0; k < sp.length; ++k) block_on_[block_of(sp.start + k)] = 1;
  seeded_now_.clear();
  double vfluid = 0.0;
  for (std::size_t bz = 0; bz < nbz_; ++bz)
    for (std::size_t by = 0; by < nby_; ++by)
      for (std::size_t bx = 0; bx < nbx_; ++bx) {
        if (!block_on_[(bz * nby_ + by) * nbx_ + bx]) continue;
        for (int z = int(bz) * b + 1; z <= std::min(grid_.nz, int(bz) * b + b); ++z)
          for (int y = int(by) * b + 1; y <= std::min(grid_.ny, int(by) * b + b); ++y)
            for (int x = int(bx) * b + 1; x <= std::min(grid_.nx, int(bx) * b + b); ++x) {
              const std::size_t c = grid_.index(x, y, z);
              if (geo_.wall(c) != lbm::Geometry::kFluid) continue;
              seeded_now_.push_back(c);
              vfluid += 1.0 - efrac_[c];
            }
      }
  // cells that left the region go back to the original fluid
  for (std::size_t c : seeded_)
    if (!block_on_[block_of(c)]) { vf_[c] = 0.0; push(fluid, c, 0.0); }
  const double vt = broken_ / cell_volume_;  // all fines, in cell volumes
  if (seeded_now_.empty() || !(vt > 0.0) || !(vfluid > 0.0)) {
    pending_ = broken_;  // nowhere to go this step: held, re-spread as soon as a region exists
    for (std::size_t c : seeded_now_) { vf_[c] = 0.0; push(fluid, c, 0.0); }
  } else {
    pending_ = 0.0;
    const double v = vt / (vt + vfluid);  // Eq. 1 with the region's totals
    const double ratio = vt / vfluid;     // v / (1 - v): V_fines,k = ratio V_fluid,k sums to vt
    for (std::size_t c : seeded_now_) {
      vf_[c] = ratio * (1.0 - efrac_[c]);
      push(fluid, c, v);
    }
  }
  seeded_.swap(seeded_now_);
}

template <class Fluid>
void FinesModel::transport(Fluid& fluid) {
  using namespace lbm::d3q19;
  const lbm::Grid& g = grid_;
  std::ptrdiff_t off[Q];
  for (int i = 0; i < Q; ++i) off[i] = g.offset(c[i][0], c[i][1], c[i][2]);
  auto resolve = [&](std::size_t n) -> std::ptrdiff_t {
    const auto w = geo_.wall(n);
    if (w == lbm::Geometry::kFluid) return std::ptrdiff_t(n);
    if (w == lbm::Geometry::kPeriodic) {
      const auto xyz = g.coords(n);
      return std::ptrdiff_t(geo_.periodic_image(xyz[0], xyz[1], xyz[2]));
    }
    return -1;
  };
  auto active = [&](std::size_t cell) {
    if (vf_[cell] > 0.0) return true;
    for (int i = 1; i < Q; ++i) {
      const std::ptrdiff_t n = resolve(cell + off[i]);
      if (n >= 0 && vf_[std::size_t(n)] > 0.0) return true;
    }
    return false;
  };
  auto rho_of = [&](std::size_t cell) {
    double r = 0.0;
    for (int i = 0; i < Q; ++i) r += fluid.population(i, cell);
    return r;
  };
  const std::size_t ns = spans_.size();
  // pass 1: concentration per unit mass and the outflow limiter of each cell holding fines
#pragma omp parallel for schedule(dynamic, 16)
  for (std::size_t s = 0; s < ns; ++s)
    for (std::uint32_t k = 0; k < spans_[s].length; ++k) {
      const std::size_t cell = spans_[s].start + k;
      scale_[cell] = 0.0;
      if (!(vf_[cell] > 0.0)) continue;
      const double conc = vf_[cell] / rho_of(cell);
      double out = 0.0;
      for (int i = 1; i < Q; ++i) {
        const std::ptrdiff_t n = resolve(cell + off[i]);
        if (n < 0) continue;
        const double phi = fluid.population(i, cell) - fluid.population(opp[i], std::size_t(n));
        if (phi > 0.0) out += phi * conc;
      }
      const double lim = out > vf_[cell] ? vf_[cell] / out : 1.0;
      scale_[cell] = conc * lim;  // fines per unit mass leaving the cell
    }
  // pass 2: each link's flux, computed identically from both of its cells (exact antisymmetry)
#pragma omp parallel for schedule(dynamic, 16)
  for (std::size_t s = 0; s < ns; ++s)
    for (std::uint32_t k = 0; k < spans_[s].length; ++k) {
      const std::size_t cell = spans_[s].start + k;
      vnew_[cell] = vf_[cell];
      if (!active(cell)) continue;
      double d = 0.0;
      for (int i = 1; i < Q; ++i) {
        const std::ptrdiff_t n = resolve(cell + off[i]);
        if (n < 0) continue;
        const double phi = fluid.population(i, cell) - fluid.population(opp[i], std::size_t(n));
        if (phi > 0.0) d -= phi * scale_[cell];
        else if (phi < 0.0) d += (-phi) * scale_[std::size_t(n)];
      }
      vnew_[cell] = vf_[cell] + d;
    }
#pragma omp parallel for schedule(dynamic, 16)
  for (std::size_t s = 0; s < ns; ++s)
    for (std::uint32_t k = 0; k < spans_[s].length; ++k) {
      const std::size_t cell = spans_[s].start + k;
      const bool changed = vnew_[cell] != vf_[cell] || vf_[cell] > 0.0;
      vf_[cell] = std::max(0.0, vnew_[cell]);  // >= 0 by the limiter up to round-off
      if (changed) push(fluid, cell, fraction(cell));
    }
}

}  // namespace coupling::fines
