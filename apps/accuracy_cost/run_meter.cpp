#include "run_meter.hpp"

#include <malloc.h>
#include <omp.h>

#include <cstdlib>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace accuracy {
namespace {

// A "Name:   value kB" line of /proc/self/status, in bytes (0 if absent).
double status_bytes(const std::string& key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ":", 0) == 0) return 1024.0 * std::atof(line.c_str() + key.size() + 1);
  return 0.0;
}

double load_average() {
  double l[3] = {0, 0, 0};
  return getloadavg(l, 3) > 0 ? l[0] : 0.0;
}

}  // namespace

double& repeat_budget() {
  static double seconds = 2.0;
  return seconds;
}

void fix_malloc_threshold() { mallopt(M_MMAP_THRESHOLD, 256 * 1024); }

RunMeter::RunMeter() {
  malloc_trim(0);                                 // what earlier runs freed goes back to the system
  std::ofstream("/proc/self/clear_refs") << "5";  // resets VmHWM to the current RSS
  rss_before_ = status_bytes("VmRSS");
  start_ = std::chrono::steady_clock::now();
}

Cost RunMeter::stop() const {
  Cost c;
  c.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double peak = status_bytes("VmHWM");
  c.memory_bytes = peak > rss_before_ ? peak - rss_before_ : 0.0;
  c.threads = omp_get_max_threads();
  c.cores = int(std::thread::hardware_concurrency());
  c.load_1min = load_average();
  return c;
}

ThreadsFor::ThreadsFor(double cells) : saved_(omp_get_max_threads()) {
  if (cells < kParallelCells) omp_set_num_threads(1);
}
ThreadsFor::~ThreadsFor() { omp_set_num_threads(saved_); }

std::string machine_description() {
  std::string model = "unknown CPU";
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  double l[3] = {0, 0, 0};
  getloadavg(l, 3);
  std::ostringstream o;
  o.precision(2);
  o << std::fixed << std::thread::hardware_concurrency() << " hardware threads (" << model << "), " << omp_get_max_threads()
    << " OpenMP threads; load average " << l[0] << ", " << l[1] << ", " << l[2] << " (1, 5, 15 min)";
  const std::time_t now = std::time(nullptr);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  o << "; " << when;
  return o.str();
}

}  // namespace accuracy
