#pragma once
// Template members of coupling::fines::FinesModel (included by fines_model.hpp).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "coupling/psm/overlap.hpp"
#include "lbm/d3q19.hpp"

namespace coupling::fines {

// Hooks a fluid may offer (the free surface does, lbm/free_surface/free_surface_solver.hpp); the
// plain core's defaults: every link carries its full mass flux (link_weight 1, full_links), a
// cell's mass is the sum of its populations, every cell holds fluid and all of its volume is fluid.
namespace hooks {
template <class Fluid>
double link_weight(const Fluid& f, std::size_t cell, std::size_t nb) {
  if constexpr (requires { f.link_weight(cell, nb); }) return f.link_weight(cell, nb);
  else return 1.0;
}
template <class Fluid>
bool full_links(const Fluid& f, std::size_t cell) {
  if constexpr (requires { f.full_links(cell); }) return f.full_links(cell);
  else return true;
}
template <class Fluid>
double cell_mass(const Fluid& f, std::size_t cell) {
  if constexpr (requires { f.cell_mass(cell); }) {
    return f.cell_mass(cell);
  } else {
    double r = 0.0;
    for (int i = 0; i < lbm::d3q19::Q; ++i) r += f.population(i, cell);
    return r;
  }
}
template <class Fluid>
bool holds_fluid(const Fluid& f, std::size_t cell) {
  if constexpr (requires { f.holds_fluid(cell); }) return f.holds_fluid(cell);
  else return true;
}
template <class Fluid>
double fluid_share(const Fluid& f, std::size_t cell) {
  if constexpr (requires { f.fluid_share(cell); }) return f.fluid_share(cell);
  else return 1.0;
}
}  // namespace hooks

namespace detail {
// The fines leaving each of a chunk's n cells over its outflowing links:
// out[k] = sum_i max(phi_i[k], 0) conc[k], links in order 1..18, each product rounded before it
// is added (no fused multiply-add, as one cell's own loop: the same bits), vectorised over the
// chunk. phi_i[k] is ph[(i - 1) kChunk + k].
template <std::size_t kChunk, int L>
[[gnu::optimize("fp-contract=off")]] void chunk_outflows_impl(const double* __restrict ph, const double* __restrict conc,
                                                                double* __restrict out, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) out[k] = 0.0;
  for (int i = 0; i < L; ++i) {
    const double* __restrict p = ph + std::size_t(i) * kChunk;
    for (std::size_t k = 0; k < n; ++k) out[k] = out[k] + std::max(p[k], 0.0) * conc[k];
  }
}
}  // namespace detail

template <class Fluid>
void FinesModel::push(Fluid& fluid, std::size_t cell, double v) {
  // Eq. 2-3 for a cell holding fines; a cell without fines is the original fluid (M = 1 exactly,
  // although Eq. 3 at v = 0 reads 1.00273: docs/fines.md)
  v_[cell] = v;
  fluid.set_fluid_density(cell, units_.density_to_lattice(mixture_density(v, p_.rho_s, p_.rho_ff)));
  const double M = v > 0.0 ? viscosity_ratio(v) : 1.0;
  fluid.set_viscosity_multiplier(cell, M);
  // the yield stress of the cell, when its law reads one per cell (FinesRheology)
  if constexpr (requires { fluid.has_yield_field(); })
    if (fluid.has_yield_field()) fluid.set_yield_stress(cell, units_.pressure_to_lattice(cell_yield_stress(p_, v, M)));
}

