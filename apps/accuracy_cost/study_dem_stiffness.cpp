// Study 4: the dry granular collapse of data/scenes/granular_collapse.toml (Table 1 spheres on the
// 35 degree channel onto the barrier; the DEM built by coupling::build_dem) with Young's modulus
// scaled from the real 70 GPa down by 10 ... 10^4 (dem/README.md: dt_max ~ s^-1/2 (Rayleigh),
// impact peaks ~ s^(2/5), static loads unchanged). Measured per scale:
//   peak barrier force  max over 10 ms windows of the barrier's impulse increment / 10 ms (normal,
//                       x; a contact at E x 1e-4 lasts ~6 ms), and the raw peak over all DEM steps;
//   runout              the particles' centroid x at the end (the front itself stops at the barrier);
//   arrival time        first time the front (max x + r) reaches the barrier;
//   static load         the mean barrier force over the last 0.1 s.
// There is no exact answer: each scale is compared with the stiffest one run. The peak force of one
// run is one realisation of a chaotic flow (the packing jitter decides it), so the full mode runs
// an ensemble of packings per scale and compares ensemble means, with their standard errors.
#include <algorithm>
#include <cmath>
#include <cstdint>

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

Collapse run_collapse(double young_scale, long n_particles, double end_time, std::uint64_t seed_offset) {
  auto sc = scene::load_scene(std::string(DEBRIS_SOURCE_DIR) + "/data/scenes/granular_collapse.toml");
  sc.particles.young_scale = young_scale;
  sc.particles.seed += seed_offset;  // another jitter of the lattice packing: a second realisation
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

// An ensemble of runs at one scale (packing jitters seed + 0 ... members - 1): means over the
// members (arrival: over the members whose front arrived), and the scatter of the peak force.
struct Ensemble {
  Collapse mean;
  double peak_sd = 0, peak_sem = 0;  // standard deviation of the members' peak force, of its mean
  int members = 0;
};

Ensemble run_ensemble(double young_scale, long n_particles, double end_time, int members) {
  Ensemble e;
  e.members = members;
  std::vector<double> peaks;
  double arrival = 0;
  int arrived = 0;
  for (int k = 0; k < members; ++k) {
    const Collapse c = run_collapse(young_scale, n_particles, end_time, std::uint64_t(k));
    peaks.push_back(c.peak_force);
    e.mean.peak_force += c.peak_force / members;
    e.mean.peak_raw += c.peak_raw / members;
    e.mean.static_force += c.static_force / members;
    e.mean.runout += c.runout / members;
    e.mean.centroid0 += c.centroid0 / members;
    e.mean.kinetic_end += c.kinetic_end / members;
    if (std::isfinite(c.arrival)) { arrival += c.arrival; ++arrived; }
    e.mean.dt = c.dt;
    e.mean.steps = c.steps;
    e.mean.particles = c.particles;
  }
  e.mean.arrival = arrived ? arrival / arrived : kMissing;
  if (members > 1) {
    double ss = 0;
    for (double v : peaks) ss += (v - e.mean.peak_force) * (v - e.mean.peak_force);
    e.peak_sd = std::sqrt(ss / (members - 1));
    e.peak_sem = e.peak_sd / std::sqrt(double(members));
  }
  return e;
}

// The row of one scale; errors against `ref` (none for the reference itself).
Row collapse_row(const Ensemble& e, const Ensemble* ref, double scale) {
  const Collapse& c = e.mean;
  const Collapse* r0 = ref ? &ref->mean : nullptr;
  Row r;
  r.set("young_scale", scale);
  r.set("young_Pa", 70e9 * scale);
  r.set("particles", double(c.particles));
  r.set("members", double(e.members));
  r.set("dt_s", c.dt);
  r.set("steps", double(c.steps));
  r.set("peak_barrier_force_N", c.peak_force);
  r.set("peak_barrier_force_sd_N", e.members > 1 ? e.peak_sd : kMissing);
  r.set("peak_barrier_force_raw_N", c.peak_raw);
  r.set("static_barrier_force_N", c.static_force);
  r.set("runout_centroid_m", c.runout);
  r.set("arrival_time_s", c.arrival);
  r.set("kinetic_energy_end_J", c.kinetic_end);
  r.set("err_peak_force", r0 ? std::fabs(c.peak_force / r0->peak_force - 1.0) : kMissing);
  // the standard error of that difference (ensembles only): differences below ~2 of it are scatter
  r.set("err_peak_force_se", r0 && e.members > 1 ? std::hypot(e.peak_sem, ref->peak_sem) / r0->peak_force : kMissing);
  r.set("err_runout", r0 ? std::fabs(c.runout - r0->runout) / (r0->runout - r0->centroid0) : kMissing);
  r.set("err_arrival", r0 ? std::fabs(c.arrival / r0->arrival - 1.0) : kMissing);
  r.set("err_static_force", r0 ? std::fabs(c.static_force / r0->static_force - 1.0) : kMissing);
  return r;
}

}  // namespace

