#pragma once
// The table one study produces: one row per setting, named numeric columns, the cost of the run
// (wall time, memory, threads, cores, machine load) and what the generated report compares.
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace accuracy {

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();  // written as an empty CSV cell

enum class Mode { quick, full };

// Cost of one run, measured by RunMeter (run_meter.hpp).
struct Cost {
  double wall_s = 0;            // steady clock around the whole setting (set-up included); the
                                // fastest of `repeats` identical runs (measure() in run_meter.hpp)
  int repeats = 1;
  double memory_bytes = 0;      // peak resident set during the run minus the resident set before it
  int threads = 1;              // OpenMP threads the run was allowed
  int cores = 1;                // hardware threads of the machine
  double load_1min = 0;         // load average when the run ended (shared machine: wall times are noisy)
};

struct Row {
  std::string setting;          // label of the setting (one point on the plot)
  std::string group;            // settings compared along one axis (resolution, precision, ...)
  std::vector<std::pair<std::string, double>> values;  // parameters and error measures, in column order
  Cost cost;
  int compare_to = -1;          // index of the row the report compares this one with (-1: none)
  void set(const std::string& name, double v);
  double get(const std::string& name) const;  // kMissing when absent
};

// A column plotted against wall time (log-log) and used by the report.
struct ErrorColumn {
  std::string name, label;
};

struct StudyResult {
  std::string name, title;
  std::vector<Row> rows;
  std::vector<ErrorColumn> errors;    // first one: the main measure of the study
  std::vector<std::string> findings;  // sentences computed from the numbers by the study
  std::string reference;              // what the errors are measured against
  bool groups_are_cases = false;      // groups are different flows (compare settings within a group only)
};

// The settings of a mode: the CI subset or the whole study.
template <class T>
std::vector<T> by_mode(Mode mode, std::vector<T> quick, std::vector<T> full) {
  return mode == Mode::full ? full : quick;
}

// Writes DIR/NAME.csv: setting, group, the value columns (union over rows, first-seen order),
// wall_s, repeats, memory_bytes, threads, cores, load_1min.
void write_csv(const StudyResult& s, const std::string& path);

// Least-squares slope of log(y) against log(x) over the pairs where both are positive and finite.
double log_log_slope(const std::vector<double>& x, const std::vector<double>& y);

// Short number formats for the report and the findings.
std::string fmt(double v, int significant = 3);
std::string fmt_percent(double fraction);

}  // namespace accuracy
