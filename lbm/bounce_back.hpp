#pragma once
// Half-way bounce-back walls and the momentum-exchange force on them (DESIGN 5.3; Ladd 1994).
// A link joins a fluid cell x to a solid cell s = x - c_i. Before the pull kernel the solid's
// entry is filled with what x sent towards the wall, reflected:
//   f_i(s) = f_ibar(x) + 6 w_i rho_0 (c_i . u_wall)        (moving wall, rho_0 = 1),
// so the kernel pulls the bounced population without a branch. The fluid gains (f_out + f_in) c_i
// per link, so the wall receives   F_wall = - sum_links (f_ibar(x) + f_i(s)) c_i   per step
// (lattice units; f = s + w_i for the shifted storage). At an edge of the box a link may end in a
// ghost cell shared by two faces: its force component along each axis goes to that axis's face,
// so a bed and a side wall each get their own pressure (D3Q19 links there have no third component).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "lbm/d3q19.hpp"
#include "lbm/geometry.hpp"
#include "lbm/populations.hpp"

namespace lbm {

class BounceBack {
 public:
  BounceBack() = default;
  explicit BounceBack(const Geometry& geo);

  void set_wall_velocity(int wall, std::array<double, 3> u_lb) { wall_u_.at(wall) = u_lb; }
  int wall_count() const { return int(wall_u_.size()); }
  std::size_t link_count() const;

  // Fills the solid entries of `f` and records the force on each wall for this step.
  template <class T>
  void apply(Populations<T>& f);

  // Force on wall w during the last apply(), lattice units.
  const std::array<double, 3>& force(int w) const { return force_.at(w); }
  // The momentum wall w took over every apply() so far (lattice units x steps): a record's mean
  // force over its interval is the difference of two (free_surface_solver.hpp, track_wall_impulse).
  const std::array<double, 3>& impulse(int w) const { return impulse_.at(w); }
  const std::vector<std::array<double, 3>>& impulses() const { return impulse_; }  // checkpoints
  std::vector<std::array<double, 3>>& impulses() { return impulse_; }

 private:
  struct Links {
    std::vector<std::size_t> solid, fluid;
    std::vector<std::uint16_t> wall;                      // wall whose velocity applies
    std::vector<std::array<std::uint16_t, 3>> receiver;   // wall receiving each force component
  };
  std::array<Links, d3q19::Q> links_;
  std::vector<std::array<double, 3>> wall_u_;
  std::vector<std::array<double, 3>> force_, impulse_;
  std::vector<double> partial_;  // per thread, per wall, per component
};

}  // namespace lbm
