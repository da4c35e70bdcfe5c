#pragma once
// What a checkpoint holds besides the solvers (issue 9; docs/reliability.md): the scene as loaded,
// the time series so far and the output counters of the run loop, so that `simulate --resume DIR`
// rebuilds the Simulation from the checkpoint alone and writes the same outputs as a run that was
// never stopped. Archive-agnostic (io/state_archive.hpp); the file is io/checkpoint.hpp's.
#include <cstdint>
#include <string>
#include <vector>

#include "coupling/simulation.hpp"
#include "io/state_archive.hpp"

namespace coupling {

struct RunState {
  std::string scene_text, scene_file;   // the scene file's text and (absolute) path at the start
  std::vector<std::string> columns;     // time-series column names
  std::vector<double> series;           // rows recorded so far, row-major (rows x columns)
  long particle_frames = 0, vdb_frames = 0;       // frames written so far
  double next_particle_frame = 0, next_vdb_frame = 0;  // s, simulated
  double next_checkpoint = 0;           // s, simulated (scene checkpoint.interval)
  double wall_time = 0;                 // s of wall-clock time spent before this checkpoint
  std::vector<double> app;              // the app's own loop state (slope_impact: the last record's time and impulse)
  std::vector<double> probe_series;     // the [[probe]] rows so far (coupling/probe_log.hpp), row-major
  std::size_t rows() const { return columns.empty() ? 0 : series.size() / columns.size(); }
};

void save_run(io::StateWriter& w, const Simulation& sim, const RunState& run);
// Reads the run part only (the scene is needed to build the Simulation that restore_run fills).
RunState read_run(const io::StateReader& r);
// Restores the solvers; SimulationError if the checkpoint does not fit the scene's Simulation.
void restore_run(const io::StateReader& r, Simulation& sim);

// When the next checkpoint is due, on the simulated clock and/or the wall clock.
class CheckpointClock {
 public:
  CheckpointClock(const scene::CheckpointOptions& o, double next_time, double wall_now)
      : o_(o), next_(next_time > 0 ? next_time : o.interval), last_wall_(wall_now) {}
  bool due(double t, double wall) const {
    return (o_.interval > 0 && t + 1e-12 >= next_) || (o_.wall_interval > 0 && wall - last_wall_ >= o_.wall_interval);
  }
  void written(double t, double wall) {
    while (o_.interval > 0 && next_ <= t + 1e-12) next_ += o_.interval;
    last_wall_ = wall;
  }
  double next_time() const { return next_; }

 private:
  scene::CheckpointOptions o_;
  double next_, last_wall_;
};

}  // namespace coupling
