#include "coupling/psm/psm_coupler.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

#include "coupling/psm/trilinear.hpp"
#include "coupling/psm/overlap.hpp"
#include "lbm/simd.hpp"

namespace coupling::psm {

template <class S>
PsmCouplerOf<S>::PsmCouplerOf(const lbm::Geometry& geometry, const std::vector<lbm::Span>& fluid_spans,
                              const lbm::UnitConverter& units, const PsmParams& params)
    : geo_(geometry), grid_(geometry.grid()), periodic_(geometry.periodic()), spans_(fluid_spans), units_(units),
      prm_(params) {
  if (prm_.subcells < 1 || prm_.subcells > 16) throw std::invalid_argument("PsmCoupler: subcells must be in [1, 16]");
  if (!(prm_.snap >= 0.0 && prm_.snap <= 0.5)) throw std::invalid_argument("PsmCoupler: snap must be in [0, 0.5] cells");
  slot_of_cell_.assign(grid_.cells(), -1);
  row_touched_.assign(grid_.sy * grid_.sz, 0);
  local_.resize(omp_get_max_threads());
  split_.resize(local_.size());
  cov_.uncovered = spans_;
  cov_.parallel_slots = prm_.parallel.psm_slots;
  cov_.weighted = prm_.drag.active();
  if (prm_.drag.active() && !(prm_.drag.resolved_diameter > 0.0))
    throw std::invalid_argument("PsmCoupler: drag.resolved_diameter must be > 0 cells");
  if (prm_.drag.active() && !(prm_.viscosity > 0.0))
    throw std::invalid_argument("PsmCoupler: the drag closure needs the liquid's viscosity > 0");
}

template <class S>
std::array<double, 3> PsmCouplerOf<S>::to_lattice(const dem::Vec3& x) const {
  // cell (i) has its centre at origin + (i - 1/2) dx, so the lattice coordinate of x is
  // (x - origin)/dx + 1/2, and cell i spans [i - 1/2, i + 1/2).
  return {units_.length_to_lattice(x.x - prm_.origin[0]) + 0.5, units_.length_to_lattice(x.y - prm_.origin[1]) + 0.5,
          units_.length_to_lattice(x.z - prm_.origin[2]) + 0.5};
}

template <class S>
dem::Vec3 PsmCouplerOf<S>::cell_centre(int x, int y, int z) const {
  return {prm_.origin[0] + units_.length_to_si(x - 0.5), prm_.origin[1] + units_.length_to_si(y - 0.5),
          prm_.origin[2] + units_.length_to_si(z - 0.5)};
}

template <class S>
void PsmCouplerOf<S>::build(const dem::Particles& p, const std::vector<ClosureSample>* closure,
                            const std::uint8_t* liquid_flags, std::uint8_t liquid_mask) {
  const std::size_t np = p.size();
  if (prm_.drag.active() && (!closure || closure->size() != np))
    throw std::invalid_argument("PsmCoupler: the drag closure needs one fluid sample per particle");
  if (prm_.drag.active() && cov_.weighting != lbm::psm::Weighting::solid_fraction)
    throw std::invalid_argument("PsmCoupler: the drag closure needs the weighting B = E (solid_fraction)");
  // a deposit at rest: every sphere at its snapped centre of the last build, so are its cells,
  // slots, fractions and caps; only the moments change (the closure's weights, solid velocities)
  if (prm_.keep_geometry && geometry_valid_ && pstart_.size() == np + 1 && keeps_geometry(p)) {
    if (prm_.drag.active()) closure_weights_of(p, *closure, liquid_flags, liquid_mask);
    form_moments(p, false);
    stats_.reused = np;
    stats_.geometry_kept = true;
    stats_.kept_builds = ++kept_builds_;
    return;
  }
  geometry_valid_ = false;
  stats_.geometry_kept = false;
  const int n[3] = {grid_.nx, grid_.ny, grid_.nz};
  const int sub = prm_.subcells;
  const int nthreads = std::min(int(local_.size()), omp_get_max_threads());

  // 0. forget the last build's covered cells (exactly the cells of its covered spans) and touched
  //    rows (a byte per row of the grid)
  {
    const std::size_t nc = cov_.covered.size();
#pragma omp parallel for schedule(static) if (nc * 8 > prm_.parallel.coverage_slots)
    for (std::size_t s = 0; s < nc; ++s)
      std::fill_n(slot_of_cell_.data() + cov_.covered[s].start, cov_.covered[s].length, std::int32_t(-1));
  }
  std::fill(row_touched_.begin(), row_touched_.end(), std::uint8_t(0));

  for (std::size_t i = 0; i < np; ++i)
    for (int a = 0; a < 3; ++a)
      if (periodic_[a] && 2.0 * units_.length_to_lattice(p.radius[i]) + 2.0 >= n[a])
        throw std::invalid_argument("PsmCoupler: a particle is wider than the periodic box");
  // 1. overlaps per particle; each thread takes a contiguous block of particles, so the
  //    concatenated lists are in particle order (deterministic for any thread count); the cells
  //    they cover are marked (-2) on the way, and each thread copies its list to its place. The
  //    blocks are cut at equal shares of the work, estimated per particle as the cells of its
  //    bounding box (a Table 2 packing's two sizes cost 2-5x apart and lie in index order by kind:
  //    blocks of equal counts gave one thread 1.7x the other's work, bench_coupled, session 17)
  pstart_.resize(np + 1);
  pstart_[0] = 0;
  if (local_offset_.size() < local_.size() + 1) local_offset_.resize(local_.size() + 1);
  const bool par1 = np > prm_.parallel.coverage_spheres;
  const double h = prm_.snap;
  if (h > 0.0 && cache_.size() < np) cache_.resize(np);
  std::size_t reused = 0;
  work_.resize(np);
  block_start_.resize(std::size_t(nthreads) + 1);
  std::size_t unsnapped = 0;  // spheres outside the snap (sub-cell): a build that holds one keeps no geometry
#pragma omp parallel num_threads(nthreads) if (par1) reduction(+ : reused, unsnapped)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
#pragma omp single
    {
      double total = 0.0;
      for (std::size_t i = 0; i < np; ++i) {
        const double r = units_.length_to_lattice(p.radius[i]);
        const double side = unresolved(r) ? kernel_side(r) + 1.0 : 2.0 * r + 2.0;
        work_[i] = r <= prm_.cic_radius && !unresolved(r) ? 8.0 : side * side * side;
        total += work_[i];
      }
      std::fill(block_start_.begin(), block_start_.end(), np);
      block_start_[0] = 0;
      double run = 0.0;
      int b = 1;
      for (std::size_t i = 0; i < np && b < nt; ++i) {
        while (b < nt && run >= total * b / nt) block_start_[std::size_t(b++)] = i;
        run += work_[i];
      }
    }  // (implicit barrier)
    // the list grows in a local vector: grown in place, the per-thread vectors (whose headers share
    // cache lines) made both threads write one line on every push (no speed-up from 1 to 2 threads)
    std::vector<Contribution> L = std::move(local_[std::size_t(t)]);
    L.clear();
    const std::size_t i0 = block_start_[std::size_t(t)], i1 = t + 1 < nt ? block_start_[std::size_t(t) + 1] : np;
    for (std::size_t i = i0; i < i1; ++i) {
      pstart_[i + 1] = L.size();  // (the list's length before particle i; made counts below)
      auto cx = to_lattice(p.x[i]);
      const double r = units_.length_to_lattice(p.radius[i]);
      const bool kernel = unresolved(r);
      const bool snap = snapped(r);
      unsnapped += !snap;
      if (snap)
        for (int a = 0; a < 3; ++a) cx[a] = h * std::nearbyint(cx[a] / h);
      // the cells that a boundary sample can reach: a sub-cell centre p counts when |p - c| < r + h/2
      // (overlap.hpp) and lies within 1/2 - h/2 of its cell centre, so |i - c| < r + 1/2 per axis
      int lo[3], hi[3];
      for (int a = 0; a < 3; ++a) {
        lo[a] = int(std::floor(cx[a] - r - 0.5)) + 1;
        hi[a] = int(std::ceil(cx[a] + r + 0.5)) - 1;
        if (!periodic_[a]) { lo[a] = std::max(lo[a], 1); hi[a] = std::min(hi[a], n[a]); }
      }
      // one overlap: the contribution (its solid velocity is formed where it is read: solid_velocity)
      auto push = [&](std::size_t cell, std::size_t row, double eps, const dem::Vec3& rr) {
        Contribution c;
        c.cell = cell;
        c.particle = std::uint32_t(i);
        c.slot = -1;
        c.eps = eps;
        c.r[0] = rr.x; c.r[1] = rr.y; c.r[2] = rr.z;
        L.push_back(c);
        // the cell is covered and its row holds a covered cell (the same values may be stored by
        // several threads)
        std::atomic_ref<std::int32_t>(slot_of_cell_[cell]).store(-2, std::memory_order_relaxed);
        std::atomic_ref<std::uint8_t>(row_touched_[row]).store(1, std::memory_order_relaxed);
      };
      OverlapCache* oc = snap ? &cache_[i] : nullptr;
      if (oc && oc->id == p.id[i] && oc->radius == p.radius[i] && oc->c[0] == cx[0] && oc->c[1] == cx[1] && oc->c[2] == cx[2]) {
        for (const CachedOverlap& o : oc->cells) push(o.cell, o.row, o.eps, dem::Vec3{o.r[0], o.r[1], o.r[2]});
        ++reused;
        continue;
      }
      if (oc) {
        oc->id = p.id[i];
        oc->radius = p.radius[i];
        for (int a = 0; a < 3; ++a) oc->c[a] = cx[a];
        oc->cells.clear();
      }
      auto emit = [&](int x, int y, int z, double eps) {
        const double d[3] = {x - cx[0], y - cx[1], z - cx[2]};
        int q[3] = {x, y, z};
        for (int a = 0; a < 3; ++a)
          if (periodic_[a]) q[a] = ((q[a] - 1) % n[a] + n[a]) % n[a] + 1;
        const std::size_t cell = grid_.index(q[0], q[1], q[2]);
        if (geo_.wall(cell) != lbm::Geometry::kFluid) return false;
        if (eps <= 0.0) return true;
        // lever arm to the cell centre, clipped to the sphere (see psm_coupler.hpp)
        dem::Vec3 rr{units_.length_to_si(d[0]), units_.length_to_si(d[1]), units_.length_to_si(d[2])};
        const double rn = std::sqrt(dem::dot(rr, rr));
        if (rn > p.radius[i]) rr = rr * (p.radius[i] / rn);
        const std::size_t row = std::size_t(q[2]) * grid_.sy + std::size_t(q[1]);
        push(cell, row, eps, rr);
        if (oc) oc->cells.push_back({cell, row, eps, {rr.x, rr.y, rr.z}});
        return true;
      };
      if (kernel) {
        // a sphere under the drag closure: its volume spread evenly over the cube of side
        // L = max(kernel_width d, 2) cells about its centre (exact cube-cell overlaps, renormalised
        // over the fluid cells), so that a packed bed's solid weight is smooth on the lattice
        // (drag_closure.hpp: with the sphere's own overlap the liquid runs through the gaps)
        const double Lk = kernel_side(r), hl = 0.5 * Lk;
        const double vol = 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
        int klo[3], khi[3];
        for (int a = 0; a < 3; ++a) {
          klo[a] = int(std::floor(cx[a] - hl + 0.5));
          khi[a] = int(std::ceil(cx[a] + hl - 0.5));
        }
        auto ov = [&](int a, int c) {
          return std::max(0.0, std::min(c + 0.5, cx[a] + hl) - std::max(c - 0.5, cx[a] - hl));
        };
        auto fluid_at = [&](int x, int y, int z) {
          int q[3] = {x, y, z};
          for (int a = 0; a < 3; ++a) {
            if (periodic_[a]) q[a] = ((q[a] - 1) % n[a] + n[a]) % n[a] + 1;
            else if (q[a] < 1 || q[a] > n[a]) return false;
          }
          return geo_.wall(grid_.index(q[0], q[1], q[2])) == lbm::Geometry::kFluid;
        };
        double wsum = 0.0;
        for (int z = klo[2]; z <= khi[2]; ++z)
          for (int y = klo[1]; y <= khi[1]; ++y)
            for (int x = klo[0]; x <= khi[0]; ++x)
              if (fluid_at(x, y, z)) wsum += ov(0, x) * ov(1, y) * ov(2, z);
        if (wsum > 0.0)
          for (int z = klo[2]; z <= khi[2]; ++z)
            for (int y = klo[1]; y <= khi[1]; ++y)
              for (int x = klo[0]; x <= khi[0]; ++x) {
                const double wk = ov(0, x) * ov(1, y) * ov(2, z);
                if (wk > 0.0 && fluid_at(x, y, z)) emit(x, y, z, vol * wk / wsum);
              }
        continue;
      }
      if (r <= prm_.cic_radius) {
        // sphere within a cell: its volume on the 8 nearest cell centres, trilinear weights,
        // renormalised over the fluid cells among them (exact volume, smooth in position)
        const int b[3] = {int(std::floor(cx[0])), int(std::floor(cx[1])), int(std::floor(cx[2]))};
        const double f[3] = {cx[0] - b[0], cx[1] - b[1], cx[2] - b[2]};
        const double vol = 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
        double wt[8], wsum = 0.0;
        for (int k = 0; k < 8; ++k) {
          wt[k] = trilinear_weight(k, f);
          int q[3] = {b[0] + (k & 1), b[1] + ((k >> 1) & 1), b[2] + ((k >> 2) & 1)};
          for (int a = 0; a < 3; ++a)
            if (periodic_[a]) q[a] = ((q[a] - 1) % n[a] + n[a]) % n[a] + 1;
          if (geo_.wall(grid_.index(q[0], q[1], q[2])) != lbm::Geometry::kFluid) wt[k] = 0.0;
          wsum += wt[k];
        }
        if (wsum > 0.0)
          for (int k = 0; k < 8; ++k)
            if (wt[k] > 0.0) emit(b[0] + (k & 1), b[1] + ((k >> 1) & 1), b[2] + ((k >> 2) & 1), vol * wt[k] / wsum);
        continue;
      }
      for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y)
          for (int x = lo[0]; x <= hi[0]; ++x) {
            const double eps = sphere_cell_fraction(x - cx[0], y - cx[1], z - cx[2], r, sub);
            if (eps > 0.0) emit(x, y, z, eps);
          }
    }
    // counts per particle of this block, then this thread's list at its offset in contrib_
    for (std::size_t i = i0; i < i1; ++i) pstart_[i + 1] = (i + 1 < i1 ? pstart_[i + 2] : L.size()) - pstart_[i + 1];
    local_[std::size_t(t)] = std::move(L);
#pragma omp barrier
#pragma omp single
    {
      local_offset_[0] = 0;
      for (int s = 0; s < nt; ++s) local_offset_[std::size_t(s) + 1] = local_offset_[std::size_t(s)] + local_[std::size_t(s)].size();
      contrib_.resize(local_offset_[std::size_t(nt)]);  // (no clear: a vector that keeps its size initialises nothing)
    }
    const auto& mine = local_[std::size_t(t)];
    std::copy(mine.begin(), mine.end(), contrib_.begin() + std::ptrdiff_t(local_offset_[std::size_t(t)]));
  }
  for (std::size_t i = 0; i < np; ++i) pstart_[i + 1] += pstart_[i];

  // 3. split the static spans: untouched rows are copied whole; touched rows are cut into runs,
  //    the covered runs numbered in span order (slots). Each thread splits a contiguous block of
  //    spans with slots from 0, then shifts them by the slots of the blocks before it.
  const std::size_t nsp = spans_.size();
  std::uint32_t slots = 0;