StudyResult study_dem_stiffness(Mode mode) {
  // stiffest first: it is the reference of the others
  const auto scales = by_mode<double>(mode, {1e-3, 1e-4}, {1e-1, 1e-2, 1e-3, 1e-4});
  const long n = mode == Mode::full ? 0 : 400;  // 0: the scene's 3000 spheres
  const double end = 2.0;
  StudyResult st{"dem_stiffness", "Granular collapse: Young's modulus scale against wall time", {},
                 {{"err_peak_force", "peak barrier force vs stiffest"}, {"err_runout", "runout vs stiffest"}}, {}, ""};
  const int members = mode == Mode::full ? 4 : 1;  // packings per scale
  std::vector<Ensemble> runs;
  for (double s : scales) {
    Cost cost;
    runs.push_back(measure([&] { return run_ensemble(s, n, end, members); }, cost));
    Row r = collapse_row(runs.back(), runs.size() > 1 ? &runs.front() : nullptr, s);
    r.cost = cost;
    r.setting = "E=70GPa x " + fmt(s) + (members > 1 ? " (" + std::to_string(members) + " packings)" : "");
    r.group = "Young's modulus scale";
    if (runs.size() > 1) r.compare_to = int(st.rows.size()) - 1;
    st.rows.push_back(r);
    progress("dem_stiffness", r);
  }
  st.reference = "the stiffest run, E = 70 GPa x " + fmt(scales.front()) + " (" + std::to_string(runs.front().mean.particles) +
                 " spheres, " + fmt(end) + " s" + (members > 1 ? "; every row the mean of " + std::to_string(members) +
                 " packings, its wall time the ensemble's" : "") + "); runout error relative to the centroid's travel";
  if (st.rows.size() < 2) return st;
  // Where the answer stops changing, per measure: the softest scale down to which every softening
  // stays within 5% of the stiffest run.
  constexpr double kTol = 0.05;
  const std::vector<std::pair<std::string, std::string>> measures = {
      {"err_runout", "runout"}, {"err_static_force", "static barrier load"},
      {"err_arrival", "arrival time at the barrier"}, {"err_peak_force", "peak barrier force (10 ms mean)"}};
  for (const auto& [col, what] : measures) {
    std::size_t stop = 0;
    double worst = 0;
    for (std::size_t k = 1; k < st.rows.size(); ++k) {
      worst = std::max(worst, st.rows[k].get(col));
      if (!(st.rows[k].get(col) <= kTol)) break;
      stop = k;
    }
    if (stop == 0)
      st.findings.push_back(what + ": already x" + fmt(scales[1]) + " differs by " + fmt_percent(st.rows[1].get(col)) +
                            " (> " + fmt_percent(kTol) + ") from x" + fmt(scales.front()) + ".");
    else
      st.findings.push_back(what + ": within " + fmt_percent(kTol) + " of x" + fmt(scales.front()) + " down to x" +
                            fmt(scales[stop]) + " (E = " + fmt(70e9 * scales[stop] / 1e6) + " MPa, x" +
                            fmt(st.rows.front().cost.wall_s / st.rows[stop].cost.wall_s, 2) + " faster; largest difference " +
                            fmt_percent(worst) + ").");
  }
  std::vector<double> s, pk, raw, wall, steps;
  for (const auto& r : st.rows) {
    s.push_back(r.get("young_scale"));
    pk.push_back(r.get("peak_barrier_force_N"));
    raw.push_back(r.get("peak_barrier_force_raw_N"));
    wall.push_back(r.cost.wall_s);
    steps.push_back(r.get("steps"));
  }
  st.findings.push_back("Peak barrier force (10 ms mean) ~ scale^" + fmt(log_log_slope(s, pk), 2) +
                        ", instantaneous peak ~ scale^" + fmt(log_log_slope(s, raw), 2) +
                        " (a single Hertz impact: 0.4; a load carried by enduring contacts: 0). Wall time ~ steps^" +
                        fmt(log_log_slope(steps, wall), 2) + ".");
  if (members > 1) {  // the ensemble scatter: what a single run's peak force is worth
    std::string sds;
    for (std::size_t k = 0; k < runs.size(); ++k)
      sds += (k ? ", " : "") + fmt_percent(runs[k].peak_sd / runs[k].mean.peak_force) + " at x" + fmt(scales[k]);
    std::size_t within = 0;
    for (std::size_t k = 1; k < st.rows.size(); ++k)
      within += st.rows[k].get("err_peak_force") <= 2.0 * st.rows[k].get("err_peak_force_se");
    st.findings.push_back("Peak barrier force of single runs scatters by " + sds + " (standard deviation over " +
                          std::to_string(members) + " packings); " + std::to_string(within) + " of " +
                          std::to_string(st.rows.size() - 1) +
                          " softer scales differ from the stiffest by less than twice the standard error of the difference.");
  }
  return st;
}

}  // namespace accuracy
