// The quick mode of each accuracy_cost study, run through the app as a user would
// (apps/accuracy_cost, docs/accuracy_cost.md): the CSV has one row per setting, the plot and the
// report exist, and the error falls where theory says it must:
//   dam break   front error against Martin & Moyce falls from a/dx = 8 to 16 (docs/free_surface.md);
//   Bingham     L2 error falls with the cells across the channel;
//   drag        |K/K_ZH - 1| falls with the sphere diameter in cells;
//   mach        the u_lb = 0.1 run is closer to the u_lb = 0.05 one than the u_lb = 0.2 run;
//   subcycling  the rebound and the peak bed force with 4 DEM sub-steps are closer to the 16 sub-step
//               run than with 1;
//   slope       the miniature slope impact at dx = 2 and 1 cm (no exact answer): twice the steps,
//               fluid mass conserved, and the finer run's water reaches the barrier early (a 0.2 m
//               column released on 35 degrees, 0.6 m upstream: ballistic ~0.45 s).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using Table = std::vector<std::map<std::string, std::string>>;

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) out.emplace_back();
    else out.back() += c;
  }
  return out;
}

Table read_csv(const fs::path& p) {
  std::ifstream in(p);
  Table t;
  std::string line;
  if (!std::getline(in, line)) return t;
  const auto head = split_csv_line(line);
  while (std::getline(in, line)) {
    const auto cells = split_csv_line(line);
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < head.size() && k < cells.size(); ++k) row[head[k]] = cells[k];
    t.push_back(row);
  }
  return t;
}

double num(const std::map<std::string, std::string>& row, const std::string& col) {
  const auto it = row.find(col);
  return it == row.end() || it->second.empty() ? NAN : std::atof(it->second.c_str());
}

