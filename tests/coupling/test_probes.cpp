// Probes ([[probe]], issue 25 item 3) through the Simulation: a resting column of water under the
// free surface (slope 0). The level gauge reads the column height h; a pressure probe at depth
// h - z reads rho g (h - z), with the atmosphere at 0; a velocity probe reads 0 at rest. Bad probe
// entries are refused naming the key and the entry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "apps/frame_export/probe_log.hpp"
#include "coupling/scene.hpp"
#include "coupling/simulation.hpp"
#include "io/time_series.hpp"

namespace {

std::string column_scene(const std::string& probes, const std::string& effects = "") {
  return "[scene]\nname = \"column\"\n[domain]\nsize = [0.1, 0.04, 0.2]\ndx = 0.01\nslope_deg = 0.0\n"
         "[effects]\nfluid = true\nfree_surface = true\nturbulence = \"smagorinsky\"\n" + effects +
         "[fluid]\ndensity = 1000.0\nviscosity = 1.0e-3\n[[fluid.liquid]]\nmin = [0.0, 0.0, 0.0]\nmax = [0.1, 0.04, 0.12]\n"
         "[time]\nend = 1.0\nmax_velocity = 2.0\nlattice_velocity = 0.05\n" + probes;
}

scene::Scene parse(const std::string& text) { return scene::parse_scene(scene::SceneReader::from_string(text, "probes.toml")); }

const std::string kProbes =
    "[[probe]]\nname = \"gauge\"\nkind = \"level\"\nposition = [0.055, 0.025, 0.0]\n"
    "[[probe]]\nname = \"deep\"\nkind = \"pressure\"\nposition = [0.055, 0.025, 0.035]\n"
    "[[probe]]\nname = \"mid\"\nkind = \"pressure\"\nposition = [0.055, 0.025, 0.085]\n"
    "[[probe]]\nname = \"air\"\nkind = \"pressure\"\nposition = [0.055, 0.025, 0.165]\n"
    "[[probe]]\nname = \"u\"\nkind = \"velocity\"\nposition = [0.055, 0.025, 0.065]\n"
    "[[probe]]\nname = \"wall\"\nkind = \"pressure\"\nposition = [0.005, 0.02, 0.1]\npatch = [0.0, 0.04, 0.2]\n"
    "[[probe]]\nname = \"bed\"\nkind = \"pressure\"\nposition = [0.05, 0.02, 0.005]\npatch = [0.1, 0.04, 0.0]\n";

}  // namespace

TEST(Probes, RestingColumnReadsItsLevelHydrostaticPressureAndNoVelocity) {
  coupling::Simulation sim(parse(column_scene(kProbes)));
  const auto cols = sim.probe_columns();
  ASSERT_EQ(cols.size(), 9u);  // level, three pressures, three velocity components, two patches
  EXPECT_EQ(cols[0].name, "probe_gauge_level");
  EXPECT_EQ(cols[0].unit, "m");
  EXPECT_EQ(cols[1].name, "probe_deep_p");
  EXPECT_EQ(cols[1].unit, "Pa");
  EXPECT_EQ(cols[4].name, "probe_u_ux");
  const double h = 0.12, rho = 1000.0, g = 9.81, dx = 0.01, p_bed = rho * g * h;
  const auto r0 = sim.record();  // the start: hydrostatic (coupling/free_surface_run_impl.hpp)
  EXPECT_NEAR(r0.probes[0], h, 1e-9);
  EXPECT_NEAR(r0.probes[1], rho * g * (h - 0.035), 1e-3 * p_bed);
  // Over 0.2-1 s: the mean of each probe, and the largest departures. The column is not quiescent:
  // a surface sloshing mode (period ~0.3 s, a tank 0.1 m long: the first gravity mode, 0.36 s)
  // of about 0.3 cell holds the pressure at 8.5 cells depth within +-4% (measured, session 18).
  double mean[9] = {}, dev_level = 0, umax = 0;
  int n = 0;
  const long every = 20;
  while (sim.steps_done() < sim.total_steps()) {
    sim.step();
    if (sim.steps_done() % every || sim.time() < 0.2) continue;
    const auto r = sim.record();
    for (int k = 0; k < 9; ++k) mean[k] += r.probes[std::size_t(k)];
    dev_level = std::max(dev_level, std::fabs(r.probes[0] - h));
    umax = std::max(umax, std::sqrt(r.probes[4] * r.probes[4] + r.probes[5] * r.probes[5] + r.probes[6] * r.probes[6]));
    EXPECT_EQ(r.probes[3], 0.0);  // a gas cell: the atmosphere
    ++n;
  }
  for (double& m : mean) m /= n;
  std::printf("[probes] over %d records: level %.6f m (h = %.3f, largest departure %.2f dx); p(z=0.035) %.2f Pa (rho g d = %.2f); "
              "p(z=0.085) %.2f Pa (%.2f); |u| <= %.2e m/s\n",
              n, mean[0], h, dev_level / dx, mean[1], rho * g * (h - 0.035), mean[2], rho * g * (h - 0.085), umax);
  EXPECT_NEAR(mean[0], h, 0.05 * dx);  // the water is all there, on average level
  EXPECT_LT(dev_level, 0.5 * dx);
  // hydrostatics: the time means to 1% of the bed pressure (a probe that read the lattice density
  // without the rho_ref c_s^2 scale, or the absolute pressure, would be off by orders)
  EXPECT_NEAR(mean[1], rho * g * (h - 0.035), 0.01 * p_bed);
  EXPECT_NEAR(mean[2], rho * g * (h - 0.085), 0.01 * p_bed);
  EXPECT_LT(umax, 5e-3);  // at rest but for the sloshing (its velocity amplitude ~1e-3 m/s)
  // Patches: the side wall's whole height (0.2 m, the water 0.12 m of it) carries the mean pressure
  // rho g h^2 / (2 H); the bed's layer of cells rho g (h - dx/2).
  const double H = 0.2;
  std::printf("[probes] wall patch %.2f Pa (rho g h^2/(2H) = %.2f); bed patch %.2f Pa (%.2f)\n", mean[7], rho * g * h * h / (2 * H),
              mean[8], rho * g * (h - 0.5 * dx));
  EXPECT_NEAR(mean[7], rho * g * h * h / (2 * H), 0.01 * p_bed);
  EXPECT_NEAR(mean[8], rho * g * (h - 0.5 * dx), 0.01 * p_bed);
}

