// Studies 1 and 6a: the Martin & Moyce (1952) dam break (lbm/free_surface/dam_break.hpp, the case
// of docs/free_surface.md) at several resolutions, storage precisions, collision models and
// lattice velocities. Front error: RMS of Z(T) over T <= 3 against MM Table 2 with the gate delay of
// the scene (0.175, Lethe's shift), and against the study's most accurate run (self-convergence).
#include <cmath>
#include <cstdio>

#include "coupling/scene_free_surface.hpp"
#include "lbm/free_surface/dam_break.hpp"
#include "run_meter.hpp"
#include "studies.hpp"

namespace accuracy {
namespace {

using Curve = std::vector<std::array<double, 2>>;

struct DamBreakCase {
  scene::DamBreakScene scene;
  Curve ref_front, ref_height;
};

// The scene file's case, with a one-cell span (as the convergence test: the flow is 2-D).
DamBreakCase load_case() {
  DamBreakCase c;
  c.scene = scene::load_dam_break_scene(std::string(DEBRIS_SOURCE_DIR) + "/data/scenes/dam_break_martin_moyce.toml",
                                        DEBRIS_SOURCE_DIR);
  c.scene.setup.span_cells = 1;
  c.scene.setup.frame_dT = 0.0;
  c.ref_front = lbm::fs::read_reference(c.scene.front_csv, c.scene.front_dataset, "T", "Z");
  c.ref_height = lbm::fs::read_reference(c.scene.height_csv, c.scene.height_dataset, "tau", "H");
  return c;
}

struct Run {
  Row row;
  Curve front;
};

// One dam break: the row with its parameters and the errors against the experiment.
Run run_case(const DamBreakCase& c, const lbm::fs::DamBreakSetup& setup, const std::string& label,
             const std::string& group) {
  const double box = setup.cells_per_a * setup.cells_per_a * (setup.length / setup.a) * (setup.height / setup.a);
  const ThreadsFor threads(box * setup.span_cells);
  Run out;
  const auto r = measure([&] { return lbm::fs::run_dam_break(setup); }, out.row.cost);
  out.row.setting = label;
  out.row.group = group;
  Curve height;
  for (const auto& s : r.samples) {
    out.front.push_back({s.T, s.Z});
    height.push_back({s.tau, s.H});
  }
  const double d = c.scene.gate_delay_T, tmax = c.scene.compare_T_max, n = std::sqrt(setup.n2);
  Row& w = out.row;
  w.set("a_over_dx", setup.cells_per_a);
  w.set("cells", double(r.nx) * r.ny * r.nz);
  w.set("steps", double(r.steps));
  w.set("lattice_velocity", setup.lattice_velocity);
  w.set("tau_minus_half", r.tau0 - 0.5);
  w.set("single_precision", setup.single_precision ? 1 : 0);
  w.set("trt", setup.model == lbm::CollisionModel::trt ? 1 : 0);
  w.set("err_front_ref", lbm::fs::rms_error(out.front, c.ref_front, tmax, d));
  w.set("err_front_ref_no_delay", lbm::fs::rms_error(out.front, c.ref_front, tmax, 0.0));
  w.set("err_height_ref", lbm::fs::rms_error(height, c.ref_height, tmax / n, d / n));
  w.set("err_front_self", kMissing);  // filled once the most accurate run is known
  w.set("mass_drift", r.max_mass_drift);
  w.set("finite", r.finite ? 1 : 0);
  return out;
}

void fill_self_error(std::vector<Run>& runs, std::size_t best, double tmax) {
  for (std::size_t k = 0; k < runs.size(); ++k)
    if (k != best) runs[k].row.set("err_front_self", lbm::fs::rms_difference(runs[k].front, runs[best].front, 0.2, tmax, 0.02));
}

StudyResult collect(std::vector<Run>& runs, const std::string& name) {
  StudyResult s;
  s.name = name;
  for (auto& r : runs) s.rows.push_back(r.row);
  return s;
}

}  // namespace

StudyResult study_dam_break(Mode mode) {
  const DamBreakCase c = load_case();
  const auto res = by_mode<double>(mode, {8, 16}, {8, 16, 32, 64});
  const double alt_res = mode == Mode::full ? 32 : 16;  // where precision and collision are compared
  std::vector<Run> runs;
  std::size_t alt_base = 0;
  for (double n : res) {
    auto s = c.scene.setup;
    s.cells_per_a = n;
    runs.push_back(run_case(c, s, "a/dx=" + fmt(n) + " TRT+LES double", "resolution"));
    if (runs.size() > 1) runs.back().row.compare_to = int(runs.size()) - 2;
    if (n == alt_res) alt_base = runs.size() - 1;
    progress("dam_break", runs.back().row);
  }
  const std::size_t finest = runs.size() - 1;
  {
    auto s = c.scene.setup;
    s.cells_per_a = alt_res;
    s.single_precision = true;
    runs.push_back(run_case(c, s, "a/dx=" + fmt(alt_res) + " float", "precision"));
    runs.back().row.compare_to = int(alt_base);
    progress("dam_break", runs.back().row);
    s.single_precision = false;
    s.model = lbm::CollisionModel::bgk;
    runs.push_back(run_case(c, s, "a/dx=" + fmt(alt_res) + " BGK+LES", "collision"));
    runs.back().row.compare_to = int(alt_base);
    progress("dam_break", runs.back().row);
  }
  fill_self_error(runs, finest, c.scene.compare_T_max);
  StudyResult st = collect(runs, "dam_break");
  st.title = "Dam break (Martin & Moyce 1952): front error against wall time";
  st.reference = "MM Table 2 front Z(T), T <= " + fmt(c.scene.compare_T_max) + ", gate delay " +
                 fmt(c.scene.gate_delay_T) + " (err_front_ref); the a/dx = " + fmt(res.back()) +
                 " TRT+LES double run (err_front_self)";
  st.errors = {{"err_front_ref", "RMS(Z) vs Martin & Moyce"}, {"err_front_self", "RMS(Z) vs finest run"}};
  std::vector<double> h, e_self, e_ref, wall;
  for (std::size_t k = 0; k <= finest; ++k) {
    h.push_back(1.0 / res[k]);
    e_self.push_back(k < finest ? st.rows[k].get("err_front_self") : kMissing);
    e_ref.push_back(st.rows[k].get("err_front_ref"));
    wall.push_back(st.rows[k].cost.wall_s);
  }
  st.findings.push_back("Observed order of the front error against the experiment (log-log slope over a/dx = " +
                        fmt(res.front()) + "-" + fmt(res.back()) + "): " + fmt(log_log_slope(h, e_ref), 2) +
                        "; against the finest run: " + fmt(log_log_slope(h, e_self), 2) + ".");
  st.findings.push_back("Wall time grows as (a/dx)^" + fmt(-log_log_slope(h, wall), 2) +
                        " (acoustic scaling: cells x steps ~ (a/dx)^3 for the thin 2-D span).");
  return st;
}

StudyResult study_mach(Mode mode) {
  const DamBreakCase c = load_case();
  const double n = mode == Mode::full ? 32 : 16;
  const std::vector<double> ulb = {0.2, 0.1, 0.05};  // cheapest first
  std::vector<Run> runs;
  for (double u : ulb) {
    auto s = c.scene.setup;
    s.cells_per_a = n;
    s.lattice_velocity = u;
    runs.push_back(run_case(c, s, "u_lb=" + fmt(u) + " (a/dx=" + fmt(n) + ")", "lattice velocity"));
    if (runs.size() > 1) runs.back().row.compare_to = int(runs.size()) - 2;
    progress("mach", runs.back().row);
  }
  fill_self_error(runs, runs.size() - 1, c.scene.compare_T_max);
  StudyResult st = collect(runs, "mach");
  st.title = "Dam break at a/dx = " + fmt(n) + ": lattice velocity (Mach number) against wall time";
  st.reference = "MM Table 2 (err_front_ref, gate delay " + fmt(c.scene.gate_delay_T) +
                 "); the u_lb = 0.05 run (err_front_self)";
  st.errors = {{"err_front_ref", "RMS(Z) vs Martin & Moyce"}, {"err_front_self", "RMS(Z) vs u_lb = 0.05"}};
  const double e02 = st.rows[0].get("err_front_self"), e01 = st.rows[1].get("err_front_self");
  st.findings.push_back("Difference to the u_lb = 0.05 run falls by x" + fmt(e02 / e01, 2) +
                        " from u_lb = 0.2 to 0.1 (an error ~ Ma^p with p = " + fmt(std::log2(e02 / e01), 2) +
                        "; compressibility alone would give p = 2, the time step halves too).");
  return st;
}

}  // namespace accuracy
