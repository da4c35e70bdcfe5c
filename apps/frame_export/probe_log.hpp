#pragma once
// The [[probe]] gauges on their own clock (scene output.probe_interval; issue 25 item 3): a row
// every probe_interval of simulated time (rounded to whole fluid steps) into DIR/probes.h5 (time,
// then a column per probe quantity, each with its unit) and DIR/probes.csv. The rows also go into
// RunState::probe_series, so a resumed run rewrites both files as they were and continues them.
// The series' probe_* columns are the same probes at the record interval.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "coupling/checkpoint.hpp"
#include "coupling/simulation.hpp"
#include "io/csv_columns.hpp"
#include "io/time_series.hpp"

namespace coupling {

class ProbeLog {
 public:
  // Nothing is opened when the scene has no probe. Otherwise truncates and re-fills the two files
  // from run.probe_series (empty for a new run).
  ProbeLog(const std::string& dir, const Simulation& sim, double probe_interval, RunState& run,
           const std::vector<std::pair<std::string, std::string>>& attributes);
  bool enabled() const { return series_ != nullptr; }
  long every() const { return every_; }
  // A row now (the run's start, or its end).
  void sample(const Simulation& sim);
  // After a step: a row when the step is on the probe clock or is the run's last.
  void after_step(const Simulation& sim) {
    if (enabled() && (sim.steps_done() % every_ == 0 || sim.steps_done() == sim.total_steps())) sample(sim);
  }
  void close();

 private:
  std::unique_ptr<io::TimeSeriesWriter> series_;
  io::CsvColumns csv_;
  RunState& run_;
  long every_ = 1;
  std::size_t columns_ = 0;
};

}  // namespace coupling
