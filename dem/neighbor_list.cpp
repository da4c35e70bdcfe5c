#include "dem/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace dem {

namespace {

struct Grid {
  Vec3 lo;
  double inv_cell = 0.0;
  std::int64_t nx = 1, ny = 1, nz = 1;
  std::int64_t cell(Vec3 x) const {
    auto c = [&](double v, double l, std::int64_t nmax) {
      std::int64_t k = static_cast<std::int64_t>((v - l) * inv_cell);
      return std::clamp<std::int64_t>(k, 0, nmax - 1);
    };
    return c(x.x, lo.x, nx) + nx * (c(x.y, lo.y, ny) + ny * c(x.z, lo.z, nz));
  }
};

Grid make_grid(const Particles& p, double skin) {
  Grid g;
  const std::size_t n = p.size();
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  double rmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 x = p.x[i];
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
    rmax = std::max(rmax, p.radius[i]);
  }
  if (n == 0) lo = hi = {};
  // cell edge >= largest cutoff (2 r_max + skin): only the 27 surrounding cells can hold partners
  double cell = 2.0 * rmax + skin;
  if (!(cell > 0.0)) cell = 1.0;
  const double cap = std::max<double>(8.0 * static_cast<double>(n), 64.0);  // bound memory if particles fly apart
  for (;;) {
    g.nx = static_cast<std::int64_t>((hi.x - lo.x) / cell) + 1;
    g.ny = static_cast<std::int64_t>((hi.y - lo.y) / cell) + 1;
    g.nz = static_cast<std::int64_t>((hi.z - lo.z) / cell) + 1;
    if (static_cast<double>(g.nx) * g.ny * g.nz <= cap) break;
    cell *= 1.5;
  }
  g.lo = lo;
  g.inv_cell = 1.0 / cell;
  return g;
}

// Finds the history of pair (a, b), a < b, in an old CSR list; returns index or -1.
inline std::int64_t find_old(const ContactList& old, std::int64_t a, std::int64_t b) {
  if (old.offset.empty() || a + 1 >= static_cast<std::int64_t>(old.offset.size())) return -1;
  for (std::uint32_t e = old.offset[a]; e < old.offset[a + 1]; ++e)
    if (old.other[e] == b) return e;
  return -1;
}

}  // namespace

void NeighborLists::build(Particles& p, const std::vector<Wall>& walls, double skin, bool sort,
                          std::vector<std::int64_t>& old_of_new, int threads) {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  threads_ = std::max(1, threads);
  const Grid g = make_grid(p, skin);
  const std::int64_t ncell = g.nx * g.ny * g.nz;

  // linked cells by counting sort (particles in ascending slot order within a cell)
  cell_of_.resize(n);
  for (std::int64_t i = 0; i < n; ++i) cell_of_[i] = g.cell(p.x[i]);
  cell_start_.assign(ncell + 1, 0);
  for (std::int64_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::int64_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  {
    std::vector<std::int64_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::int64_t i = 0; i < n; ++i) cell_items_[fill[cell_of_[i]]++] = i;
  }
  old_of_new.resize(n);
  if (sort) {
    old_of_new.assign(cell_items_.begin(), cell_items_.end());
    p.permute(old_of_new);
    for (std::int64_t k = 0; k < n; ++k) cell_of_[k] = g.cell(p.x[k]);
    std::iota(cell_items_.begin(), cell_items_.end(), 0);
  } else {
    std::iota(old_of_new.begin(), old_of_new.end(), 0);
  }

  std::swap(pairs, old_pairs_);
  std::swap(wall_contacts, old_walls_);
  pairs.offset.assign(n + 1, 0);
  wall_contacts.offset.assign(n + 1, 0);
  const std::int64_t nwall = static_cast<std::int64_t>(walls.size());

  // visits candidate partners j > i of particle i within cutoff r_i + r_j + skin
  auto for_partners = [&](std::int64_t i, auto&& f) {
    const Vec3 xi = p.x[i];
    const double ri = p.radius[i];
    const std::int64_t c = cell_of_[i];
    const std::int64_t cx = c % g.nx, cy = (c / g.nx) % g.ny, cz = c / (g.nx * g.ny);
    for (std::int64_t dz = -1; dz <= 1; ++dz) {
      const std::int64_t z = cz + dz;
      if (z < 0 || z >= g.nz) continue;
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const std::int64_t y = cy + dy;
        if (y < 0 || y >= g.ny) continue;
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const std::int64_t xx = cx + dx;
          if (xx < 0 || xx >= g.nx) continue;
          const std::int64_t cc = xx + g.nx * (y + g.ny * z);
          for (std::int64_t k = cell_start_[cc]; k < cell_start_[cc + 1]; ++k) {
            const std::int64_t j = cell_items_[k];
            if (j <= i) continue;
            const double cut = ri + p.radius[j] + skin;
            if (norm2(xi - p.x[j]) < cut * cut) f(j);
          }
        }
      }
    }
  };
  auto for_walls = [&](std::int64_t i, auto&& f) {
    WallPoint wp;
    for (std::int64_t w = 0; w < nwall; ++w)
      if (wall_closest(walls[w], p.x[i], p.radius[i] + skin, wp) && wp.dist < p.radius[i] + skin) f(w);
  };

