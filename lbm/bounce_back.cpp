#include "lbm/bounce_back.hpp"

#include <omp.h>

namespace lbm {

BounceBack::BounceBack(const Geometry& geo) {
  using namespace d3q19;
  const Grid& g = geo.grid();
  wall_u_.assign(geo.wall_count(), {0.0, 0.0, 0.0});
  force_.assign(geo.wall_count(), {0.0, 0.0, 0.0});
  impulse_ = force_;
  for (int z = 1; z <= g.nz; ++z)
    for (int y = 1; y <= g.ny; ++y)
      for (int x = 1; x <= g.nx; ++x) {
        const std::size_t cell = g.index(x, y, z);
        if (geo.wall(cell) != Geometry::kFluid) continue;
        for (int i = 1; i < Q; ++i) {
          const int sx = x - c[i][0], sy = y - c[i][1], sz = z - c[i][2];
          const std::size_t s = g.index(sx, sy, sz);
          // A periodic ghost stands for its image: a wall there is a wall here.
          const std::uint16_t w = geo.wall(geo.periodic_image(sx, sy, sz));
          if (w >= Geometry::kPadding) continue;
          links_[i].solid.push_back(s);
          links_[i].fluid.push_back(cell);
          links_[i].wall.push_back(w);
          const int sp[3] = {sx, sy, sz}, n[3] = {g.nx, g.ny, g.nz};
          std::array<std::uint16_t, 3> rec{w, w, w};
          for (int d = 0; d < 3; ++d) {
            if (geo.periodic()[d]) continue;
            if (sp[d] == 0) rec[d] = geo.face_wall(Face(2 * d));
            if (sp[d] == n[d] + 1) rec[d] = geo.face_wall(Face(2 * d + 1));
          }
          links_[i].receiver.push_back(rec);
        }
      }
  partial_.assign(std::size_t(omp_get_max_threads()) * force_.size() * 3, 0.0);
}

std::size_t BounceBack::link_count() const {
  std::size_t n = 0;
  for (const auto& l : links_) n += l.solid.size();
  return n;
}

template <class T>
void BounceBack::apply(Populations<T>& f) {
  using namespace d3q19;
  const std::size_t nw = force_.size();
  const int threads = omp_get_max_threads();
  if (partial_.size() != std::size_t(threads) * nw * 3) partial_.assign(std::size_t(threads) * nw * 3, 0.0);
  std::fill(partial_.begin(), partial_.end(), 0.0);
#pragma omp parallel
  {
    double* acc = partial_.data() + std::size_t(omp_get_thread_num()) * nw * 3;
    for (int i = 1; i < Q; ++i) {
      const Links& L = links_[i];
      const int o = opp[i];
      T* fi = f[i];
      const T* fo = f[o];
      const std::size_t n = L.solid.size();
#pragma omp for schedule(static)
      for (std::size_t k = 0; k < n; ++k) {
        const std::uint16_t wl = L.wall[k];
        const auto& uw = wall_u_[wl];
        const double cu = c[i][0] * uw[0] + c[i][1] * uw[1] + c[i][2] * uw[2];
        const T out = fo[L.fluid[k]];
        const T in = out + T(6.0 * w[i] * cu);
        fi[L.solid[k]] = in;
        const double mom = double(out) + double(in) + 2.0 * w[i];
        const auto& rec = L.receiver[k];
        acc[3 * rec[0] + 0] -= mom * c[i][0];
        acc[3 * rec[1] + 1] -= mom * c[i][1];
        acc[3 * rec[2] + 2] -= mom * c[i][2];
      }
    }
  }
  // Fixed-order reduction: deterministic for a fixed thread count.
  for (std::size_t wl = 0; wl < nw; ++wl) {
    std::array<double, 3> s{0.0, 0.0, 0.0};
    for (int t = 0; t < threads; ++t)
      for (int d = 0; d < 3; ++d) s[d] += partial_[(std::size_t(t) * nw + wl) * 3 + d];
    force_[wl] = s;
    for (int d = 0; d < 3; ++d) impulse_[wl][std::size_t(d)] += s[std::size_t(d)];
  }
}

template void BounceBack::apply<float>(Populations<float>&);
template void BounceBack::apply<double>(Populations<double>&);

}  // namespace lbm
