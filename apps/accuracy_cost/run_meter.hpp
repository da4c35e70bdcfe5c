#pragma once
// Measures one setting: wall time (steady clock), peak resident memory (Linux VmHWM, reset through
// /proc/self/clear_refs before the run: proc(5)), OpenMP threads, cores and the load average.
#include <chrono>

#include "study_table.hpp"

namespace accuracy {

class RunMeter {
 public:
  RunMeter();          // resets the peak-RSS mark and starts the clock
  Cost stop() const;   // cost of everything since construction

 private:
  std::chrono::steady_clock::time_point start_;
  double rss_before_ = 0;
};

// OpenMP threads for a run of `cells` lattice cells, restored on destruction: one thread below
// kParallelCells (on this shared 2-core machine the fork/join and barrier waits of a small grid
// cost more than its step), all of them above. The threads column of each row records the choice.
constexpr double kParallelCells = 40000;
class ThreadsFor {
 public:
  explicit ThreadsFor(double cells);
  ~ThreadsFor();
  ThreadsFor(const ThreadsFor&) = delete;
  ThreadsFor& operator=(const ThreadsFor&) = delete;

 private:
  int saved_;
};

// One line describing the machine, for the report: cores, threads, CPU model, load averages.
std::string machine_description();

}  // namespace accuracy
