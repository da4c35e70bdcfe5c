#pragma once
// Measures one setting: wall time (steady clock), peak resident memory (Linux VmHWM, reset through
// /proc/self/clear_refs before the run: proc(5)), OpenMP threads, cores and the load average.
#include <algorithm>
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

// Runs `run` (a deterministic setting) once, and again while the runs so far took less than
// repeat_budget() seconds, at most kMaxRepeats times; returns the last result with the cost of the
// fastest run (on a shared machine the minimum is the least disturbed measurement) and the largest
// memory reading. The budget is 2 s in quick mode (CI) and 20 s in full mode (set by main).
constexpr int kMaxRepeats = 3;
double& repeat_budget();
template <class F>
auto measure(F&& run, Cost& cost) {
  RunMeter first;
  auto result = run();
  cost = first.stop();
  double total = cost.wall_s;
  while (cost.repeats < kMaxRepeats && total < repeat_budget()) {
    RunMeter again;
    result = run();
    const Cost c = again.stop();
    total += c.wall_s;
    ++cost.repeats;
    cost.memory_bytes = std::max(cost.memory_bytes, c.memory_bytes);
    if (c.wall_s < cost.wall_s) {
      cost.wall_s = c.wall_s;
      cost.load_1min = c.load_1min;
    }
  }
  return result;
}

// Large blocks are mapped and unmapped by malloc whatever their history (fixed mmap threshold), so
// a run's arrays return to the system when it ends and the next run's peak memory is its own.
void fix_malloc_threshold();

// One line describing the machine, for the report: cores, threads, CPU model, load averages.
std::string machine_description();

}  // namespace accuracy
