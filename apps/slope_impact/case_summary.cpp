#include "case_summary.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "coupling/analysis/impact_analysis.hpp"
#include "io/output_dir.hpp"
#include "io/time_series.hpp"

namespace slope {

namespace {

double max_of(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

}  // namespace

std::string shortest_decimal(double v) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

// (name, value) pairs in a fixed order: the one list both the CSV and the JSON are written from.
SummaryFields summary_fields(const CaseSummary& c) {
  const double nan = std::nan("");
  return {{"case", double(c.case_id)},
          {"smoothing_s", c.smoothing},
          {"peak_A_time_s", c.a_t},
          {"peak_A_force_N", c.a_f},
          {"peak_B_time_s", c.b_t},
          {"peak_B_force_N", c.b_f},
          {"peak_C_time_s", c.c_t.value_or(nan)},
          {"peak_C_force_N", c.c_f.value_or(nan)},
          {"F_total_max_N", c.f_total_max},
          {"F_solid_max_N", c.f_solid_max},
          {"F_fluid_max_N", c.f_fluid_max},
          {"fluid_share_at_B", c.fluid_share_at_b},
          {"t_arrival_gauge_s", c.t_arrival_gauge.value_or(nan)},
          {"t_arrival_barrier_s", c.t_arrival_barrier.value_or(nan)},
          {"v_front_m_s", c.v_front.value_or(nan)},
          {"h_gauge_m", c.h_gauge},
          {"bulk_density_kg_m3", c.bulk_density},
          {"Fr", c.froude},
          {"surge_window_s", c.surge_window},
          {"surge_time_s", c.surge_t.value_or(nan)},
          {"surge_force_N", c.surge_f.value_or(nan)},
          {"surge_solid_N", c.surge_fs.value_or(nan)},
          {"surge_fluid_N", c.surge_ff.value_or(nan)},
          {"P_max_Pa", c.p_max},
          {"alpha", c.alpha},
          {"alpha_cui_5.3Fr^-1.5", c.alpha_cui},
          {"alpha_max_load", c.alpha_max_load},
          {"quasi_static_force_N", c.quasi_static_f},
          {"quasi_static_solid_N", c.quasi_static_fs},
          {"quasi_static_fluid_N", c.quasi_static_ff},
          {"t_arrival_gauge_bulk_s", c.t_arrival_gauge_bulk.value_or(nan)},
          {"v_bulk_m_s", c.v_bulk.value_or(nan)},
          {"h_gauge_bulk_m", c.h_gauge_bulk},
          {"Fr_bulk", c.froude_bulk},
          {"P_max_bulk_Pa", c.p_max_bulk},
          {"alpha_bulk", c.alpha_bulk},
          {"alpha_cui_bulk", c.alpha_cui_bulk},
          {"front_max_m", c.front_max},
          {"front_bulk_final_m", c.front_bulk_final},
          {"dx_m", c.dx},
          {"young_scale", c.young_scale},
          {"grain_scale", c.grain_scale},
          {"particles_initial", c.particles_initial},
          {"broken_final", c.broken_final},
          {"fines_volume_final_m3", c.fines_volume_final},
          {"fines_mean_v_final", c.fines_mean_v_final},
          {"v_fines_global_final", c.v_fines_global},
          {"v_fines_as_table2", c.v_fines_as_table2},
          {"v_fines_table2", c.v_fines_table2},
          {"max_mass_error", c.max_mass_error},
          {"max_solid_fines_volume_error", c.max_volume_error},
          {"wall_time_s", c.wall_time},
          {"steps", double(c.steps)},
          {"stage_coverage_s", c.stage_coverage},
          {"stage_fluid_s", c.stage_fluid},
          {"stage_forces_s", c.stage_forces},
          {"stage_dem_s", c.stage_dem},
          {"stage_fines_s", c.stage_fines}};
}

namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  return shortest_decimal(v);
}

std::string csv_header(const CaseSummary& c) {
  std::string h = "label";
  for (const auto& [k, v] : summary_fields(c)) h += "," + k;
  return h + "\n";
}

std::string csv_row(const CaseSummary& c) {
  std::string r(1, '"');  // built by appends (GCC 12 warns falsely on a literal + string chain here)
  r.append(c.label).push_back('"');
  for (const auto& [k, v] : summary_fields(c)) {
    r.push_back(',');
    if (std::isfinite(v)) r.append(num(v));
  }
  r.push_back('\n');
  return r;
}

std::string json_object(const CaseSummary& c, const std::string& indent) {
  std::string j = indent + "{\"label\": \"" + c.label + "\"";
  for (const auto& [k, v] : summary_fields(c)) j += ",\n" + indent + " \"" + k + "\": " + num(v);
  return j + "}";
}

}  // namespace

