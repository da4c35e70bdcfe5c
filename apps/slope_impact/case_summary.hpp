#pragma once
// The summary of one slope-impact case (DESIGN 10; seed Eq. 5-6): peaks A, B, C of the smoothed
// total barrier force, the largest total / solid / fluid forces, the front velocity v and flow
// depth h at the gauge, Fr, P_max, alpha beside Cui et al. (2015), mobility and fines figures.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "case_run.hpp"

namespace slope {

struct CaseSummary {
  std::string label;
  int case_id = 0;
  double smoothing = 0;                                   // s, width of the centred moving average
  double dx = 0, young_scale = 1, grain_scale = 1;        // resolution the case ran at (m, -, -)
  double a_t = 0, a_f = 0, b_t = 0, b_f = 0;              // peaks A and B: time [s], force [N]
  std::optional<double> c_t, c_f;                         // peak C, when there is one
  double f_total_max = 0, f_solid_max = 0, f_fluid_max = 0;  // N, smoothed
  double fluid_share_at_b = 0;                            // F_fluid / F_total at peak B
  std::optional<double> t_arrival_gauge, t_arrival_barrier;  // s
  std::optional<double> v_front;                          // m/s at the gauge
  double h_gauge = 0;                                     // m, at arrival
  double bulk_density = 0;                                // kg/m^3
  // Eq. 5-6 from one event, the front's impact: P_max from the surge, the largest smoothed total
  // force within `surge_window` s of the front's arrival at the barrier (analysis::surge_peak)
  double surge_window = 0.5;
  std::optional<double> surge_t, surge_f, surge_fs, surge_ff;  // s, N (total, solid, fluid at the surge)
  double p_max = 0, alpha = 0, froude = 0, alpha_cui = 0;
  double alpha_max_load = 0;                              // Eq. 5 with the run's largest load instead
  // the deposit's load: the smoothed forces averaged over the last 0.5 s of the run
  double quasi_static_f = 0, quasi_static_fs = 0, quasi_static_ff = 0;  // N
  // The same from the bulk's front (90th percentile of particle x) instead of the first arrivals
  std::optional<double> t_arrival_gauge_bulk, v_bulk;     // s, m/s
  double h_gauge_bulk = 0, p_max_bulk = 0, alpha_bulk = 0, froude_bulk = 0, alpha_cui_bulk = 0;
  double front_max = 0;                                   // m (runout; the barrier stops it)
  double front_bulk_final = 0;                            // m, the bulk's front at the end (mobility)
  double broken_final = 0, particles_initial = 0;
  double fines_volume_final = 0, fines_mean_v_final = 0;  // m^3, - (in the cells holding fines)
  double v_fines_global = 0;                              // V_fines / (V_fines + V_water)
  double v_fines_as_table2 = 0;                           // V_fines / (V_fines + pore water of the solids' box)
  double v_fines_table2 = 0;                              // the paper's value, when a Table 2 case
  double max_mass_error = 0, max_volume_error = 0;        // conservation over the run
  double wall_time = 0;
  long steps = 0;
  double stage_coverage = 0, stage_fluid = 0, stage_forces = 0, stage_dem = 0, stage_fines = 0;
};

CaseSummary summarize(const CaseSeries& s, int case_id, double v_fines_table2, double smoothing_width,
                      double surge_window = 0.5);

// The summary's figures as (name, value) pairs, in the order of summary.csv (NaN where absent).
using SummaryFields = std::vector<std::pair<std::string, double>>;
SummaryFields summary_fields(const CaseSummary& c);
// The shortest decimal that reads back as v (std::to_chars): summaries round-trip exactly.
std::string shortest_decimal(double v);

// Writes DIR/summary.json, DIR/summary.csv (one row) and DIR/forces_smoothed.h5.
void write_summary(const std::string& dir, const CaseSummary& c, const CaseSeries& s);

}  // namespace slope
