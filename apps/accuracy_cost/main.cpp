// accuracy_cost --study NAME|all [--quick|--full] --out DIR [--no-plot]
// Runs the studies of issue 8 on this machine (docs/accuracy_cost.md): per study DIR/NAME.csv (one
// row per setting: parameters, error measures, wall time, memory, threads, cores, load), DIR/NAME.png
// (error against wall time, log-log, through plot_accuracy_cost.py and /usr/bin/python3), DIR/NAME.md
// (its generated report section) and DIR/report.md (the sections of every study found in DIR).
// Bad command-line input: a message and exit 2, nothing written.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "report.hpp"
#include "run_meter.hpp"
#include "studies.hpp"

namespace accuracy {

const std::vector<StudyEntry>& all_studies() {
  static const std::vector<StudyEntry> s = {{"dam_break", study_dam_break}, {"bingham", study_bingham},
                                            {"drag", study_drag},           {"dem_stiffness", study_dem_stiffness},
                                            {"mach", study_mach},           {"subcycling", study_subcycling},
                                            {"slope", study_slope}};
  return s;
}

void progress(const std::string& study, const Row& row) {
  std::fprintf(stderr, "[%s] %-28s wall %8.2f s  memory %7.1f MB  load %.2f\n", study.c_str(), row.setting.c_str(), row.cost.wall_s,
               row.cost.memory_bytes / 1e6, row.cost.load_1min);
}

namespace {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Draws DIR/NAME.png from DIR/NAME.csv; false (with a warning) when the plotter fails.
bool plot(const StudyResult& s, const std::filesystem::path& dir) {
  std::string cols, labels;
  for (const auto& e : s.errors) {
    cols += (cols.empty() ? "" : ",") + e.name;
    labels += " --label " + shell_quote(e.label);
  }
  const std::string cmd = "MPLBACKEND=Agg /usr/bin/python3 " +
                          shell_quote(std::string(DEBRIS_SOURCE_DIR) + "/apps/accuracy_cost/plot_accuracy_cost.py") +
                          " --csv " + shell_quote((dir / (s.name + ".csv")).string()) + " --png " +
                          shell_quote((dir / (s.name + ".png")).string()) + " --errors " + shell_quote(cols) + labels +
                          " --title " + shell_quote(s.title);
  if (std::system(cmd.c_str()) == 0) return true;
  std::cerr << "accuracy_cost: warning: the plot of " << s.name << " failed (" << cmd << ")\n";
  return false;
}

}  // namespace
}  // namespace accuracy

int main(int argc, char** argv) {
  using namespace accuracy;
  CLI::App app{"What accuracy costs in time: error against wall time per setting (issue 8, docs/accuracy_cost.md)"};
  std::string study, out;
  bool quick = false, full = false, no_plot = false;
  std::string names = "all";
  for (const auto& s : all_studies()) names += ", " + s.name;
  app.add_option("--study", study, "study to run: " + names)->required();
  auto* q = app.add_flag("--quick", quick, "the CI subset (default)");
  app.add_flag("--full", full, "every setting of the study (minutes to an hour)")->excludes(q);
  app.add_option("--out", out, "output directory (created; existing files of the same study are replaced)")->required();
  app.add_flag("--no-plot", no_plot, "skip the PNG plots");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "accuracy_cost: " << e.what() << "\n" << app.help();
    return 2;
  }
  std::vector<StudyEntry> chosen;
  for (const auto& s : all_studies())
    if (study == "all" || study == s.name) chosen.push_back(s);
  if (chosen.empty()) {
    std::cerr << "accuracy_cost: unknown study '" << study << "'; accepted: " << names << "\n";
    return 2;
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(out) && !fs::is_directory(out)) {
    std::cerr << "accuracy_cost: --out " << out << " exists and is not a directory\n";
    return 2;
  }
  fs::create_directories(out, ec);
  if (ec) {
    std::cerr << "accuracy_cost: cannot create " << out << ": " << ec.message() << "\n";
    return 2;
  }
  const Mode mode = full ? Mode::full : Mode::quick;
  fix_malloc_threshold();
  repeat_budget() = mode == Mode::full ? 20.0 : 2.0;
  int failures = 0;
  for (const auto& s : chosen) {
    try {
      const StudyResult r = s.run(mode);
      write_csv(r, (fs::path(out) / (s.name + ".csv")).string());
      std::ofstream(fs::path(out) / (s.name + ".md")) << report_section(r, mode, machine_description());
      if (!no_plot && !plot(r, out)) ++failures;
      write_report(out);
      std::cerr << "accuracy_cost: " << s.name << " -> " << (fs::path(out) / (s.name + ".csv")).string() << "\n";
    } catch (const std::exception& e) {
      std::cerr << "accuracy_cost: study " << s.name << " failed: " << e.what() << "\n";
      ++failures;
    }
  }
  return failures ? 1 : 0;
}
