#include "apps/frame_export/probe_log.hpp"

#include <algorithm>
#include <cmath>

namespace coupling {

ProbeLog::ProbeLog(const std::string& dir, const Simulation& sim, double probe_interval, RunState& run,
                   const std::vector<std::pair<std::string, std::string>>& attributes)
    : run_(run) {
  const auto cols = sim.probe_columns();
  if (cols.empty()) return;
  every_ = std::max(1L, long(std::llround(probe_interval / sim.units().dt())));
  std::vector<io::TimeSeriesWriter::Column> hc = {{"time", "s", "simulated time"}};
  std::vector<std::string> names, units;
  for (const auto& c : cols) {
    hc.push_back({c.name, c.unit, c.description});
    names.push_back(c.name);
    units.push_back(c.unit);
  }
  columns_ = hc.size();
  if (run_.probe_series.size() % columns_ != 0)
    throw io::IoError(dir + ": the checkpoint's probe rows do not fit this scene's " + std::to_string(cols.size()) + " probe columns");
  auto attrs = attributes;
  attrs.push_back({"probe_interval_s", std::to_string(double(every_) * sim.units().dt())});
  series_ = std::make_unique<io::TimeSeriesWriter>(dir + "/probes.h5", hc, attrs);
  csv_ = io::CsvColumns(dir + "/probes.csv", names, units);
  for (std::size_t k = 0; k < run_.probe_series.size(); k += columns_) {  // a resumed run's rows, as they were
    const std::vector<double> row(run_.probe_series.begin() + long(k), run_.probe_series.begin() + long(k + columns_));
    series_->append(row);
    csv_.row(row[0], std::vector<double>(row.begin() + 1, row.end()));
  }
}

void ProbeLog::sample(const Simulation& sim) {
  if (!enabled()) return;
  std::vector<double> row = {sim.time()};
  const auto v = sim.probe_values();
  row.insert(row.end(), v.begin(), v.end());
  series_->append(row);
  csv_.row(row[0], v);
  run_.probe_series.insert(run_.probe_series.end(), row.begin(), row.end());
}

void ProbeLog::close() {
  if (series_) series_->close();
}

}  // namespace coupling
