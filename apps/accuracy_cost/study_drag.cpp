// Study 3: drag of a fixed sphere in a periodic cube (simple cubic array) through the PSM coupling
// (coupling/coupled_step.hpp, B = E weighting), against Zick & Homsy (1982) Table 2
// (data/reference/zick_homsy_1982_sc.csv), at sphere diameters of 4-16 cells.
// Stokes flow driven by a body force f on the fluid: the sphere carries F_p = f (1 - phi) L^3 and
// K = F_p / ((1 - phi) 6 pi mu a U_s), U_s the mean u_x over the section half a period downstream
// (the normalisation of the reference file's header and of tests/psm/test_drag.cpp). TRT, tau = 1.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "coupling/coupled_step.hpp"
#include "run_meter.hpp"
#include "studies.hpp"

namespace accuracy {
namespace {

constexpr double kPi = 3.14159265358979323846;

// phi -> K of the simple cubic array.
std::map<double, double> zick_homsy_table() {
  const std::string path = std::string(DEBRIS_SOURCE_DIR) + "/data/reference/zick_homsy_1982_sc.csv";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::map<double, double> table;
  bool header_seen = false;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) { header_seen = true; continue; }
    const auto comma = line.find(',');
    table[std::stod(line.substr(0, comma))] = std::stod(line.substr(comma + 1));
  }
  return table;
}

// Steady drag coefficient K of one sphere of volume fraction phi in a periodic cube of L cells.
struct DragRun {
  double K = 0, balance = 0;
  long steps = 0;
};

DragRun steady_drag(int L, double phi) {
  const double tau = 1.0, nu = (tau - 0.5) / 3.0, f = 1e-6;  // lattice units; Re = U d / nu << 1
  const double d = L * std::cbrt(6.0 * phi / kPi);
  const lbm::UnitConverter units(1e-3, 1e-3, 1000.0);  // dx = dt: lattice velocities are SI ones
  lbm::FluidParams fp;
  fp.model = lbm::CollisionModel::trt;
  fp.tau = tau;
  fp.gravity = {f, 0.0, 0.0};
  lbm::FluidSolver<double> fluid(lbm::Geometry(lbm::Grid(L, L, L), {true, true, true}, {0, 1, 2, 3, 4, 5}), fp);
  dem::Material m;
  m.name = "sphere";
  m.density = 2500.0;
  m.young = 1e7;
  m.poisson = 0.3;
  m.restitution = 0.5;  // never used: the sphere is held fixed and touches nothing
  m.friction = 0.3;
  dem::Parameters prm;
  prm.gravity = {0, 0, 0};
  prm.check_time_step = false;
  dem::System particles({m}, {}, prm);
  // centre off the lattice symmetry (lattice cell i is centred at i - 1/2 in SI cells)
  const double c = 0.5 * (L + 1) + 0.13;
  particles.add_particle({{units.length_to_si(c - 0.5), units.length_to_si(c - 0.71), units.length_to_si(c - 0.43)},
                          units.length_to_si(0.5 * d), 0, false});
  coupling::CouplingParams cp;
  cp.move_particles = false;
  coupling::CoupledStep<double> cs(fluid, particles, units, cp);
  const int x_section = (int(std::lround(c + 0.5 * L)) - 1) % L + 1;
  auto superficial_velocity = [&] {
    double sum = 0.0;
    for (int z = 1; z <= L; ++z)
      for (int y = 1; y <= L; ++y) sum += fluid.velocity(fluid.grid().index(x_section, y, z))[0];
    return sum / (double(L) * L);
  };
  DragRun r;
  double U = 0.0, U_prev = 0.0;
  for (; r.steps < 200000; ++r.steps) {
    cs.step();
    if (r.steps % 200 != 199) continue;
    U = superficial_velocity();
    if (r.steps > 2000 && std::abs(U - U_prev) < 1e-6 * std::abs(U)) break;
    U_prev = U;
  }
  const double Fp = units.force_to_lattice(cs.hydro_force()[0].x), a = 0.5 * d;
  r.K = Fp / ((1.0 - phi) * 6.0 * kPi * nu * a * U);
  r.balance = Fp / (f * (1.0 - phi) * double(L) * L * L);
  return r;
}

}  // namespace

StudyResult study_drag(Mode mode) {
  const auto table = zick_homsy_table();
  const auto diameters = by_mode<double>(mode, {4, 6, 8}, {4, 6, 8, 12, 16});
  const auto fractions = by_mode<double>(mode, {0.064}, {0.064, 0.216});
  StudyResult st{"drag", "Zick & Homsy drag (PSM, B = E): error against wall time", {}, {{"err_abs", "|K/K_ZH - 1|"}}, {},
                 "Zick & Homsy (1982) Table 2, simple cubic K(phi)"};
  st.groups_are_cases = true;
  for (double phi : fractions) {
    const double Kref = table.at(phi);
    std::vector<double> dd, e;
    for (double target : diameters) {
      const int L = std::max(4, int(std::lround(target / std::cbrt(6.0 * phi / kPi))));
      const double d = L * std::cbrt(6.0 * phi / kPi);
      if (d + 2.0 >= L) {  // coupling/psm/psm_coupler.cpp: a sphere and its boundary cells must fit the period
        st.findings.push_back("d = " + fmt(d, 3) + " at phi = " + fmt(phi) + " not run: the periodic box of " +
                              std::to_string(L) + " cells is narrower than d + 2 (PsmCoupler refuses it).");
        continue;
      }
      const ThreadsFor threads(double(L) * L * L);
      Row r;
      const DragRun dr = measure([&] { return steady_drag(L, phi); }, r.cost);
      r.setting = "d=" + fmt(d, 3) + " phi=" + fmt(phi);
      r.group = "phi=" + fmt(phi);
      r.set("phi", phi);
      r.set("diameter_cells", d);
      r.set("box_cells", L);
      r.set("steps", double(dr.steps));
      r.set("K", dr.K);
      r.set("K_zick_homsy", Kref);
      r.set("err_signed", dr.K / Kref - 1.0);
      r.set("err_abs", std::fabs(dr.K / Kref - 1.0));
      r.set("force_balance", dr.balance);
      if (!dd.empty()) r.compare_to = int(st.rows.size()) - 1;
      st.rows.push_back(r);
      progress("drag", r);
      dd.push_back(1.0 / d);
      e.push_back(r.get("err_abs"));
    }
    st.findings.push_back("phi = " + fmt(phi) + ": log-log slope of |K/K_ZH - 1| against 1/d: " + fmt(log_log_slope(dd, e), 2) +
                          " (signed errors: see err_signed; a sign change makes the slope meaningless past it).");
  }
  return st;
}

}  // namespace accuracy
