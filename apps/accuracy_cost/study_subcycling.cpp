// Study 6b: DEM sub-steps per fluid step on a small coupled case: a glass sphere (d = 6 cells =
// 6 mm, 2500 kg/m^3, E = 1 GPa, e = 0.5) settling through a viscous liquid (1000 kg/m^3, 1 Pa s,
// Re ~ 0.2) onto the bed, through the PSM coupling (coupling/coupled_step.hpp) with the
// hydrodynamic force held over the n DEM sub-steps (docs/psm.md, sub-cycling). The fluid step is
// 1e-4 s, the Hertz contact lasts ~2 fluid steps: n = 1 resolves it with ~2 DEM steps, n = 64 with
// ~150. The DEM's own limit (0.2 T_Rayleigh, 0.05 t_Hertz) would ask for n >= ~20; smaller n are
// run on purpose (the check is off) to show what the ratio buys.
// Measured: the peak bed contact force (max over all DEM sub-steps) and the rebound (largest upward
// velocity after the first contact over the impact speed), each against the largest n.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "coupling/coupled_step.hpp"
#include "dem/contact_laws.hpp"
#include "run_meter.hpp"
#include "studies.hpp"

namespace accuracy {
namespace {

constexpr int kW = 16, kH = 24;        // box cells (periodic in x, y; bed and lid)
constexpr double kD = 6.0;             // sphere diameter, cells
constexpr double kGap = 2.0;           // initial gap to the bed, cells

struct Impact {
  double peak_force = 0, impact_speed = 0, rebound = 0, hertz_peak = 0;
  long fluid_steps = 0;
  double dem_seconds = 0, fluid_seconds = 0;
};

Impact settle_onto_bed(int n_sub) {
  const lbm::UnitConverter units(1e-3, 1e-4, 1000.0);
  const double nu = 1e-3, g = 9.81;  // m^2/s, m/s^2
  lbm::FluidParams fp;
  fp.model = lbm::CollisionModel::trt;
  fp.tau = units.tau_for_viscosity(nu);
  const double g_lb = units.acceleration_to_lattice(g);
  fp.gravity = {0.0, 0.0, -g_lb};
  lbm::FluidSolver<double> fluid(lbm::Geometry(lbm::Grid(kW, kW, kH), {true, true, false}, {0, 1, 2, 3, 4, 5}), fp);
  fluid.initialize([&](int, int, int z, double& rho, std::array<double, 3>& u) {
    rho = 1.0 + 3.0 * g_lb * (0.5 * kH - (z - 0.5));  // hydrostatic start
    u = {0, 0, 0};
  });
  dem::Material glass;
  glass.name = "glass";
  glass.density = 2500.0;
  glass.young = 1e9;
  glass.poisson = 0.3;
  glass.restitution = 0.5;
  glass.friction = 0.3;
  dem::Parameters prm;
  prm.gravity = {0, 0, -g};
  prm.check_time_step = false;  // n below the DEM's own limit is the point of the study
  dem::System dem({glass}, {dem::make_plane("bed", {0, 0, 0}, {0, 0, 1}, 0)}, prm);
  const double r = units.length_to_si(0.5 * kD);
  dem.add_particle({{units.length_to_si(0.5 * kW + 0.3), units.length_to_si(0.5 * kW + 0.1), r + units.length_to_si(kGap)}, r, 0, false});
  coupling::CouplingParams cp;
  cp.dem_substeps = n_sub;
  coupling::CoupledStep<double> cs(fluid, dem, units, cp);
  const auto& bed = dem.walls()[0];
  const double dt_dem = units.dt() / n_sub;
  Impact im;
  long after_contact = -1;
  for (; im.fluid_steps < 6000 && after_contact < 200; ++im.fluid_steps) {
    const double vz_before = dem.particles().v[0].z;
    cs.update_coverage();
    cs.fluid_step();
    cs.update_forces();
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < n_sub; ++k) {  // the sub-steps of CoupledStep::advance_dem, one by one
      dem.step(dt_dem);
      im.peak_force = std::max(im.peak_force, std::fabs(bed.force.z));
      if (bed.contacts > 0 && after_contact < 0) { after_contact = 0; im.impact_speed = -vz_before; }
    }
    im.dem_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (after_contact >= 0) {
      ++after_contact;
      im.rebound = std::max(im.rebound, dem.particles().v[0].z);
    }
  }
  im.rebound = im.impact_speed > 0 ? im.rebound / im.impact_speed : kMissing;
  // undamped Hertz peak at the measured impact speed (sphere on a wall of the same material)
  const double m = dem.particles().mass[0];
  const double y_eff = glass.young / (2.0 * (1.0 - glass.poisson * glass.poisson));
  im.hertz_peak = dem::hertz_peak_force(m, r, y_eff, im.impact_speed);
  im.fluid_seconds = cs.times().total();  // coverage + fluid + forces (the DEM is timed above)
  return im;
}

}  // namespace

