#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "studies.hpp"

namespace accuracy {
namespace {

// One sentence: what going from row `a` to row `b` changes in the main error and in wall time.
std::string trade(const Row& a, const Row& b, const ErrorColumn& e) {
  const double ea = a.get(e.name), eb = b.get(e.name), ta = a.cost.wall_s, tb = b.cost.wall_s;
  std::ostringstream o;
  o << "**" << b.setting << "** instead of **" << a.setting << "**: wall time " << fmt(ta) << " -> " << fmt(tb) << " s (x"
    << fmt(tb / ta, 3) << ")";
  if (!std::isfinite(ea) && std::isfinite(eb)) {  // `a` is the reference run of the error
    o << "; it differs from it by " << fmt(eb) << " (" << e.label << ").";
    return o.str();
  }
  if (!std::isfinite(eb)) {  // `b` is the reference run of the error
    o << "; it is the run the errors are measured against.";
    return o.str();
  }
  if (!(ea > 0) || !(eb > 0)) {
    o << "; " << e.label << " " << fmt(ea) << " -> " << fmt(eb) << ".";
    return o.str();
  }
  o << ", " << e.label << " " << fmt(ea) << " -> " << fmt(eb) << " (x" << fmt(eb / ea, 3) << ")";
  const bool better = eb < ea, dearer = tb > ta;
  if (better && dearer && ea / eb < 1.1)
    o << ": the error has stopped falling; refining further does not pay.";
  else if (better && dearer)
    o << ": each halving of the error costs x" << fmt(std::pow(2.0, std::log(tb / ta) / std::log(ea / eb)), 2) << " in time.";
  else if (better && !dearer)
    o << ": more accurate and not slower.";
  else if (!better && !dearer)
    o << ": saves " << fmt_percent(1.0 - tb / ta) << " of the time for " << fmt_percent(eb / ea - 1.0) << " more error.";
  else
    o << ": slower and not more accurate.";
  return o.str();
}

std::string table(const StudyResult& s) {
  std::ostringstream o;
  o << "| setting | group |";
  for (const auto& e : s.errors) o << ' ' << e.label << " |";
  o << " wall [s] | memory [MB] | threads/cores | load (1 min) |\n|---|---|";
  for (std::size_t k = 0; k < s.errors.size(); ++k) o << "---|";
  o << "---|---|---|---|\n";
  for (const auto& r : s.rows) {
    o << "| " << r.setting << " | " << r.group << " |";
    for (const auto& e : s.errors) o << ' ' << (std::isfinite(r.get(e.name)) ? fmt(r.get(e.name)) : "(reference)") << " |";
    o << ' ' << fmt(r.cost.wall_s) << " | " << fmt(r.cost.memory_bytes / 1e6, 3) << " | " << r.cost.threads << '/' << r.cost.cores
      << " | " << fmt(r.cost.load_1min, 2) << " |\n";
  }
  return o.str();
}

// Absolute errors: the cheapest setting within 10% of the smallest error measured. Errors against a
// reference run of the study (that row has none): the cheapest setting within 5% of it.
// Over the rows of `group` (all rows when empty).
std::string cheapest_near_best(const StudyResult& s, const std::string& group) {
  const auto& e = s.errors.front();
  std::vector<const Row*> rows;
  for (const auto& r : s.rows)
    if (group.empty() || r.group == group) rows.push_back(&r);
  const Row* best = nullptr;
  for (const Row* r : rows)
    if (!std::isfinite(r->get(e.name))) best = r;  // the reference run
  const bool self = best != nullptr;
  if (self) {  // a self-convergence measure: settings of the reference's own group only
    std::vector<const Row*> same;
    for (const Row* r : rows)
      if (r->group == best->group) same.push_back(r);
    rows.swap(same);
  }
  for (const Row* r : rows)
    if (!self && std::isfinite(r->get(e.name)) && (!best || r->get(e.name) < best->get(e.name))) best = r;
  if (!best) return "";
  const double limit = self ? 0.05 : 1.1 * best->get(e.name);
  const Row* cheap = best;
  for (const Row* r : rows)
    if (std::isfinite(r->get(e.name)) && r->get(e.name) <= limit && r->cost.wall_s < cheap->cost.wall_s) cheap = r;
  std::ostringstream o;
  if (!group.empty()) o << group << ": ";
  if (self)
    o << "Reference: " << best->setting << " (" << fmt(best->cost.wall_s) << " s)";
  else
    o << "Smallest " << e.label << ": " << fmt(best->get(e.name)) << " (" << best->setting << ", " << fmt(best->cost.wall_s)
      << " s)";
  const std::string within = self ? "within 5% of it" : "within 10% of it";
  if (cheap != best)
    o << "; " << within << " for less: " << cheap->setting << " (" << fmt(cheap->get(e.name)) << ", " << fmt(cheap->cost.wall_s)
      << " s, x" << fmt(best->cost.wall_s / cheap->cost.wall_s, 2) << " faster).";
  else
    o << "; no cheaper setting comes " << within << ".";
  return o.str();
}

}  // namespace

std::string report_section(const StudyResult& s, Mode mode, const std::string& machine) {
  std::ostringstream o;
  o << "## " << s.title << " (`" << s.name << "`, " << (mode == Mode::full ? "full" : "quick") << ")\n\n";
  o << "Errors against: " << s.reference << ". Table `" << s.name << ".csv`, plot `" << s.name << ".png`.\n";
  o << "Machine: " << machine << ".\n\n";
  o << table(s) << "\n";
  o << "What accuracy costs (" << s.errors.front().label << "):\n\n";
  for (const auto& r : s.rows)
    if (r.compare_to >= 0) o << "- " << trade(s.rows[r.compare_to], r, s.errors.front()) << "\n";
  std::vector<std::string> groups{""};
  if (s.groups_are_cases) {
    groups.clear();
    for (const auto& r : s.rows)
      if (std::find(groups.begin(), groups.end(), r.group) == groups.end()) groups.push_back(r.group);
  }
  for (const auto& g : groups) o << "- " << cheapest_near_best(s, g) << "\n";
  for (const auto& f : s.findings) o << "- " << f << "\n";
  double lo = 1e300, hi = 0;
  for (const auto& r : s.rows) { lo = std::min(lo, r.cost.load_1min); hi = std::max(hi, r.cost.load_1min); }
  int reps_lo = 1 << 30, reps_hi = 0;
  for (const auto& r : s.rows) { reps_lo = std::min(reps_lo, r.cost.repeats); reps_hi = std::max(reps_hi, r.cost.repeats); }
  o << "- Wall times are the fastest of " << reps_lo;
  if (reps_hi > reps_lo) o << '-' << reps_hi;
  o << " identical run(s) per setting on a shared machine (load average " << fmt(lo, 2) << "-" << fmt(hi, 2) << " during the study on "
    << (s.rows.empty() ? 0 : s.rows.front().cost.cores) << " cores): ratios between runs shorter than a second, or taken at "
    << "different loads, are noisy.\n\n";
  return o.str();
}

void write_report(const std::string& dir) {
  namespace fs = std::filesystem;
  std::ofstream out(fs::path(dir) / "report.md");
  out << "# What accuracy costs in time (issue 8)\n\n"
      << "Generated by `accuracy_cost` from the tables in this directory (one section per study run here; "
      << "docs/accuracy_cost.md explains the set-ups). Each plot shows error against wall time, log-log, one labelled point per "
      << "setting; reference runs (error 0 by definition) sit on the bottom axis.\n\n";
  for (const auto& st : all_studies()) {
    std::ifstream in(fs::path(dir) / (st.name + ".md"));
    if (in) out << in.rdbuf();
  }
}

}  // namespace accuracy