#pragma omp parallel num_threads(nthreads) if (np > prm_.parallel.coverage_spheres && nsp > 64)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    auto& S_ = split_[std::size_t(t)];
    S_.uncovered.clear();
    S_.covered.clear();
    std::uint32_t mine = 0;
    for (std::size_t q = nsp * std::size_t(t) / std::size_t(nt); q < nsp * std::size_t(t + 1) / std::size_t(nt); ++q) {
      const auto& sp = spans_[q];
      if (!row_touched_[sp.start / grid_.sx]) {  // row z sy + y of a cell: its index / sx
        S_.uncovered.push_back(sp);
        continue;
      }
      std::uint32_t k = 0;
      while (k < sp.length) {
        const bool cov = slot_of_cell_[sp.start + k] != -1;
        std::uint32_t e = k + 1;
        while (e < sp.length && (slot_of_cell_[sp.start + e] != -1) == cov) ++e;
        if (cov) {
          S_.covered.push_back({sp.start + k, e - k, mine});
          mine += e - k;
        } else {
          S_.uncovered.push_back({sp.start + k, e - k});
        }
        k = e;
      }
    }
    S_.slots = mine;
#pragma omp barrier
#pragma omp single
    {
      std::size_t nu = 0, nc = 0;
      std::uint32_t sl = 0;
      for (int r = 0; r < nt; ++r) {
        auto& X = split_[std::size_t(r)];
        X.offsets = {nu, nc, sl};
        nu += X.uncovered.size();
        nc += X.covered.size();
        sl += X.slots;
      }
      cov_.uncovered.resize(nu);
      cov_.covered.resize(nc);
      slots = sl;
    }
    const auto [ou, oc, os] = S_.offsets;
    std::copy(S_.uncovered.begin(), S_.uncovered.end(), cov_.uncovered.begin() + std::ptrdiff_t(ou));
    for (std::size_t r = 0; r < S_.covered.size(); ++r) {
      auto cs = S_.covered[r];
      cs.slot += std::uint32_t(os);
      for (std::uint32_t j = 0; j < cs.length; ++j) slot_of_cell_[cs.start + j] = std::int32_t(cs.slot + j);
      cov_.covered[oc + r] = cs;
    }
  }
  cov_.resize(slots);

  // 4. group contributions by slot (a stable counting sort: each thread counts and places a
  //    contiguous block of contributions, after the blocks before it in every slot), sum the
  //    moments, cap at 1 (Owen et al. 2011)
  const std::size_t ncon = contrib_.size();
  const bool par4 = ncon > prm_.parallel.coverage_contributions;
  const int nt4 = par4 ? nthreads : 1;
  if (slot_count_.size() < std::size_t(nt4)) slot_count_.resize(std::size_t(nt4));
  by_slot_start_.assign(std::size_t(slots) + 1, 0);
  by_slot_.resize(ncon);