StudyResult study_subcycling(Mode mode) {
  const auto ns = by_mode<int>(mode, {1, 4, 16}, {1, 2, 4, 8, 16, 32, 64, 128});
  StudyResult st{"subcycling", "DEM sub-steps per fluid step: sphere settling onto the bed (PSM)", {},
                 {{"err_rebound", "rebound vs largest n"}, {"err_peak_force", "peak bed force vs largest n"}}, {},
                 "the n = " + std::to_string(ns.back()) + " run"};
  std::vector<Impact> runs;
  for (int n : ns) {
    const ThreadsFor threads(double(kW) * kW * kH);
    Row r;
    runs.push_back(measure([&] { return settle_onto_bed(n); }, r.cost));
    r.setting = "n_sub=" + std::to_string(n);
    r.group = "DEM sub-steps";
    r.set("dem_substeps", n);
    r.set("fluid_steps", double(runs.back().fluid_steps));
    r.set("impact_speed_m_s", runs.back().impact_speed);
    r.set("peak_bed_force_N", runs.back().peak_force);
    r.set("hertz_peak_undamped_N", runs.back().hertz_peak);
    r.set("rebound_ratio", runs.back().rebound);
    r.set("dem_share_of_time", runs.back().dem_seconds / (runs.back().dem_seconds + runs.back().fluid_seconds));
    if (st.rows.size() > 0) r.compare_to = int(st.rows.size()) - 1;
    st.rows.push_back(r);
  }
  const Impact& best = runs.back();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const bool ref = k + 1 == runs.size();
    st.rows[k].set("err_peak_force", ref ? kMissing : std::fabs(runs[k].peak_force / best.peak_force - 1.0));
    st.rows[k].set("err_rebound", ref ? kMissing : std::fabs(runs[k].rebound - best.rebound));
    progress("subcycling", st.rows[k]);
  }
  std::vector<double> h, e, ep;
  for (std::size_t k = 0; k + 1 < runs.size(); ++k) {
    h.push_back(1.0 / ns[k]);
    e.push_back(st.rows[k].get("err_rebound"));
    ep.push_back(st.rows[k].get("err_peak_force"));
  }
  st.findings.push_back("Rebound error ~ (1/n)^" + fmt(log_log_slope(h, e), 2) + ", peak bed force error ~ (1/n)^" +
                        fmt(log_log_slope(h, ep), 2) + " (the peak is sampled at the DEM steps: scatter of ~1e-3 once the contact is resolved); the DEM's share of the step time is " +
                        fmt_percent(st.rows.front().get("dem_share_of_time")) + " at n = " + std::to_string(ns.front()) +
                        " and " + fmt_percent(st.rows.back().get("dem_share_of_time")) + " at n = " + std::to_string(ns.back()) +
                        " (one sphere: sub-cycling is nearly free here; it scales with the particle count).");
  return st;
}

}  // namespace accuracy