CaseSummary summarize(const CaseSeries& s, int case_id, double v_table2, double width, double surge_window) {
  CaseSummary c;
  c.surge_window = surge_window;
  c.label = s.case_label;
  c.case_id = case_id;
  c.smoothing = width;
  c.v_fines_table2 = v_table2;
  c.wall_time = s.wall_time;
  c.steps = s.steps;
  c.bulk_density = s.bulk_density;
  c.stage_coverage = s.stages.coverage;
  c.stage_fluid = s.stages.fluid;
  c.stage_forces = s.stages.forces;
  c.stage_dem = s.stages.dem;
  c.stage_fines = s.stages.fines;
  if (s.t.size() < 3) return c;
  const double dt = s.t[1] - s.t[0];
  // The moving average is whole only where its window fits in the run: peaks, maxima, the surge and
  // the deposit load are taken there. Near the ends the window shrinks to the raw samples, whose
  // noise made end spikes the run's maxima (2 cm ensembles, session 13).
  auto [lo, hi] = analysis::whole_window_range(s.t, width);
  if (hi < lo + 3) { lo = 0; hi = s.t.size(); }  // too short to trim: every sample
  auto inner = [&](const std::vector<double>& y) {
    return std::vector<double>(y.begin() + std::ptrdiff_t(lo), y.begin() + std::ptrdiff_t(hi));
  };
  const auto tf = inner(s.t);
  const auto ft = inner(analysis::moving_average(s.f_total, dt, width));
  const auto fs = inner(analysis::moving_average(s.f_solid, dt, width));
  const auto ff = inner(analysis::moving_average(s.f_fluid, dt, width));
  const auto pk = analysis::impact_peaks(tf, ft);
  c.a_t = pk.A.time; c.a_f = pk.A.value;
  c.b_t = pk.B.time; c.b_f = pk.B.value;
  if (pk.C) { c.c_t = pk.C->time; c.c_f = pk.C->value; }
  c.f_total_max = max_of(ft);
  c.f_solid_max = max_of(fs);
  c.f_fluid_max = max_of(ff);
  c.fluid_share_at_b = ft[pk.B.index] != 0.0 ? ff[pk.B.index] / ft[pk.B.index] : 0.0;
  c.t_arrival_gauge = analysis::first_crossing(s.t, s.front, s.gauge_x);
  c.t_arrival_barrier = analysis::first_crossing(s.t, s.front, s.barrier_x - 0.05);
  c.v_front = analysis::front_velocity(s.t, s.front, s.gauge_x, 0.05);
  if (c.t_arrival_gauge) c.h_gauge = analysis::depth_at_arrival(s.t, s.depth, *c.t_arrival_gauge, 0.1);
  if (c.t_arrival_barrier)
    if (const auto sp = analysis::surge_peak(tf, ft, *c.t_arrival_barrier, surge_window)) {
      c.surge_t = sp->time;
      c.surge_f = sp->value;
      c.surge_fs = fs[sp->index];
      c.surge_ff = ff[sp->index];
    }
  if (c.v_front && c.h_gauge > 0.0 && c.surge_f) {
    const auto ic = analysis::impact_coefficient(*c.surge_f, s.width, c.h_gauge, s.bulk_density, *c.v_front, s.gravity, s.slope_rad);
    c.p_max = ic.p_max;
    c.alpha = ic.alpha;
    c.froude = ic.froude;
    c.alpha_cui = ic.alpha_cui;
    c.alpha_max_load = analysis::impact_coefficient(c.f_total_max, s.width, c.h_gauge, s.bulk_density, *c.v_front, s.gravity,
                                                    s.slope_rad).alpha;
  }
  c.quasi_static_f = analysis::tail_mean(tf, ft, 0.5).value_or(0.0);
  c.quasi_static_fs = analysis::tail_mean(tf, fs, 0.5).value_or(0.0);
  c.quasi_static_ff = analysis::tail_mean(tf, ff, 0.5).value_or(0.0);
  // the bulk's front (docs/slope_impact.md: v and h of Eq. 5-6 from the body of the mixture)
  c.t_arrival_gauge_bulk = analysis::first_crossing(s.t, s.front_bulk, s.gauge_x);
  c.v_bulk = analysis::front_velocity(s.t, s.front_bulk, s.gauge_x, 0.05);
  if (c.t_arrival_gauge_bulk) c.h_gauge_bulk = analysis::depth_at_arrival(s.t, s.depth, *c.t_arrival_gauge_bulk, 0.1);
  // its surge: the largest load within surge_window of the bulk's arrival at the barrier
  const auto t_bulk_barrier = analysis::first_crossing(s.t, s.front_bulk, s.barrier_x - 0.05);
  const auto bulk_surge = t_bulk_barrier ? analysis::surge_peak(tf, ft, *t_bulk_barrier, surge_window) : std::nullopt;
  if (c.v_bulk && *c.v_bulk > 0.0 && c.h_gauge_bulk > 0.0 && bulk_surge) {
    const auto ic = analysis::impact_coefficient(bulk_surge->value, s.width, c.h_gauge_bulk, s.bulk_density, *c.v_bulk,
                                                 s.gravity, s.slope_rad);
    c.p_max_bulk = ic.p_max;
    c.alpha_bulk = ic.alpha;
    c.froude_bulk = ic.froude;
    c.alpha_cui_bulk = ic.alpha_cui;
  }
  c.front_max = max_of(s.front);
  c.front_bulk_final = s.front_bulk.empty() ? 0.0 : s.front_bulk.back();
  c.particles_initial = s.particles.front();
  c.broken_final = s.broken.back();
  c.fines_volume_final = s.fines_volume.back();
  c.fines_mean_v_final = s.fines_mean_v.back();
  const double vf = s.broken_volume.back();
  c.v_fines_global = vf + s.water_volume > 0 ? vf / (vf + s.water_volume) : 0.0;
  c.v_fines_as_table2 = vf + s.pore_water > 0 ? vf / (vf + s.pore_water) : 0.0;
  const double vol0 = s.solid_volume.front() + s.broken_volume.front();
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    c.max_mass_error = std::max(c.max_mass_error, std::fabs(s.mass_error[k]));
    if (vol0 > 0) c.max_volume_error = std::max(c.max_volume_error, std::fabs(s.solid_volume[k] + s.broken_volume[k] - vol0) / vol0);
  }
  return c;
}

void write_summary(const std::string& dir, const CaseSummary& c, const CaseSeries& s) {
  io::write_text_atomically(dir + "/summary.json", json_object(c, "") + "\n");
  io::write_text_atomically(dir + "/summary.csv", csv_header(c) + csv_row(c));
  if (s.t.size() < 2) return;
  const double dt = s.t[1] - s.t[0];
  io::write_arrays_atomically(dir + "/forces_smoothed.h5",
                              {{"time", "s", s.t},
                               {"force_total", "N", analysis::moving_average(s.f_total, dt, c.smoothing)},
                               {"force_solid", "N", analysis::moving_average(s.f_solid, dt, c.smoothing)},
                               {"force_fluid", "N", analysis::moving_average(s.f_fluid, dt, c.smoothing)}},
                              {{"smoothing", "centred moving average of " + num(c.smoothing) + " s"}});
}

}  // namespace slope