template <class S, class Fluid>
void FinesModel::update(const lbm::psm::SolidCoverageOf<S>& cov, Fluid& fluid) {
  if (p_.mode == Mode::off) return;
  if (!fluid.has_rheology_fields())
    throw std::invalid_argument("fines: the fluid needs its per-cell density and viscosity fields (rheology.per_cell_fields)");
  if (p_.mode == Mode::transport) {
    // transport_interval k: the transport (and what it reads: E, the deposits) every k-th step
    if (++phase_ < p_.transport_interval) return;
    phase_ = 0;
  }
  // E of this step's coverage, per cell (the cells of the previous coverage are reset first)
  {
    const bool par = cov.covered.size() > 64 && cov.E.size() > p_.parallel_cells;
    const std::size_t np = covered_prev_.size();
#pragma omp parallel for schedule(static) if (par)
    for (std::size_t s = 0; s < np; ++s)
      for (std::uint32_t k = 0; k < covered_prev_[s].second; ++k) efrac_[covered_prev_[s].first + k] = 0.0;
    covered_prev_.resize(cov.covered.size());
    const std::size_t nc = cov.covered.size();
#pragma omp parallel for schedule(static) if (par)
    for (std::size_t s = 0; s < nc; ++s) {
      const auto& sp = cov.covered[s];
      covered_prev_[s] = {sp.start, sp.length};
      for (std::uint32_t k = 0; k < sp.length; ++k) efrac_[sp.start + k] = double(cov.E[sp.slot + k]);
    }
  }
  if (p_.mode == Mode::transport) {
    deposit_pending([&fluid](std::size_t c) { return hooks::holds_fluid(fluid, c); });
    if constexpr (requires { fluid.populations(); }) transport(fluid);
    else throw std::invalid_argument("fines: transport needs a fluid with populations (the lattice Boltzmann solvers)");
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
  // net mass flux x -> x + c_i of the coming streaming step (weighted like the free surface's
  // mass exchange): phi_i = w (f_i(x) - f_ibar(x + c_i)), antisymmetric over the link, bit for bit
  // (a - b = -(b - a); the shifted populations f - w have the same difference, w_i = w_ibar)
  const auto& P = fluid.populations();
  // (times the transport interval k: the flux of k fluid steps; k = 1 multiplies by one, exactly)
  const double kf = double(p_.transport_interval);
  auto diff = [&P, kf](std::size_t cell, int i, std::size_t n) { return kf * (double(P[i][cell]) - double(P[opp[i]][n])); };
  auto flux = [&](std::size_t cell, int i, std::size_t n) {
    const double w = hooks::link_weight(fluid, cell, n);
    return w == 0.0 ? 0.0 : w * diff(cell, i, n);
  };
  // Work list: the cells holding fines (holders_) and their fluid neighbours, each once, in memory
  // order: marked first, then collected by a scan of the marks over the marked range (a byte per
  // cell, against 36 population reads per listed cell), so that both passes below walk the
  // population arrays forwards like the fluid kernel. Only these cells can change this step; the
  // rest of the domain costs nothing.
  // A bulk cell (bulk_: its 18 neighbours are interior fluid cells, static) skips the wall and
  // periodic lookups; with full links too (a liquid cell) also the link weights. A cell with no
  // periodic image among its neighbours (kDirect or kBulk) keeps no neighbour index for pass 2:
  // a link with a flux ends in the cell at its offset (a wall link carries none).
  // Where the fines fill (nearly) all the fluid, as late in a slope run, the work list is the
  // fluid's own active cells in memory order, with the holders that hold no fluid (cells that
  // emptied with fines) merged in: no marks, no scan. The cells it adds to the marked list hold no
  // fines and have none next to them, so their update is exactly zero: the same bits either way
  // (tests/psm/test_free_surface_psm.cpp, FinesDenseWorkListGivesTheMarkedListsBits).
  const bool par = holders_.size() > p_.parallel_cells;
  const std::uint8_t* bulk = bulk_.data();
  std::uint8_t* mark = mark_.data();
  const std::size_t nh = holders_.size();
  bool dense = false;
  if constexpr (requires { fluid.active_spans(); }) {
    dense = p_.dense_work_list && nh * 10 >= fluid.active_cells() * 9;
    if (dense) {
      strays_.clear();
      for (const std::size_t cell : holders_)
        if (!hooks::holds_fluid(fluid, cell)) strays_.push_back(cell);
      std::sort(strays_.begin(), strays_.end());
      touched_.clear();
      std::size_t q = 0;
      for (const auto& sp : fluid.active_spans()) {
        while (q < strays_.size() && strays_[q] < sp.start) touched_.push_back(strays_[q++]);
        for (std::uint32_t k = 0; k < sp.length; ++k) touched_.push_back(sp.start + k);
      }
      while (q < strays_.size()) touched_.push_back(strays_[q++]);
      ++dense_transports_;
    }
  }
  if (!dense) {
    std::size_t lo = mark_.size(), hi = 0;
    auto set_mark = [mark](std::size_t n) { std::atomic_ref<std::uint8_t>(mark[n]).store(1, std::memory_order_relaxed); };
#pragma omp parallel for schedule(static) reduction(min : lo) reduction(max : hi) if (par)
    for (std::size_t h = 0; h < nh; ++h) {
      const std::size_t cell = holders_[h];
      set_mark(cell);
      if (bulk[cell] == kBulk) {
        for (int i = 1; i < Q; ++i) set_mark(cell + off[i]);
        lo = std::min(lo, cell - off_min_);
        hi = std::max(hi, cell + off_max_);
        continue;
      }
      lo = std::min(lo, cell);
      hi = std::max(hi, cell);
      for (int i = 1; i < Q; ++i) {
        const std::ptrdiff_t n = resolve(cell + off[i]);
        if (n < 0) continue;
        set_mark(std::size_t(n));
        lo = std::min(lo, std::size_t(n));
        hi = std::max(hi, std::size_t(n));
      }
    }
    hi = std::min(hi, mark_.size() - 1);
    const std::size_t span = hi >= lo ? hi - lo + 1 : 0;
    collect_.run(span, [mark, lo](std::size_t k) { return mark[lo + k] != 0; }, [lo](std::size_t k) { return lo + k; },
                 touched_, span > 8 * p_.parallel_cells);
  }
  const std::size_t nt = touched_.size();
  constexpr int L = Q - 1;  // links per cell
  // The work list in chunks of kChunk cells; a chunk's fluxes are stored link by link
  // (lphi[(chunk L + i) kChunk + position]), so that over each run of consecutive cells a link's
  // flux is a difference of two contiguous population streams (vectorised), where a cell by cell
  // loop reads 36 streams at once. Pass 2 reads them back (session 29: recomputing them per chunk
  // instead, with the same prefetch, was 11-16% slower on 2 threads, 7% faster on one). A cell's
  // sums still take its links in order 1..18, the same arithmetic as the cell by cell loop; the
  // compiler's contraction into fused multiply-adds differs between the two loops, so a cell's
  // update agrees with the cell by cell loop's to round-off (session 27, on the slope case: within
  // 2.4 ulp of its terms' magnitude).
  constexpr std::size_t kChunk = 128;
  auto chunk_outflows = [](const double* ph, const double* conc, double* out, std::size_t n) {
    detail::chunk_outflows_impl<kChunk, L>(ph, conc, out, n);
  };
  const std::size_t nchunks = (nt + kChunk - 1) / kChunk;
  const std::size_t* __restrict list = touched_.data();
  // the runs of consecutive cells in a chunk: f(first list position, its cell, length)
  auto for_runs = [list, nt](std::size_t c, auto&& f) {
    const std::size_t k1 = std::min(nt, (c + 1) * kChunk);
    for (std::size_t a = c * kChunk; a < k1;) {
      std::size_t b = a + 1;
      while (b < k1 && list[b] == list[b - 1] + 1) ++b;
      f(a, list[a], b - a);
      a = b;
    }
  };
  // a liquid cell whose 18 neighbours are interior fluid cells: every link's flux is the plain
  // population difference to the cell at its offset
  auto plain = [&](std::size_t cell) { return bulk[cell] == kBulk && hooks::full_links(fluid, cell); };
  // Chunk c's link fluxes into ph (link i of position k at ph[(i - 1) kChunk + k]) and, for a cell
  // next to a periodic image, its neighbours into nbs (same layout), kept for pass 2.
  auto chunk_fluxes = [&](std::size_t c, double* __restrict ph, std::ptrdiff_t* __restrict nbs) {
    // the plain difference for every cell of a run (a cell that is not plain takes its own below)
    for_runs(c, [&](std::size_t a, std::size_t cell0, std::size_t n) {
      double* __restrict dst = ph + (a - c * kChunk);
      // A run is short (about 30 cells on the slope case), too short for the hardware
      // prefetchers to pick up its 36 streams: all of its lines are requested first
      for (int i = 1; i < Q; ++i) {
        const char* pa = reinterpret_cast<const char*>(&P[i][0] + cell0);
        const char* pb = reinterpret_cast<const char*>(&P[opp[i]][0] + (cell0 + off[i]));
        for (std::size_t o = 0; o < n * sizeof(P[0][0]) + 63; o += 64) {
          __builtin_prefetch(pa + o);
          __builtin_prefetch(pb + o);
        }
      }
      for (int i = 1; i < Q; ++i) {
        const auto* __restrict pi = &P[i][0] + cell0;
        const auto* __restrict po = &P[opp[i]][0] + (cell0 + off[i]);
        double* __restrict d = dst + std::size_t(i - 1) * kChunk;
        for (std::size_t j = 0; j < n; ++j) d[j] = kf * (double(pi[j]) - double(po[j]));
      }
    });
    const std::size_t k1 = std::min(nt, (c + 1) * kChunk);
    for (std::size_t k = c * kChunk; k < k1; ++k) {
      const std::size_t cell = list[k], kk = k - c * kChunk;
      if (bulk[cell] == kImage) {
        // a periodic image among the neighbours: each link resolved
        for (int i = 1; i < Q; ++i) {
          const std::ptrdiff_t n = resolve(cell + off[i]);
          nbs[std::size_t(i - 1) * kChunk + kk] = n;
          ph[std::size_t(i - 1) * kChunk + kk] = n < 0 ? 0.0 : flux(cell, i, std::size_t(n));
        }
      } else if (!plain(cell)) {
        // beside a wall, or an interface cell: every neighbour is the cell at its offset, so a
        // link's flux is the run's difference above times the link weight, and none over a wall
        // link (wall_links_, static): flux(), without the geometry lookups, to the same bits
        const std::uint32_t walls = wall_links_[cell];
        const bool full = hooks::full_links(fluid, cell);
        for (int i = 1; i < Q; ++i) {
          double& p = ph[std::size_t(i - 1) * kChunk + kk];
          if ((walls >> (i - 1)) & 1u) {
            p = 0.0;
          } else if (!full) {
            const double w = hooks::link_weight(fluid, cell, cell + off[i]);
            p = w == 0.0 ? 0.0 : w * p;
          }
        }
      }
    }
  };
  // pass 1: for a cell holding fines its concentration per unit mass times the outflow limiter
  if (link_phi_.size() < nchunks * L * kChunk) link_phi_.resize(nchunks * L * kChunk);
  if (link_nb_.size() < nchunks * L * kChunk) link_nb_.resize(nchunks * L * kChunk);
  double* __restrict lphi = link_phi_.data();
  std::ptrdiff_t* __restrict lnb = link_nb_.data();
#pragma omp parallel for schedule(static) if (nt > p_.parallel_cells)
  for (std::size_t c = 0; c < nchunks; ++c) {
    double* __restrict ph = lphi + c * L * kChunk;
    chunk_fluxes(c, ph, lnb + c * L * kChunk);
    const std::size_t k1 = std::min(nt, (c + 1) * kChunk);
    // the concentration per unit mass of a cell holding fines (0: none, or no fluid to carry them)
    double conc[kChunk];
    for (std::size_t k = c * kChunk; k < k1; ++k) {
      const std::size_t cell = list[k], kk = k - c * kChunk;
      conc[kk] = 0.0;
      if (!(vf_[cell] > 0.0)) continue;
      const double mass = hooks::cell_mass(fluid, cell);
      if (!(mass > 0.0)) continue;  // no fluid here (free surface): nothing flows out
      conc[kk] = vf_[cell] / mass;
    }
    // the outflows of the chunk's cells, all at once (an inflow adds a zero: the same sum as a
    // branch on the sign)
    double out[kChunk];
    chunk_outflows(ph, conc, out, k1 - c * kChunk);
    for (std::size_t k = c * kChunk; k < k1; ++k) {
      const std::size_t cell = list[k], kk = k - c * kChunk;
      scale_[cell] = 0.0;
      if (conc[kk] == 0.0) continue;
      if (std::isfinite(out[kk]) && std::isfinite(conc[kk])) {
        const double lim = out[kk] > vf_[cell] ? vf_[cell] / out[kk] : 1.0;
        scale_[cell] = conc[kk] * lim;  // fines per unit mass leaving the cell
      } else {
        // a nearly empty interface cell (mass ~1e-318 against its fines: conc overflows, and
        // conc * lim would be inf * 0): the limiter binds, all its fines leave over its outflow
        double sp = 0.0;
        for (int i = 0; i < L; ++i) sp += std::max(ph[std::size_t(i) * kChunk + kk], 0.0);
        scale_[cell] = sp > 0.0 ? vf_[cell] / sp : 0.0;
      }
    }
  }
  // pass 2: each link's flux, the same value seen from both of its cells (exact antisymmetry);
  // scale_ is 0 outside the touched cells (reset below), so untouched neighbours give nothing;
  // then the cell's new fines volume and fraction (Eq. 1-3). Upwind without a branch on the
  // link's sign: the outflow part takes the cell's own limited concentration, the inflow part its
  // neighbour's, and the other part adds a zero (the same sum as the branches: scale_ is finite).
  // Over a run the neighbour is the cell at the link's offset (a wall link has no flux and a wall
  // no scale); a cell next to a periodic image takes its resolved neighbours instead.
#pragma omp parallel for schedule(static) if (nt > p_.parallel_cells)
  for (std::size_t c = 0; c < nchunks; ++c) {
    const double* __restrict ph = lphi + c * L * kChunk;
    const std::ptrdiff_t* __restrict nbs = lnb + c * L * kChunk;
    double dv[kChunk];
    for_runs(c, [&](std::size_t a, std::size_t cell0, std::size_t n) {
      double* __restrict d = dv + (a - c * kChunk);
      const double* __restrict own = scale_.data() + cell0;
      for (std::size_t j = 0; j < n; ++j) d[j] = 0.0;
      for (int i = 1; i < Q; ++i) {
        const double* __restrict src = ph + std::size_t(i - 1) * kChunk + (a - c * kChunk);
        const double* __restrict nb = scale_.data() + (cell0 + off[i]);
        for (std::size_t j = 0; j < n; ++j) {
          const double phi = src[j];
          d[j] = d[j] - std::max(phi, 0.0) * own[j];
          d[j] = d[j] + std::max(-phi, 0.0) * nb[j];
        }
      }
    });
    const std::size_t k1 = std::min(nt, (c + 1) * kChunk);
    for (std::size_t k = c * kChunk; k < k1; ++k) {
      const std::size_t cell = list[k], kk = k - c * kChunk;
      double d = dv[kk];
      if (bulk[cell] == kImage) {
        const double own = scale_[cell];
        d = 0.0;
        for (int i = 0; i < L; ++i) {
          const double phi = ph[std::size_t(i) * kChunk + kk];
          const std::ptrdiff_t n = nbs[std::size_t(i) * kChunk + kk];
          d = d - std::max(phi, 0.0) * own;
          d = d + std::max(-phi, 0.0) * scale_[n < 0 ? cell : std::size_t(n)];
        }
      }
      // the new volume and its fraction pushed to the fluid in the same pass (a cell's update
      // reads no other cell's vf_)
      const double old = vf_[cell], now = old + d;
      vf_[cell] = now;  // >= 0 by the limiter up to round-off (not clipped: exact totals)
      if (now != old || old > 0.0) {
        const double f = std::max(0.0, now), fl = (1.0 - efrac_[cell]) * hooks::fluid_share(fluid, cell);
        push(fluid, cell, f > 0.0 ? f / (f + fl) : 0.0);
      }
    }
  }
  // Free surface: a cell that emptied this step hands its fines to its fluid neighbours (equally);
  // with none they wait there (still counted) until fluid comes back.
  if constexpr (requires { fluid.holds_fluid(std::size_t(0)); }) {
    // (a recipient holds fluid, so it is never a cell that emptied: collecting them first and
    // handing on in their order is the serial loop's result)
    const std::size_t* tl = touched_.data();
    collect_.run(nt, [&](std::size_t k) { return vf_[tl[k]] != 0.0 && !fluid.holds_fluid(tl[k]); },
                 [tl](std::size_t k) { return tl[k]; }, stranded_, nt > p_.parallel_cells);
    for (const std::size_t cell : stranded_) {
      std::ptrdiff_t nbs[Q];
      int m = 0;
      for (int i = 1; i < Q; ++i) {
        const std::ptrdiff_t n = resolve(cell + off[i]);
        if (n >= 0 && fluid.holds_fluid(std::size_t(n))) nbs[m++] = n;
      }
      if (m == 0) continue;
      const double share = vf_[cell] / m;
      for (int q = 0; q < m; ++q) {
        const std::size_t nb = std::size_t(nbs[q]);
        vf_[nb] += share;
        // a new holder beyond the work list (the dense list holds every fluid cell already)
        if (!dense && !mark_[nb]) { mark_[nb] = 1; touched_.push_back(nb); }
      }
      vf_[cell] = 0.0;
      push(fluid, cell, 0.0);
      ++stranded_moves_;
    }
  }
  // next step's holders (their order does not matter: the work list is collected by a scan);
  // marks and limiter reset on the way
  const std::size_t* tl = touched_.data();
  collect_.run(touched_.size(),
               [&](std::size_t k) {
                 const std::size_t cell = tl[k];
                 mark_[cell] = 0;
                 scale_[cell] = 0.0;
                 return vf_[cell] != 0.0;
               },
               [tl](std::size_t k) { return tl[k]; }, holders_, touched_.size() > p_.parallel_cells);
}

}  // namespace coupling::fines