#pragma omp parallel num_threads(nt4) if (par4)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    auto& cnt = slot_count_[std::size_t(t)];
    cnt.assign(slots, 0);
    const std::size_t k0 = ncon * std::size_t(t) / std::size_t(nt), k1 = ncon * std::size_t(t + 1) / std::size_t(nt);
    for (std::size_t k = k0; k < k1; ++k) {
      auto& c = contrib_[k];
      c.slot = slot_of_cell_[c.cell];
      ++cnt[std::size_t(c.slot)];
    }
#pragma omp barrier
#pragma omp for schedule(static)
    for (std::size_t s = 0; s < slots; ++s) {  // per slot: the total, and each thread's start within it
      std::uint32_t run = 0;
      for (int r = 0; r < nt; ++r) {
        const std::uint32_t c = slot_count_[std::size_t(r)][s];
        slot_count_[std::size_t(r)][s] = run;
        run += c;
      }
      by_slot_start_[s + 1] = run;
    }
#pragma omp single
    for (std::size_t s = 0; s < slots; ++s) by_slot_start_[s + 1] += by_slot_start_[s];
    for (std::size_t k = k0; k < k1; ++k) {
      const std::size_t s = std::size_t(contrib_[k].slot);
      by_slot_[by_slot_start_[s] + cnt[s]++] = std::uint32_t(k);
    }
  }
  // cells shared by two or more contributions (flag 1: the kernel reads EUU); double: EUU is written
  // within W - 1 slots of a flag (the kernel forms it elsewhere: lbm/psm/psm_kernel.hpp,
  // second_moments), float: everywhere
  std::size_t mixed = 0;