TEST(Probes, BadEntriesAreRefusedNamingTheKey) {
  auto refused = [&](const std::string& probes, const std::string& says, const std::string& effects = "") {
    try {
      parse(column_scene(probes, effects));
      ADD_FAILURE() << "accepted: " << probes;
    } catch (const scene::SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("probes.toml"), std::string::npos) << e.what();
    }
  };
  refused("[[probe]]\nname = \"a b\"\nkind = \"level\"\nposition = [0.05, 0.02, 0.0]\n", "probe[0].name");
  refused("[[probe]]\nname = \"a\"\nkind = \"level\"\nposition = [0.05, 0.02, 0.0]\n"
          "[[probe]]\nname = \"a\"\nkind = \"pressure\"\nposition = [0.05, 0.02, 0.05]\n",
          "used by another probe");
  refused("[[probe]]\nname = \"a\"\nkind = \"depth\"\nposition = [0.05, 0.02, 0.0]\n", "probe[0].kind");
  refused("[[probe]]\nname = \"a\"\nkind = \"pressure\"\nposition = [0.05, 0.02, 0.25]\n", "outside the domain");
  refused("[[probe]]\nname = \"a\"\nkind = \"fines\"\nposition = [0.05, 0.02, 0.05]\n", "needs effects.fines");
  refused("[[probe]]\nname = \"a\"\nkind = \"pressure\"\nposition = [0.05, 0.02, 0.05]\nheight = 1.0\n", "probe[0].height");
  refused("[[probe]]\nname = \"a\"\nkind = \"pressure\"\n", "probe[0].position");
  refused("[[probe]]\nname = \"a\"\nkind = \"level\"\nposition = [0.05, 0.02, 0.0]\npatch = [0.1, 0.1, 0.0]\n", "probe[0].patch");
  refused("[[probe]]\nname = \"a\"\nkind = \"pressure\"\nposition = [0.05, 0.02, 0.05]\npatch = [-0.1, 0.1, 0.0]\n",
          "probe[0].patch");
  refused("[output]\nprobe_interval = 0.01\n", "output.probe_interval");  // nothing to sample
  refused("[output]\nprobe_interval = -0.01\n[[probe]]\nname = \"a\"\nkind = \"level\"\nposition = [0.05, 0.02, 0.0]\n",
          "output.probe_interval");
}

// The probes' own clock (output.probe_interval, apps/frame_export/probe_log.hpp): probes.h5 and probes.csv
// get a row at t = 0 and every probe_interval (in whole steps), with the values the Simulation
// gives at those steps; the series' record interval is another clock. 0.4 s of the column at
// probe_interval 0.01 s: 41 rows.
TEST(Probes, TheProbeLogSamplesOnItsOwnClockIntoProbesH5AndCsv) {
  const std::string text = column_scene("[output]\ninterval = 0.1\nprobe_interval = 0.01\n" + kProbes);
  const auto sc = parse(text);
  EXPECT_DOUBLE_EQ(sc.output.probe_interval, 0.01);
  EXPECT_DOUBLE_EQ(parse(column_scene(kProbes)).output.probe_interval, parse(column_scene(kProbes)).output.interval);
  coupling::Simulation sim(sc);
  const auto dir = std::filesystem::temp_directory_path() / ("debris_probe_log_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  coupling::RunState run;
  std::vector<std::vector<double>> expected;  // time and values, taken independently at the same steps
  {
    coupling::ProbeLog log(dir.string(), sim, sc.output.probe_interval, run, {{"scene", "column"}});
    ASSERT_TRUE(log.enabled());
    const long every = log.every();
    EXPECT_EQ(every, std::lround(0.01 / sim.units().dt()));
    log.sample(sim);
    auto take = [&] {
      std::vector<double> row = {sim.time()};
      const auto v = sim.record().probes;
      row.insert(row.end(), v.begin(), v.end());
      expected.push_back(row);
    };
    take();
    while (sim.time() < 0.4 - 1e-9) {
      sim.step();
      log.after_step(sim);
      if (sim.steps_done() % every == 0) take();
    }
    log.close();
  }
  ASSERT_EQ(expected.size(), 41u);
  const auto t = io::read_column((dir / "probes.h5").string(), "time");
  const auto deep = io::read_column((dir / "probes.h5").string(), "probe_deep_p");
  ASSERT_EQ(t.size(), expected.size());
  ASSERT_EQ(deep.size(), expected.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_EQ(t[k], expected[k][0]);
    EXPECT_EQ(deep[k], expected[k][2]);  // time, gauge level, deep pressure, ...
  }
  EXPECT_NEAR(t[1] - t[0], 0.01, 0.5 * sim.units().dt());
  EXPECT_EQ(run.probe_series.size(), expected.size() * (1 + sim.probe_columns().size()));
  std::ifstream csv(dir / "probes.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("time [s],probe_gauge_level [m],probe_deep_p [Pa]", 0), 0u) << header;
  std::size_t lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, expected.size());
  std::filesystem::remove_all(dir);
}
