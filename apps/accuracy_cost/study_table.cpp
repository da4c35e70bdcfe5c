#include "study_table.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace accuracy {

void Row::set(const std::string& name, double v) {
  for (auto& [k, x] : values)
    if (k == name) { x = v; return; }
  values.emplace_back(name, v);
}

double Row::get(const std::string& name) const {
  for (const auto& [k, x] : values)
    if (k == name) return x;
  return kMissing;
}

namespace {
std::string csv_number(double v) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof b, "%.8g", v);
  return b;
}
std::string csv_text(const std::string& s) {
  return s.find_first_of(",\"") == std::string::npos ? s : "\"" + s + "\"";
}
}  // namespace

void write_csv(const StudyResult& s, const std::string& path) {
  std::vector<std::string> cols;
  for (const auto& r : s.rows)
    for (const auto& kv : r.values)
      if (std::find(cols.begin(), cols.end(), kv.first) == cols.end()) cols.push_back(kv.first);
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "setting,group";
  for (const auto& c : cols) out << ',' << c;
  out << ",wall_s,repeats,memory_bytes,threads,cores,load_1min\n";
  for (const auto& r : s.rows) {
    out << csv_text(r.setting) << ',' << csv_text(r.group);
    for (const auto& c : cols) out << ',' << csv_number(r.get(c));
    out << ',' << csv_number(r.cost.wall_s) << ',' << r.cost.repeats << ',' << csv_number(r.cost.memory_bytes) << ',' << r.cost.threads << ','
        << r.cost.cores << ',' << csv_number(r.cost.load_1min) << '\n';
  }
  if (!out) throw std::runtime_error("write failed: " + path);
}

double log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t k = 0; k < x.size() && k < y.size(); ++k) {
    if (!(x[k] > 0 && y[k] > 0 && std::isfinite(x[k]) && std::isfinite(y[k]))) continue;
    const double a = std::log(x[k]), b = std::log(y[k]);
    sx += a; sy += b; sxx += a * a; sxy += a * b;
    ++n;
  }
  if (n < 2 || n * sxx - sx * sx <= 0) return kMissing;
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

std::string fmt(double v, int significant) {
  if (!std::isfinite(v)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", significant, v);
  return b;
}

std::string fmt_percent(double fraction) {
  if (!std::isfinite(fraction)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%.3g%%", 100.0 * fraction);
  return b;
}

}  // namespace accuracy