#pragma omp parallel for schedule(static) reduction(+ : mixed) if (slots > prm_.parallel.coverage_slots)
  for (std::size_t s = 0; s < slots; ++s) {
    cov_.mixed[s] = std::uint8_t(by_slot_start_[s + 1] - by_slot_start_[s] > 1);
    mixed += cov_.mixed[s];
  }
  cov_.read_everywhere_if_dense();
  // the closure's weight per particle, from the fluid at it and the voidage around it (its own
  // fractions before the cap)
  if (prm_.drag.active()) {
    own_.resize(np);
    for (std::size_t i = 0; i < np; ++i) {
      double own = 0.0;
      for (std::size_t k = pstart_[i]; k < pstart_[i + 1]; ++k) own += contrib_[k].eps;
      own_[i] = own;
    }
    closure_weights_of(p, *closure, liquid_flags, liquid_mask);
  } else {
    kp_.clear();
  }
  form_moments(p, true);
  stats_.covered_cells = slots;
  stats_.reused = reused;
  stats_.contributions = contrib_.size();
  stats_.mixed_cells = mixed;
  // the caches now hold every contribution (each sphere snapped): the next build may keep them
  geometry_valid_ = h > 0.0 && unsnapped == 0;
}

// Every sphere of p under the snap (a kernel cube or a sampled overlap: not sub-cell), at the
// snapped centre, particle and radius its cache holds.
template <class S>
bool PsmCouplerOf<S>::keeps_geometry(const dem::Particles& p) const {
  const std::size_t np = p.size();
  if (cache_.size() < np) return false;
  const double h = prm_.snap;
  int moved = 0;
#pragma omp parallel for schedule(static) reduction(+ : moved) if (np > prm_.parallel.coverage_spheres)
  for (std::size_t i = 0; i < np; ++i) {
    const double r = units_.length_to_lattice(p.radius[i]);
    const OverlapCache& oc = cache_[i];
    if (!snapped(r) || oc.id != p.id[i] || oc.radius != p.radius[i]) {
      ++moved;
      continue;
    }
    const auto cx = to_lattice(p.x[i]);
    for (int a = 0; a < 3; ++a)
      if (h * std::nearbyint(cx[a] / h) != oc.c[a]) { ++moved; break; }
  }
  return moved == 0;
}