#pragma omp parallel for schedule(static) num_threads(threads_) if (threads_ > 1)
  for (std::int64_t i = 0; i < n; ++i) {
    std::uint32_t c = 0, cw = 0;
    for_partners(i, [&](std::int64_t) { ++c; });
    for_walls(i, [&](std::int64_t) { ++cw; });
    pairs.offset[i + 1] = c;
    wall_contacts.offset[i + 1] = cw;
  }
  for (std::int64_t i = 0; i < n; ++i) {
    pairs.offset[i + 1] += pairs.offset[i];
    wall_contacts.offset[i + 1] += wall_contacts.offset[i];
  }
  pairs.other.resize(pairs.offset[n]);
  pairs.shear.assign(pairs.offset[n], Vec3{});
  pairs.roll.assign(pairs.offset[n], Vec3{});
  wall_contacts.other.resize(wall_contacts.offset[n]);
  wall_contacts.shear.assign(wall_contacts.offset[n], Vec3{});
  wall_contacts.roll.assign(wall_contacts.offset[n], Vec3{});

#pragma omp parallel for schedule(static) num_threads(threads_) if (threads_ > 1)
  for (std::int64_t i = 0; i < n; ++i) {
    const std::uint32_t b = pairs.offset[i];
    std::uint32_t e = b;
    for_partners(i, [&](std::int64_t j) { pairs.other[e++] = static_cast<std::int32_t>(j); });
    std::sort(pairs.other.begin() + b, pairs.other.begin() + e);  // deterministic row order, ascending j
    const std::int64_t oi = old_of_new[i];
    for (std::uint32_t k = b; k < e; ++k) {
      const std::int64_t oj = old_of_new[pairs.other[k]];
      const std::int64_t h = find_old(old_pairs_, std::min(oi, oj), std::max(oi, oj));
      if (h >= 0) {
        pairs.shear[k] = old_pairs_.shear[h];
        pairs.roll[k] = old_pairs_.roll[h];
      }
    }
    std::uint32_t ew = wall_contacts.offset[i];
    for_walls(i, [&](std::int64_t w) {
      wall_contacts.other[ew] = static_cast<std::int32_t>(w);
      const std::int64_t h = find_old(old_walls_, oi, w);
      if (h >= 0) {
        wall_contacts.shear[ew] = old_walls_.shear[h];
        wall_contacts.roll[ew] = old_walls_.roll[h];
      }
      ++ew;
    });
  }
  x_at_build_ = p.x;
  ++builds;
}

static void compact_list(ContactList& l, const std::vector<std::int64_t>& new_of_old, bool remap_other) {
  const std::size_t n = l.rows();
  ContactList out;
  out.offset.reserve(n + 1);
  out.offset.push_back(0);
  out.other.reserve(l.entries());
  out.shear.reserve(l.entries());
  out.roll.reserve(l.entries());
  for (std::size_t i = 0; i < n; ++i) {
    if (new_of_old[i] < 0) continue;
    for (std::uint32_t e = l.offset[i]; e < l.offset[i + 1]; ++e) {
      std::int64_t o = l.other[e];
      if (remap_other) {
        o = new_of_old[o];
        if (o < 0) continue;
      }
      out.other.push_back(static_cast<std::int32_t>(o));
      out.shear.push_back(l.shear[e]);
      out.roll.push_back(l.roll[e]);
    }
    out.offset.push_back(static_cast<std::uint32_t>(out.other.size()));
  }
  l = std::move(out);
}

void NeighborLists::compact(const std::vector<std::int64_t>& new_of_old) {
  compact_list(pairs, new_of_old, true);
  compact_list(wall_contacts, new_of_old, false);
  std::size_t w = 0;
  for (std::size_t i = 0; i < x_at_build_.size(); ++i)
    if (new_of_old[i] >= 0) x_at_build_[w++] = x_at_build_[i];
  x_at_build_.resize(w);
}

double NeighborLists::max_displacement2(const Particles& p) const {
  const std::int64_t n = static_cast<std::int64_t>(p.size());
  if (static_cast<std::int64_t>(x_at_build_.size()) != n) return 1e300;
  double m = 0.0;
#pragma omp parallel for schedule(static) reduction(max : m) num_threads(threads_) if (threads_ > 1)
  for (std::int64_t i = 0; i < n; ++i) m = std::max(m, norm2(p.x[i] - x_at_build_[i]));
  return m;
}

}  // namespace dem
