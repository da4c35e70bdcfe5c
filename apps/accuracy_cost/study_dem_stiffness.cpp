// Study 4: the dry granular collapse of data/scenes/granular_collapse.toml (Table 1 spheres on the
// 35 degree channel onto the barrier; the DEM built by coupling::build_dem) with Young's modulus
// scaled from the real 70 GPa down by 10 ... 10^4 (dem/README.md: dt_max ~ s^-1/2 (Rayleigh),
// impact peaks ~ s^(2/5), static loads unchanged). Measured per scale:
//   peak barrier force  max over 10 ms windows of the barrier's impulse increment / 10 ms (normal,
//                       x; a contact at E x 1e-4 lasts ~6 ms), and the raw peak over all DEM steps;
//   runout              the particles' centroid x at the end (the front itself stops at the barrier);
//   arrival time        first time the front (max x + r) reaches the barrier;
//   static load         the mean barrier force over the last 0.1 s.
// There is no exact answer: each scale is compared with the stiffest one run.
#include <algorithm>
#include <cmath>

#include "coupling/dem_setup.hpp"
#include "coupling/scene.hpp"
#include "run_meter.hpp"
#include "studies.hpp"

namespace accuracy {
namespace {

constexpr double kWindow = 0.01;  // s, averaging window of the barrier force

struct Collapse {
  double peak_force = 0, peak_raw = 0, static_force = 0, runout = 0, centroid0 = 0, arrival = kMissing, kinetic_end = 0, dt = 0;
  long steps = 0;
  std::size_t particles = 0;
};

double centroid_x(const dem::Particles& p) {
  double s = 0;
  for (const auto& x : p.x) s += x.x;
  return p.x.empty() ? 0.0 : s / double(p.x.size());
}

Collapse run_collapse(double young_scale, long n_particles, double end_time) {
  auto sc = scene::load_scene(std::string(DEBRIS_SOURCE_DIR) + "/data/scenes/granular_collapse.toml");
  sc.particles.young_scale = young_scale;
  if (n_particles > 0) sc.particles.n_unbreakable = n_particles;
  sc.time.end = end_time;
  auto dem = coupling::build_dem(sc);
  dem::System& sys = *dem.system;
  const auto& barrier = sys.walls()[dem.barrier_wall];
  const double xb = sc.channel.barrier_x;
  Collapse c;
  c.dt = dem.dt;
  c.particles = sys.particles().size();
  c.centroid0 = centroid_x(sys.particles());
  c.steps = long(std::ceil(end_time / dem.dt - 1e-9));
  const long per_window = std::max(1L, long(std::lround(kWindow / dem.dt)));
  double impulse_prev = barrier.impulse.x, static_sum = 0;
  int static_n = 0;
  for (long k = 1; k <= c.steps; ++k) {
    sys.step(dem.dt);
    c.peak_raw = std::max(c.peak_raw, barrier.force.x);
    if (k % per_window != 0) continue;
    const double f = (barrier.impulse.x - impulse_prev) / (per_window * dem.dt);
    impulse_prev = barrier.impulse.x;
    c.peak_force = std::max(c.peak_force, f);
    if (sys.time() > end_time - 0.1) { static_sum += f; ++static_n; }
    if (!std::isfinite(c.arrival)) {
      const auto& P = sys.particles();
      for (std::size_t i = 0; i < P.size(); ++i)
        if (P.x[i].x + P.radius[i] >= xb - 1e-9) { c.arrival = sys.time(); break; }
    }
  }
  c.static_force = static_n ? static_sum / static_n : 0.0;
  c.runout = centroid_x(sys.particles());
  c.kinetic_end = sys.kinetic_energy();
  return c;
}

}  // namespace

StudyResult study_dem_stiffness(Mode mode) {
  // stiffest first: it is the reference of the others
  const auto scales = by_mode<double>(mode, {1e-3, 1e-4}, {1e-1, 1e-2, 1e-3, 1e-4});
  const long n = mode == Mode::full ? 0 : 400;  // 0: the scene's 3000 spheres
  const double end = 2.0;
  StudyResult st{"dem_stiffness", "Granular collapse: Young's modulus scale against wall time", {},
                 {{"err_peak_force", "peak barrier force vs stiffest"}, {"err_runout", "runout vs stiffest"}}, {}, ""};
  std::vector<Collapse> runs;
  for (double s : scales) {
    Row r;
    runs.push_back(measure([&] { return run_collapse(s, n, end); }, r.cost));
    const Collapse& c = runs.back();
    r.setting = "E=70GPa x " + fmt(s);
    r.group = "Young's modulus scale";
    r.set("young_scale", s);
    r.set("young_Pa", 70e9 * s);
    r.set("particles", double(c.particles));
    r.set("dt_s", c.dt);
    r.set("steps", double(c.steps));
    r.set("peak_barrier_force_N", c.peak_force);
    r.set("peak_barrier_force_raw_N", c.peak_raw);
    r.set("static_barrier_force_N", c.static_force);
    r.set("runout_centroid_m", c.runout);
    r.set("arrival_time_s", c.arrival);
    r.set("kinetic_energy_end_J", c.kinetic_end);
    const Collapse& ref = runs.front();
    const bool is_ref = runs.size() == 1;
    r.set("err_peak_force", is_ref ? kMissing : std::fabs(c.peak_force / ref.peak_force - 1.0));
    r.set("err_runout", is_ref ? kMissing : std::fabs(c.runout - ref.runout) / (ref.runout - ref.centroid0));
    r.set("err_arrival", is_ref ? kMissing : std::fabs(c.arrival / ref.arrival - 1.0));
    if (!is_ref) r.compare_to = int(st.rows.size()) - 1;
    st.rows.push_back(r);
    progress("dem_stiffness", r);
  }
  st.reference = "the stiffest run, E = 70 GPa x " + fmt(scales.front()) + " (" + std::to_string(runs.front().particles) +
                 " spheres, " + fmt(end) + " s); runout error relative to the centroid's travel";
  // Where the answer stops changing: the softest scale from which every stiffer one is within 5%.
  constexpr double kTol = 0.05;
  std::size_t stop = 0;
  for (std::size_t k = 1; k < st.rows.size(); ++k) {
    if (st.rows[k].get("err_peak_force") <= kTol && st.rows[k].get("err_runout") <= kTol) stop = k;
    else break;
  }
  if (st.rows.size() < 2) return st;
  if (stop == 0)
    st.findings.push_back("Already the first softening (x" + fmt(scales[1]) + ") moves the peak force or the runout by more than " +
                          fmt_percent(kTol) + ": the answer has not stopped changing at x" + fmt(scales.front()) + ".");
  else
    st.findings.push_back("The answer stops changing (peak barrier force and runout within " + fmt_percent(kTol) +
                          " of the x" + fmt(scales.front()) + " run) down to x" + fmt(scales[stop]) + " (E = " +
                          fmt(70e9 * scales[stop] / 1e6) + " MPa), which runs x" +
                          fmt(st.rows.front().cost.wall_s / st.rows[stop].cost.wall_s, 2) + " faster than x" +
                          fmt(scales.front()) + ".");
  std::vector<double> s, pk;
  for (const auto& r : st.rows) { s.push_back(r.get("young_scale")); pk.push_back(r.get("peak_barrier_force_N")); }
  st.findings.push_back("Peak barrier force ~ scale^" + fmt(log_log_slope(s, pk), 2) +
                        " (a single Hertz impact would give 0.4; a pile pushed by gravity 0).");
  return st;
}

}  // namespace accuracy