// Step 5 of build: group sums per slot of the contributions' fractions (capped at 1 first when
// `cap`: Owen et al. 2011; a kept geometry holds the capped ones), E, B, EU, EUU, and q = m = 0.
template <class S>
void PsmCouplerOf<S>::form_moments(const dem::Particles& p, bool cap) {
  const std::size_t slots = cov_.slots;
  constexpr std::size_t W = std::size_t(lbm::simd::Vec<S>::width);
  const double* kp = kp_.empty() ? nullptr : kp_.data();
  std::size_t capped = 0;
  double vol = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : capped, vol) if (slots > prm_.parallel.coverage_slots)
  for (std::size_t s = 0; s < slots; ++s) {
    if (cap) {
      double E = 0.0;
      for (std::uint32_t k = by_slot_start_[s]; k < by_slot_start_[s + 1]; ++k) E += contrib_[by_slot_[k]].eps;
      if (E > 1.0) {
        const double f = 1.0 / E;
        for (std::uint32_t k = by_slot_start_[s]; k < by_slot_start_[s + 1]; ++k) contrib_[by_slot_[k]].eps *= f;
        ++capped;
      }
    }
    double e = 0, b = 0, eu[3] = {0, 0, 0}, euu[6] = {0, 0, 0, 0, 0, 0};
    for (std::uint32_t k = by_slot_start_[s]; k < by_slot_start_[s + 1]; ++k) {
      const Contribution& c = contrib_[by_slot_[k]];
      e += c.eps;
      const double we = kp ? kp[c.particle] * c.eps : c.eps;  // B_s = k eps_s (1: B = E)
      b += we;
      const auto us = solid_velocity(p, c);
      for (int a = 0; a < 3; ++a) eu[a] += we * us[a];
      euu[0] += we * us[0] * us[0];
      euu[1] += we * us[1] * us[1];
      euu[2] += we * us[2] * us[2];
      euu[3] += we * us[0] * us[1];
      euu[4] += we * us[0] * us[2];
      euu[5] += we * us[1] * us[2];
    }
    cov_.E[s] = S(std::min(e, 1.0));
    if (cov_.weighted) cov_.B[s] = S(std::min(b, 1.0));
    for (int a = 0; a < 3; ++a) cov_.EU[a][s] = S(eu[a]);
    bool near_mixed = !lbm::psm::forms_single_second_moments<S>;
    for (std::size_t t = s >= W - 1 ? s - (W - 1) : 0; !near_mixed && t < std::min(s + W, std::size_t(slots)); ++t)
      near_mixed = cov_.mixed[t] != 0;
    if (near_mixed)
      for (int a = 0; a < 6; ++a) cov_.EUU[a][s] = S(euu[a]);
    cov_.q[s] = S(0);
    for (int a = 0; a < 3; ++a) cov_.m[a][s] = S(0);
    vol += std::min(e, 1.0);
  }
  if (cap) stats_.capped_cells = capped;  // (a kept geometry keeps its caps)
  stats_.solid_volume = vol;
}

