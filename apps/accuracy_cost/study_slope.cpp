// Study 5: the slope impact (seed study, docs/slope_impact.md) against the lattice spacing dx. Each
// setting runs the `slope_impact` executable as a user would (--no-frames --no-plots) and reads its
// summary.json: peak forces (total, solid, fluid; smoothed), the front velocity, depth, Fr and alpha
// at the gauge (first arrivals and bulk), the arrival at the barrier, conservation, the stage times.
// There is no exact answer: each dx is compared with the finest one run.
//   quick: the CI miniature (data/scenes/slope_impact_mini.toml, 1.6 s) at dx = 2, 1 cm;
//   full:  Table 2 case 6 coarse grained x2 at dx = 2, 1 cm to t = 4 s (the paper's Fig. 3 time;
//          the 0.5 cm run is a documented long run, docs/accuracy_cost.md).
// Cost: the child's wall time (steady clock around it) and its peak resident set (RUSAGE_CHILDREN).
#include <omp.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <unistd.h>

#include "run_meter.hpp"
#include "studies.hpp"

namespace accuracy {
namespace {

namespace fs = std::filesystem;

// The number after "key": in a flat JSON object (slope_impact's summary.json); NaN for null/absent.
double json_number(const std::string& text, const std::string& key) {
  const auto at = text.find("\"" + key + "\":");
  if (at == std::string::npos) return kMissing;
  const char* p = text.c_str() + at + key.size() + 3;
  while (*p == ' ') ++p;
  if (std::string(p, 4) == "null") return kMissing;
  return std::strtod(p, nullptr);
}

struct SlopeRun {
  std::string summary;  // summary.json text
  double wall_s = 0, max_rss_bytes = 0;
};

SlopeRun run_slope(const std::string& args, const fs::path& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  const fs::path log = dir.string() + ".log";
  const std::string cmd = std::string(DEBRIS_SLOPE_IMPACT_EXE) + " " + args + " --no-frames --no-plots --out " + dir.string() +
                          " > " + log.string() + " 2>&1";
  const auto t0 = std::chrono::steady_clock::now();
  const int st = std::system(cmd.c_str());
  SlopeRun r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
    throw std::runtime_error("slope study: `" + cmd + "` failed (exit " + std::to_string(WIFEXITED(st) ? WEXITSTATUS(st) : -1) +
                             "); see " + log.string());
  struct rusage ru {};
  getrusage(RUSAGE_CHILDREN, &ru);  // the largest child so far: runs go from coarse to fine
  r.max_rss_bytes = 1024.0 * double(ru.ru_maxrss);
  std::ifstream in(dir / "summary.json");
  std::stringstream ss;
  ss << in.rdbuf();
  r.summary = ss.str();
  if (r.summary.empty()) throw std::runtime_error("slope study: no summary.json in " + dir.string());
  return r;
}

// Columns copied from the summary, and those compared with the finest run.
const char* kCopied[] = {"F_total_max_N", "F_solid_max_N", "F_fluid_max_N", "fluid_share_at_B", "peak_B_time_s",
                         "t_arrival_barrier_s", "v_front_m_s", "h_gauge_m", "Fr", "alpha", "v_bulk_m_s", "Fr_bulk",
                         "alpha_bulk", "front_max_m", "broken_final", "max_mass_error", "steps", "stage_fluid_s",
                         "stage_coverage_s", "stage_fines_s", "stage_dem_s", "stage_forces_s"};
const std::pair<const char*, const char*> kCompared[] = {{"F_total_max_N", "err_F_total"}, {"F_solid_max_N", "err_F_solid"},
                                                         {"F_fluid_max_N", "err_F_fluid"}, {"t_arrival_barrier_s", "err_arrival"},
                                                         {"alpha", "err_alpha"}, {"Fr", "err_Fr"}};

}  // namespace

StudyResult study_slope(Mode mode) {
  const bool full = mode == Mode::full;
  const std::vector<double> dxs = full ? std::vector<double>{0.02, 0.01} : std::vector<double>{0.02, 0.01};
  const std::string src = DEBRIS_SOURCE_DIR;
  const std::string base = full ? "--scene " + src + "/data/scenes/slope_impact.toml --case 6 --grain-scale 2 --end 4"
                                : "--scene " + src + "/data/scenes/slope_impact_mini.toml";
  StudyResult st{"slope",
                 full ? "Slope impact, case 6 (x2 grains), 4 s: lattice spacing against wall time"
                      : "Slope impact miniature, 1.6 s: lattice spacing against wall time",
                 {},
                 {{"err_F_total", "peak total force vs finest"},
                  {"err_F_fluid", "peak fluid force vs finest"},
                  {"err_arrival", "arrival at the barrier vs finest"}},
                 {},
                 ""};
  const fs::path work = fs::temp_directory_path() / ("accuracy_slope_" + std::to_string(::getpid()));
  std::vector<SlopeRun> runs;
  for (double dx : dxs) {
    const SlopeRun r = run_slope(base + " --dx " + fmt(dx), work / ("dx_" + fmt(dx)));
    Row row;
    row.set("dx_m", dx);
    for (const char* k : kCopied) row.set(k, json_number(r.summary, k));
    row.cost.wall_s = r.wall_s;
    row.cost.memory_bytes = r.max_rss_bytes;
    row.cost.threads = omp_get_max_threads();
    row.cost.cores = int(std::thread::hardware_concurrency());
    double l[3] = {0, 0, 0};
    row.cost.load_1min = getloadavg(l, 3) > 0 ? l[0] : 0.0;
    row.setting = "dx = " + fmt(100 * dx) + " cm";
    row.group = "lattice spacing";
    if (!st.rows.empty()) row.compare_to = int(st.rows.size()) - 1;
    st.rows.push_back(row);
    runs.push_back(r);
    progress("slope", row);
  }
  fs::remove_all(work);
  // errors against the finest run (the last)
  const Row& fine = st.rows.back();
  for (auto& row : st.rows)
    for (const auto& [col, err] : kCompared) {
      const double a = row.get(col), b = fine.get(col);
      row.set(err, &row == &fine ? kMissing : (std::isfinite(a) && std::isfinite(b) && b != 0 ? std::fabs(a / b - 1.0) : kMissing));
    }
  st.reference = "the finest run, dx = " + fmt(100 * dxs.back()) + " cm (" + (full ? "case 6 x2, 4 s" : "miniature, 1.6 s") + ")";
  if (st.rows.size() >= 2) {
    const Row &a = st.rows[st.rows.size() - 2], &b = fine;
    st.findings.push_back("Halving dx from " + fmt(100 * a.get("dx_m")) + " to " + fmt(100 * b.get("dx_m")) + " cm costs x" +
                          fmt(b.cost.wall_s / a.cost.wall_s, 2) + " in wall time (x" + fmt(b.get("steps") / a.get("steps"), 2) +
                          " steps, 8x cells) and changes the peak total force by " + fmt_percent(a.get("err_F_total")) +
                          " (fluid " + fmt_percent(a.get("err_F_fluid")) + ", solid " + fmt_percent(a.get("err_F_solid")) +
                          "), the arrival at the barrier by " + fmt_percent(a.get("err_arrival")) + ", alpha by " +
                          fmt_percent(a.get("err_alpha")) + ".");
    std::ostringstream stages;
    for (const Row* r : {&a, &b})
      stages << (r == &a ? "" : "; ") << fmt(100 * r->get("dx_m")) << " cm: fluid " << fmt(r->get("stage_fluid_s"))
             << " s, coverage " << fmt(r->get("stage_coverage_s")) << ", fines " << fmt(r->get("stage_fines_s")) << ", DEM "
             << fmt(r->get("stage_dem_s")) << ", forces " << fmt(r->get("stage_forces_s"));
    st.findings.push_back("Stage times [s] (" + stages.str() + "): fluid x" + fmt(b.get("stage_fluid_s") / a.get("stage_fluid_s"), 2) +
                          ", coverage x" + fmt(b.get("stage_coverage_s") / a.get("stage_coverage_s"), 2) + ", fines x" +
                          fmt(b.get("stage_fines_s") / a.get("stage_fines_s"), 2) + ", DEM x" +
                          fmt(b.get("stage_dem_s") / a.get("stage_dem_s"), 2) + ".");
  }
  return st;
}

}  // namespace accuracy
