#pragma once
// The load average (1, 5, 15 min) the benchmarks print beside their figures: on a shared machine
// only ratios measured in one run compare.
#include <fstream>
#include <string>

inline std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return f ? a + " " + b + " " + c : std::string("unknown");
}