// The closure's weight k per particle (drag_closure.hpp). The voidage around a sphere: that of the
// others in the box of blocks (voidage_field.hpp) about its centre, about voidage_width diameters
// wide, eps = 1 - (V_solid - V_own) / (V_liquid - V_own), V_solid the volume of the spheres whose
// centres the box holds (the box is clipped, not wrapped, at periodic faces).
template <class S>
void PsmCouplerOf<S>::closure_weights_of(const dem::Particles& p, const std::vector<ClosureSample>& cs,
                                         const std::uint8_t* flags, std::uint8_t mask) {
  const std::size_t np = p.size();
  kp_.assign(np, 1.0);
  epsp_.assign(np, 1.0);
  const DragClosure& dc = prm_.drag;
  const double dx = units_.dx(), dt = units_.dt(), vs = dx / dt, rho_ref = units_.rho_ref();
  std::size_t count = 0;
  double ksum = 0.0, esum = 0.0;
  // solid and liquid volume per block of cells, and their summed-area tables
  if (solid_blocks_.empty()) {
    solid_blocks_.resize(grid_);
    liquid_blocks_.resize(grid_);
  }
  const bool par = np > prm_.parallel.coverage_spheres;
  constexpr int B = BlockSums::kBlock;
  // each closure sphere's box of blocks: [b - hb, b + hb] about its centre's block b; the sums and
  // tables are needed up to the highest block of any box (voidage_field.hpp, set_limit)
  auto box_of = [&](std::size_t i, int lo[3], int hi[3]) {
    const auto cx = to_lattice(p.x[i]);
    const int hb = int(std::ceil(dc.voidage_width * units_.length_to_lattice(p.radius[i]) / B));
    for (int a = 0; a < 3; ++a) {
      const int b = (int(std::floor(cx[a] + 0.5)) - 1) / B;
      lo[a] = b - hb;
      hi[a] = b + hb;
    }
  };
  {
    int top[3] = {0, 0, 0};
    for (std::size_t i = 0; i < np; ++i) {
      if (!unresolved(units_.length_to_lattice(p.radius[i]))) continue;
      int lo[3], hi[3];
      box_of(i, lo, hi);
      for (int a = 0; a < 3; ++a) top[a] = std::max(top[a], hi[a]);
    }
    solid_blocks_.set_limit(top);
    liquid_blocks_.set_limit(top);
  }
  solid_blocks_.clear(par);
  liquid_blocks_.clear(par);
  // solid: each sphere's volume on the 8 blocks nearest its centre (trilinear weights over the
  // blocks inside the grid); the box about a sphere then holds the volume of the spheres whose
  // centres it holds, smoothed over a block at its faces
  for (std::size_t i = 0; i < np; ++i) {
    const auto cx = to_lattice(p.x[i]);
    double f[3];
    int b[3];
    for (int a = 0; a < 3; ++a) {
      const double u = (cx[a] - 0.5) / BlockSums::kBlock - 0.5;  // block coordinate about block centres
      b[a] = int(std::floor(u));
      f[a] = u - b[a];
    }
    const double vol = 4.0 / 3.0 * 3.14159265358979323846 * std::pow(units_.length_to_lattice(p.radius[i]), 3);
    solid_blocks_.deposit(b, f, vol);
  }
  liquid_blocks_.add_flags(spans_, grid_, flags, mask, par);
  solid_blocks_.integrate(par);
  liquid_blocks_.integrate(par);
#pragma omp parallel for schedule(dynamic, 16) reduction(+ : count, ksum, esum) if (np > prm_.parallel.coverage_spheres)
  for (std::size_t i = 0; i < np; ++i) {
    const double r = units_.length_to_lattice(p.radius[i]);
    if (!unresolved(r)) continue;
    // voidage
    int lo[3], hi[3];
    box_of(i, lo, hi);
    const double solid = solid_blocks_.box(lo, hi), fluid = liquid_blocks_.box(lo, hi);
    const double own = own_[i];
    double eps = fluid - own > 0.5 ? 1.0 - (solid - own) / (fluid - own) : 1.0;
    eps = std::clamp(eps, dc.min_porosity, 1.0);
    // slip and the weight
    const ClosureSample& c = cs[i];
    const double sx = c.u[0] * vs - p.v[i].x, sy = c.u[1] * vs - p.v[i].y, sz = c.u[2] * vs - p.v[i].z;
    const double slip = std::sqrt(sx * sx + sy * sy + sz * sz);
    const double rho = rho_ref * c.rho_f, mu = prm_.viscosity * c.mu_factor;
    const double d = 2.0 * p.radius[i];
    const double beta = di_felice_beta(d, slip, eps, rho, mu);
    const double V = 3.14159265358979323846 / 6.0 * d * d * d;
    kp_[i] = closure_weight(beta, eps, dt, rho, V);
    epsp_[i] = eps;
    ++count;
    ksum += kp_[i];
    esum += eps;
  }
  stats_.closure_spheres = count;
  stats_.closure_weight_mean = count ? ksum / double(count) : 0.0;
  stats_.closure_porosity_mean = count ? esum / double(count) : 0.0;
}

template class PsmCouplerOf<double>;
template class PsmCouplerOf<float>;

}  // namespace coupling::psm
