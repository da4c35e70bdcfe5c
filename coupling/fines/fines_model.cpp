#include "coupling/fines/fines_model.hpp"

#include <algorithm>
#include <stdexcept>

#include "coupling/psm/overlap.hpp"

namespace coupling::fines {

FinesModel::FinesModel(const lbm::Geometry& geometry, const std::vector<lbm::Span>& fluid_spans,
                       const lbm::UnitConverter& units, const FinesParams& params)
    : geo_(geometry), grid_(geometry.grid()), spans_(fluid_spans), units_(units), p_(params) {
  cell_volume_ = units_.length_to_si(1.0) * units_.length_to_si(1.0) * units_.length_to_si(1.0);
  if (p_.mode == Mode::off) return;  // an effect that is off allocates nothing
  if (!(p_.rho_ff > 0.0) || !(p_.rho_s > 0.0)) throw std::invalid_argument("fines: densities must be positive");
  if (p_.seed_block < 1) throw std::invalid_argument("fines: seed_block must be >= 1");
  vf_.assign(grid_.cells(), 0.0);
  v_.assign(grid_.cells(), 0.0);
  efrac_.assign(grid_.cells(), 0.0);
  if (p_.mode == Mode::seed) {
    const int b = p_.seed_block;
    nbx_ = std::size_t((grid_.nx + b - 1) / b);
    nby_ = std::size_t((grid_.ny + b - 1) / b);
    nbz_ = std::size_t((grid_.nz + b - 1) / b);
    block_on_.assign(nbx_ * nby_ * nbz_, 0);
  } else {
    scale_.assign(grid_.cells(), 0.0);
    mark_.assign(grid_.cells(), 0);
    bulk_.assign(grid_.cells(), 0);
    wall_links_.assign(grid_.cells(), 0);
    std::ptrdiff_t off[lbm::d3q19::Q], lo = 0, hi = 0;
    for (int i = 0; i < lbm::d3q19::Q; ++i) {
      const auto& c = lbm::d3q19::c[i];
      off[i] = grid_.offset(c[0], c[1], c[2]);
      lo = std::min(lo, off[i]);
      hi = std::max(hi, off[i]);
    }
    off_min_ = std::size_t(-lo);
    off_max_ = std::size_t(hi);
    for (const auto& sp : spans_)
      for (std::uint32_t k = 0; k < sp.length; ++k) {
        const std::size_t cell = sp.start + k;
        bool all = geo_.wall(cell) == lbm::Geometry::kFluid, direct = true;
        std::uint32_t walls = 0;
        for (int i = 1; i < lbm::d3q19::Q; ++i) {
          const auto w = geo_.wall(std::size_t(std::ptrdiff_t(cell) + off[i]));
          all = all && w == lbm::Geometry::kFluid;
          direct = direct && w != lbm::Geometry::kPeriodic;
          if (w != lbm::Geometry::kFluid && w != lbm::Geometry::kPeriodic) walls |= 1u << (i - 1);
        }
        bulk_[cell] = all ? kBulk : (direct ? kDirect : kImage);
        wall_links_[cell] = walls;
      }
  }
}

void FinesModel::add_broken(double volume, const dem::Vec3& x) {
  if (!(volume > 0.0)) return;
  broken_ += volume;
  if (p_.mode == Mode::off) {  // not simulated: only counted (a scalar), never reaches the fluid
    pending_ += volume;
    return;
  }
  if (p_.mode == Mode::transport) {
    pending_events_.push_back({volume, x});
    pending_ += volume;
  }
}

// Transport: each broken particle's volume goes to the fluid cells its sphere overlaps, in
// proportion to the overlap (normalised, so exactly its volume is placed).
void FinesModel::deposit_pending(const std::function<bool(std::size_t)>& holds_fluid) {
  if (pending_events_.empty()) return;
  const int n[3] = {grid_.nx, grid_.ny, grid_.nz};
  const auto& per = geo_.periodic();
  std::vector<std::pair<double, dem::Vec3>> keep;
  for (const auto& [vol, x] : pending_events_) {
    const double r = units_.length_to_lattice(std::cbrt(3.0 * vol / (4.0 * 3.14159265358979323846)));
    const double cx[3] = {units_.length_to_lattice(x.x - p_.origin[0]) + 0.5,
                          units_.length_to_lattice(x.y - p_.origin[1]) + 0.5,
                          units_.length_to_lattice(x.z - p_.origin[2]) + 0.5};
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = int(std::floor(cx[a] - r - 1.5));
      hi[a] = int(std::ceil(cx[a] + r + 1.5));
      if (!per[a]) { lo[a] = std::max(lo[a], 1); hi[a] = std::min(hi[a], n[a]); }
    }
    // two passes: total weight, then placement
    double wsum = 0.0;
    for (int pass = 0; pass < 2; ++pass)
      for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y)
          for (int xx = lo[0]; xx <= hi[0]; ++xx) {
            // at least the cell holding the centre gets weight (a sphere smaller than a cell)
            const double w = std::max(psm::sphere_cell_fraction(xx - cx[0], y - cx[1], z - cx[2], std::max(r, 0.5), 5), 0.0);
            if (w <= 0.0) continue;
            int q[3] = {xx, y, z};
            for (int a = 0; a < 3; ++a)
              if (per[a]) q[a] = ((q[a] - 1) % n[a] + n[a]) % n[a] + 1;
            const std::size_t c = grid_.index(q[0], q[1], q[2]);
            if (geo_.wall(c) != lbm::Geometry::kFluid || !holds_fluid(c)) continue;
            if (pass == 0) wsum += w;
            else {
              if (vf_[c] == 0.0) holders_.push_back(c);  // a new holder for the transport work list
              vf_[c] += (vol / cell_volume_) * (w / wsum);
            }
          }
    if (!(wsum > 0.0)) { keep.push_back({vol, x}); continue; }  // no fluid cell here: stays pending
    pending_ -= vol;
  }
  pending_events_.swap(keep);
  if (pending_events_.empty()) pending_ = 0.0;  // exact: nothing is pending
}

double FinesModel::fines_volume() const {
  if (p_.mode == Mode::off) return pending_;
  double s = 0.0;
  for (const auto& sp : spans_)
    for (std::uint32_t k = 0; k < sp.length; ++k) s += vf_[sp.start + k];
  return s * cell_volume_ + pending_;
}

double FinesModel::fraction(std::size_t cell) const { return v_.empty() ? 0.0 : v_[cell]; }

FinesStats FinesModel::stats() const {
  FinesStats st;
  if (p_.mode == Mode::off) return st;
  st.dense_transports = dense_transports_;
  double sum = 0.0, vsum = 0.0;
  for (const auto& sp : spans_)
    for (std::uint32_t k = 0; k < sp.length; ++k) {
      const std::size_t c = sp.start + k;
      if (vf_[c] > 0.0) {
        sum += vf_[c];
        const double v = fraction(c);
        vsum += v;
        st.max_v = std::max(st.max_v, v);
        ++st.cells;
      }
    }
  st.in_cells = sum * cell_volume_;
  st.pending = pending_;
  st.mean_v = st.cells ? vsum / double(st.cells) : 0.0;
  return st;
}

}  // namespace coupling::fines