int run_app(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string(ACCURACY_COST_EXE) + " " + args + " > " + log.string() + " 2>&1";
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// Runs one quick study into a fresh directory and returns its table (checks the common outputs).
Table quick_study(const std::string& name, std::size_t rows) {
  const fs::path dir = fs::temp_directory_path() / ("accuracy_cost_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int rc = run_app("--study " + name + " --quick --out " + (dir / "out").string(), dir / "log.txt");
  std::ifstream log(dir / "log.txt");
  std::stringstream text;
  text << log.rdbuf();
  EXPECT_EQ(rc, 0) << text.str();
  const fs::path out = dir / "out";
  EXPECT_TRUE(fs::exists(out / (name + ".png"))) << "plot missing";
  EXPECT_TRUE(fs::exists(out / "report.md"));
  std::ifstream rep(out / "report.md");
  std::stringstream r;
  r << rep.rdbuf();
  EXPECT_NE(r.str().find("`" + name + "`"), std::string::npos) << "report has no section for " << name;
  const Table t = read_csv(out / (name + ".csv"));
  EXPECT_EQ(t.size(), rows) << text.str();
  for (const auto& row : t) {
    EXPECT_GT(num(row, "wall_s"), 0.0);
    EXPECT_GE(num(row, "memory_bytes"), 0.0);
    EXPECT_GE(num(row, "threads"), 1.0);
    EXPECT_GE(num(row, "cores"), 1.0);
  }
  std::printf("%s", text.str().c_str());
  return t;
}

}  // namespace

TEST(AccuracyCostQuick, DamBreakFrontErrorFallsWithResolution) {
  const auto t = quick_study("dam_break", 4);  // a/dx 8, 16; float; BGK
  ASSERT_EQ(t.size(), 4u);
  EXPECT_LT(num(t[1], "err_front_ref"), num(t[0], "err_front_ref"));
  EXPECT_LT(num(t[1], "err_front_ref"), 0.35);
  EXPECT_GT(num(t[0], "err_front_self"), 0.0);  // vs the a/dx = 16 run
  for (const auto& row : t) {
    EXPECT_EQ(num(row, "finite"), 1.0) << row.at("setting");
    EXPECT_LT(num(row, "mass_drift"), 1e-8) << row.at("setting");
    EXPECT_LT(num(row, "err_front_ref"), 0.5) << row.at("setting");
  }
}

TEST(AccuracyCostQuick, BinghamErrorFallsWithCellsAcross) {
  const auto t = quick_study("bingham", 3);  // H = 8, 16, 32
  ASSERT_EQ(t.size(), 3u);
  for (std::size_t k = 1; k < t.size(); ++k) EXPECT_LT(num(t[k], "err_l2"), num(t[k - 1], "err_l2")) << t[k].at("setting");
  EXPECT_LT(num(t[2], "err_l2"), 2e-2);
  for (const auto& row : t) EXPECT_EQ(num(row, "clamped_cells"), 0.0);
}

TEST(AccuracyCostQuick, DragErrorFallsWithSphereDiameter) {
  const auto t = quick_study("drag", 3);  // d = 4, 6, 8 cells at phi = 0.064
  ASSERT_EQ(t.size(), 3u);
  for (std::size_t k = 1; k < t.size(); ++k) EXPECT_LT(num(t[k], "err_abs"), num(t[k - 1], "err_abs")) << t[k].at("setting");
  EXPECT_LT(num(t[2], "err_abs"), 0.05);  // docs/psm.md: -2.1% at d ~ 8
  for (const auto& row : t) EXPECT_NEAR(num(row, "force_balance"), 1.0, 1e-3);
}

TEST(AccuracyCostQuick, DemStiffnessTableAndBarrierLoads) {
  const auto t = quick_study("dem_stiffness", 2);  // scale 1e-3 (reference), 1e-4
  ASSERT_EQ(t.size(), 2u);
  for (const auto& row : t) {
    EXPECT_GT(num(row, "peak_barrier_force_N"), 0.0);
    EXPECT_TRUE(std::isfinite(num(row, "arrival_time_s"))) << "the front never reached the barrier";
    EXPECT_GT(num(row, "runout_centroid_m"), 0.25);  // moved down the channel from the release box
  }
  EXPECT_TRUE(std::isfinite(num(t[1], "err_peak_force")));
  EXPECT_GT(num(t[0], "dt_s"), 0.0);
  EXPECT_GT(num(t[1], "dt_s"), num(t[0], "dt_s"));  // softer contacts: larger DEM step
}

TEST(AccuracyCostQuick, MachDifferenceFallsWithLatticeVelocity) {
  const auto t = quick_study("mach", 3);  // u_lb = 0.2, 0.1, 0.05 (reference)
  ASSERT_EQ(t.size(), 3u);
  EXPECT_LT(num(t[1], "err_front_self"), num(t[0], "err_front_self"));
  EXPECT_LT(num(t[2], "steps"), 2.5 * num(t[1], "steps"));
  EXPECT_GT(num(t[2], "steps"), 1.5 * num(t[1], "steps"));  // dt ~ u_lb: twice the steps
}

TEST(AccuracyCostQuick, SubcyclingPeakForceConverges) {
  const auto t = quick_study("subcycling", 3);  // n = 1, 4, 16 (reference)
  ASSERT_EQ(t.size(), 3u);
  EXPECT_LT(num(t[1], "err_peak_force"), num(t[0], "err_peak_force"));  // the contact resolved by more DEM steps
  EXPECT_LT(num(t[1], "err_rebound"), num(t[0], "err_rebound"));
  for (const auto& row : t) EXPECT_GT(num(row, "impact_speed_m_s"), 0.0) << "no contact with the bed";
}

TEST(AccuracyCostQuick, SlopeImpactTableAgainstLatticeSpacing) {
  const auto t = quick_study("slope", 2);  // dx = 2 cm, 1 cm (reference)
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(num(t[1], "steps"), 2.0 * num(t[0], "steps"));  // dt ~ dx at a fixed lattice velocity
  for (const auto& row : t) {
    EXPECT_LT(std::fabs(num(row, "max_mass_error")), 1e-10);
    EXPECT_GT(num(row, "stage_dem_s"), 0.0);
    EXPECT_GT(num(row, "broken_final"), 0.0);  // breakage is on in the miniature
  }
  EXPECT_GT(num(t[1], "F_total_max_N"), 0.0);
  EXPECT_LT(num(t[1], "t_arrival_barrier_s"), 1.0);
  EXPECT_TRUE(std::isfinite(num(t[0], "err_Fr")));
}

TEST(AccuracyCostCli, BadInputIsExitTwoAndWritesNothing) {
  const fs::path dir = fs::temp_directory_path() / "accuracy_cost_test_cli";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto out = (dir / "out").string();
  EXPECT_EQ(run_app("--study nope --out " + out, dir / "log1"), 2);
  EXPECT_EQ(run_app("--study drag --quick --full --out " + out, dir / "log2"), 2);
  EXPECT_EQ(run_app("--study drag", dir / "log3"), 2);
  EXPECT_EQ(run_app("--study drag --out " + out + " --bogus", dir / "log4"), 2);
  EXPECT_FALSE(fs::exists(out));
  std::ifstream l1(dir / "log1");
  std::stringstream m;
  m << l1.rdbuf();
  EXPECT_NE(m.str().find("unknown study 'nope'"), std::string::npos) << m.str();
  fs::remove_all(dir);
}
