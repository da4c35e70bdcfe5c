// The fluid load on a wall as the momentum it took (Record::wall_impulses; issue 24, cause 5).
// A dam break in a closed tank (free surface, water, Smagorinsky) hits the far wall. Newton's
// second law for the liquid along x: with gravity along -z the x-momentum of the liquid changes
// only by the walls' x-forces, so over any interval the change of sum(m u_x) equals minus the
// walls' x-impulse. The per-step impulse must satisfy it, to within what the free surface itself
// does not conserve; a force sampled every n-th step (what the records took until session 19)
// misses by far more, because the single step's force alternates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "coupling/scene.hpp"
#include "coupling/simulation.hpp"

namespace {

const std::string kTank =
    "[scene]\nname = \"tank\"\n[domain]\nsize = [0.6, 0.04, 0.3]\ndx = 0.01\nslope_deg = 0.0\n"
    "[effects]\nfluid = true\nfree_surface = true\nturbulence = \"smagorinsky\"\n"
    "[fluid]\ndensity = 1000.0\nviscosity = 1.0e-3\n[[fluid.liquid]]\nmin = [0.0, 0.0, 0.0]\nmax = [0.2, 0.04, 0.2]\n"
    "[time]\nend = 0.8\nmax_velocity = 3.0\nlattice_velocity = 0.1\n";

// x-momentum of the liquid [kg m/s]: sum over liquid and interface cells of rho fill u_x dV, the
// lattice density from the frame's gauge pressure (p = rho_ref c_s^2 (rho - 1) for water).
double momentum_x(const coupling::Simulation& sim) {
  const auto f = sim.fluid_frame();
  const auto& uc = sim.units();
  const double dv = f.dx * f.dx * f.dx, rho_ref = sim.scene().fluid.density;
  double p = 0.0;
  for (std::size_t k = 0; k < f.fill.size(); ++k) {
    const double rho = 1.0 + 3.0 * uc.pressure_to_lattice(double(f.pressure[k]));
    p += rho_ref * rho * double(f.fill[k]) * double(f.velocity[k][0]) * dv;
  }
  return p;
}

}  // namespace

TEST(WallImpulse, TheWallsImpulseIsTheLiquidsMomentumChangeInADamBreak) {
  coupling::Simulation sim(scene::parse_scene(scene::SceneReader::from_string(kTank, "tank.toml")));
  const auto& names = sim.wall_names();
  const auto wx = std::size_t(std::find(names.begin(), names.end(), "x_max") - names.begin());
  ASSERT_LT(wx, names.size());
  const long every = 30;  // the slope runs' record interval in steps (0.005 s at 1 cm)
  double p0 = momentum_x(sim), t0 = sim.time();
  std::vector<std::array<double, 3>> imp0 = sim.record().wall_impulses;
  double sampled = 0.0;  // x-impulse of all walls from the force of every 30th step, held over 30 steps
  double peak_p = 0.0, worst_impulse = 0.0, worst_sampled = 0.0, wall_load_max = 0.0;
  double drift = 0.0, drift_sampled = 0.0, worst_drift = 0.0, worst_drift_sampled = 0.0;  // summed from the start
  while (sim.steps_done() < sim.total_steps()) {
    sim.step();
    if (sim.steps_done() % every) continue;
    const auto r = sim.record();
    for (const auto& f : r.wall_forces) sampled += f[0] * (r.time - t0);
    double dimp = 0.0;
    for (std::size_t w = 0; w < r.wall_impulses.size(); ++w) dimp += r.wall_impulses[w][0] - imp0[w][0];
    wall_load_max = std::max(wall_load_max, (r.wall_impulses[wx][0] - imp0[wx][0]) / (r.time - t0));
    const double p = momentum_x(sim);
    peak_p = std::max(peak_p, std::fabs(p));
    // Newton: dP = -(impulse on the walls), over this interval (sums since the start: drift shows)
    worst_impulse = std::max(worst_impulse, std::fabs((p - p0) + dimp));
    worst_sampled = std::max(worst_sampled, std::fabs((p - p0) + sampled));
    drift += (p - p0) + dimp;
    drift_sampled += (p - p0) + sampled;
    worst_drift = std::max(worst_drift, std::fabs(drift));
    worst_drift_sampled = std::max(worst_drift_sampled, std::fabs(drift_sampled));
    if (getenv("DEBRIS_IMPULSE_TRACE")) std::printf("t %.4f dP %.4f imp %.4f sampled %.4f P %.4f\n", r.time, p - p0, dimp, sampled, p);
    t0 = r.time;
    p0 = p;
    imp0 = r.wall_impulses;
    sampled = 0.0;
  }
  std::printf("[impulse] peak liquid x-momentum %.4f kg m/s; largest |dP + wall impulse| over a 30-step interval: "
              "per-step impulse %.2e, sampled force %.2e; since the start: %.2e, %.2e; mean load on x_max up to %.1f N\n",
              peak_p, worst_impulse, worst_sampled, worst_drift, worst_drift_sampled, wall_load_max);
  ASSERT_GT(wall_load_max, 1.0);  // the surge reached the far wall
  // Measured (session 19): per interval 1.25e-2 (1.7% of the peak momentum) with the impulse,
  // 0.218 (30%) with the sampled force; since the start 0.137 and 0.765. The free surface itself
  // does not conserve momentum exactly (mass exchange, the excess redistribution and the gas-side
  // reconstruction carry some): that remainder, not the wall load, is the 1.7%, and it adds up
  // over the run (docs/free_surface.md). Tolerance: 3% of the peak per interval.
  EXPECT_LT(worst_impulse, 0.03 * peak_p);
  // The scene has the alternation that biased the old records: the sampled force misses by far more.
  EXPECT_GT(worst_sampled, 5.0 * worst_impulse);
}
