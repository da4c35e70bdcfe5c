// Study 2: plane Poiseuille flow of a Bingham fluid between half-way bounce-back walls, driven by a
// body force g (lattice units, rho = 1), at H cells across, against the analytic profile
// (Bird, Armstrong & Hassager 1987, ch. 4): with y from the centre, h = H/2, y0 = tau_0/(rho g),
//   u(y) = rho g/(2 mu_p) (h^2 - y^2) - tau_0/mu_p (h - |y|) for |y| > y0,  u(|y| <= y0) = u(y0).
// Bi-viscous cap at 100 mu_p (the value tests/rheology/test_poiseuille.cpp justifies); TRT, 3/16.
// The plug moves at u_p = 0.02 at every H (same Mach number), so g falls as 1/H^2 (diffusive scaling).
#include <cmath>

#include "lbm/fluid_solver.hpp"
#include "run_meter.hpp"
#include "studies.hpp"

namespace accuracy {
namespace {

constexpr double kPlugVelocity = 0.02, kPlasticViscosity = 0.1, kCapRatio = 100.0;

struct BinghamChannel {
  int H;
  double y0_over_h;
  double h() const { return 0.5 * H; }
  // body force that moves the plug at kPlugVelocity: u_p = g (h - y0)^2 / (2 mu_p)
  double g() const { return 2.0 * kPlasticViscosity * kPlugVelocity / std::pow(h() * (1.0 - y0_over_h), 2); }
  double yield_stress() const { return g() * y0_over_h * h(); }
  double exact(double y) const {
    const double ay = std::fmax(std::fabs(y), y0_over_h * h());
    return g() / (2.0 * kPlasticViscosity) * (h() * h() - ay * ay) - yield_stress() / kPlasticViscosity * (h() - ay);
  }
};

Row channel_row(const BinghamChannel& c) {
  lbm::FluidParams p;
  p.model = lbm::CollisionModel::trt;
  p.tau = 0.8;  // initial populations only; the Bingham provider sets tau per cell
  p.gravity = {c.g(), 0.0, 0.0};
  p.rheology.model = lbm::RheologyModel::bingham;
  p.rheology.yield_stress = c.yield_stress();
  p.rheology.plastic_viscosity = kPlasticViscosity;
  p.rheology.viscosity_cap = kCapRatio * kPlasticViscosity;
  lbm::FluidSolver<double> s(lbm::Geometry(lbm::Grid(1, 1, c.H), {true, true, false}, {0, 0, 0, 0, 0, 1}), p);
  auto u_at = [&](int z) { return s.velocity(s.grid().index(1, 1, z))[0]; };
  // Steady when no velocity changes by more than 1e-9 u_p over 1000 steps.
  std::vector<double> prev(c.H + 1, 0.0);
  long steps = 0;
  for (double change = 1.0; change > 1e-9 * kPlugVelocity && steps < 4000000;) {
    for (int k = 0; k < 1000; ++k) s.step();
    steps += 1000;
    change = 0.0;
    for (int z = 1; z <= c.H; ++z) {
      change = std::fmax(change, std::fabs(u_at(z) - prev[z]));
      prev[z] = u_at(z);
    }
    if (!std::isfinite(change)) break;
  }
  double e2 = 0, n2 = 0, emax = 0;
  for (int z = 1; z <= c.H; ++z) {
    const double ua = c.exact(z - 0.5 * (c.H + 1));
    e2 += (u_at(z) - ua) * (u_at(z) - ua);
    n2 += ua * ua;
    emax = std::fmax(emax, std::fabs(u_at(z) - ua));
  }
  Row r;
  r.setting = "H=" + std::to_string(c.H);
  r.group = "Bn=" + fmt(2.0 * c.y0_over_h);
  r.set("cells_across", c.H);
  r.set("bingham_number", 2.0 * c.y0_over_h);
  r.set("steps", double(steps));
  r.set("err_l2", std::sqrt(e2 / n2));
  r.set("err_max_rel", emax / kPlugVelocity);
  r.set("unyielded_cells", double(s.rheology_stats().capped));
  r.set("clamped_cells", double(s.rheology_stats().clamped()));
  return r;
}

Row run_channel(const BinghamChannel& c) {
  const ThreadsFor threads(c.H);  // a 1 x 1 x H column: one thread
  Cost cost;
  Row r = measure([&] { return channel_row(c); }, cost);
  r.cost = cost;
  return r;
}

}  // namespace

StudyResult study_bingham(Mode mode) {
  const auto cells = by_mode<int>(mode, {8, 16, 32}, {8, 12, 16, 24, 32, 48, 64});
  const auto plug = by_mode<double>(mode, {0.25}, {0.25, 0.5});  // y0/h
  StudyResult st{"bingham", "Bingham Poiseuille: L2 error against the analytic profile", {}, {{"err_l2", "L2 error vs analytic"}},
                 {}, "analytic Bingham channel profile (plug half-width y0/h = Bn/2)"};
  st.groups_are_cases = true;
  for (double y0 : plug) {
    std::vector<double> h, e;
    for (int H : cells) {
      st.rows.push_back(run_channel({H, y0}));
      if (h.size() > 0) st.rows.back().compare_to = int(st.rows.size()) - 2;
      h.push_back(1.0 / H);
      e.push_back(st.rows.back().get("err_l2"));
      progress("bingham", st.rows.back());
    }
    st.findings.push_back("Bn = " + fmt(2 * y0) + ": observed order of the L2 error (log-log slope over H = " +
                          std::to_string(cells.front()) + "-" + std::to_string(cells.back()) + "): " +
                          fmt(log_log_slope(h, e), 2) + "; between the two finest: " +
                          fmt(std::log(e[e.size() - 2] / e.back()) / std::log(h[h.size() - 2] / h.back()), 2) +
                          " (an order falling towards 0 marks an error floor, e.g. of the bi-viscous cap at 100 mu_p).");
  }
  return st;
}

}  // namespace accuracy
