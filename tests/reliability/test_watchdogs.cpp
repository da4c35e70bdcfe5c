// Every watchdog trips on a scene built to trip it (issue 20, item 3; README "watchdogs"): through
// `simulate`, exit 3, a message naming where (step, time, cell or particle) and why, the series up
// to the trip and a diagnostic checkpoint of the state at the trip whose step is the message's.
// Covered here: the fluid-cell checks (coupling/fluid_watchdog.hpp: non-finite, lattice speed) and
// the mass drift and the tau clamp on the free surface, the fluid-cell check and the particle overlap on the coupled
// free surface + particles scene. Plain-fluid drift, tau clamp and speed: test_simulate_app.cpp;
// DEM-only overlap: test_resume.cpp. The branches no scene can reach in isolation (non-positive but
// finite density, particle non-finite) are checked on the library below, by injection, and named
// as such.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <regex>

#include "coupling/fluid_watchdog.hpp"
#include "coupling/scene.hpp"
#include "coupling/scene_reader.hpp"
#include "coupling/simulation.hpp"
#include "io/checkpoint.hpp"
#include "simulate_runs.hpp"

using namespace resume_test;

namespace {

// A small water dam break on the free surface (Smagorinsky), 40 x 5 x 20 cells on the 35 degree
// slope (as test_resume.cpp); the flow reaches ~2.5 m/s. `max_velocity` sets dt (u_lb = 0.1 at it).
std::string free_surface_scene(const std::string& end, const std::string& max_velocity, const std::string& interval,
                               const std::string& extra = "") {
  return "[scene]\nname = \"fs_watchdog\"\n[domain]\nsize = [0.8, 0.1, 0.4]\ndx = 0.02\nslope_deg = 35.0\n"
         "[effects]\nfluid = true\nfree_surface = true\nturbulence = \"smagorinsky\"\n"
         "[fluid]\ndensity = 1000.0\nviscosity = 1.0e-3\n[[fluid.liquid]]\nmin = [0.0, 0.0, 0.0]\nmax = [0.3, 0.1, 0.2]\n"
         "[time]\nend = " + end + "\nmax_velocity = " + max_velocity + "\nlattice_velocity = 0.1\n[output]\ninterval = " +
         interval + "\n" + extra;
}

// The miniature coupled slope impact (free surface, Smagorinsky, 300 PSM spheres, breakage, fines).
std::string coupled_scene(const std::string& end) {
  std::string t = slurp(fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/slope_impact_mini.toml");
  replace(t, "end = 1.6", "end = " + end);
  replace(t, "frame_interval = 0.4", "frame_interval = 10.0");
  replace(t, "data/materials/table1.toml", std::string(DEBRIS_SOURCE_DIR) + "/data/materials/table1.toml");
  return t;
}

struct Trip {
  int status = 0;
  std::string log;
  long step = -1;           // from the message
  double value = 0;         // fluid-cell message: the first bad cell's value
  std::string diagnostic;   // diagnostic checkpoint file
};

// Runs `text`; parses the watchdog message and finds the diagnostic checkpoint.
Trip run_to_trip(const fs::path& dir, const std::string& name, const std::string& text) {
  Trip t;
  std::ofstream(dir / (name + ".toml")) << text;
  t.status = run({"--scene", (dir / (name + ".toml")).string(), "--out", out_arg(dir / name), "--no-plots"}, dir / (name + ".log"));
  t.log = slurp(dir / (name + ".log"));
  std::smatch m;
  if (std::regex_search(t.log, m, std::regex("watchdog: step ([0-9]+)"))) t.step = std::stol(m[1]);
  else if (std::regex_search(t.log, m, std::regex("watchdog: t = [^ ]+ s \\(step ([0-9]+)\\)"))) t.step = std::stol(m[1]);
  if (std::regex_search(t.log, m, std::regex("\\) value (\\S+) \\(fill [^)]*\\)\\. Likely"))) t.value = std::strtod(m[1].str().c_str(), nullptr);
  if (fs::exists(dir / name))
    for (const auto& e : fs::directory_iterator(dir / name))
      if (e.path().filename().string().rfind("diagnostic_step_", 0) == 0) t.diagnostic = e.path().string();
  return t;
}

// What every trip must show: exit 3, the message, the series so far, the diagnostic checkpoint of
// the step the message names (holding `dataset`), and no checkpoint left for resuming.
void expect_trip(const Trip& t, const fs::path& out, const std::vector<std::string>& says, const std::string& dataset) {
  EXPECT_EQ(t.status, 3) << t.log;
  EXPECT_NE(t.log.find("simulate: run stopped: watchdog: "), std::string::npos) << t.log;
  for (const auto& s : says) EXPECT_NE(t.log.find(s), std::string::npos) << "'" << s << "' missing in: " << t.log;
  ASSERT_GE(t.step, 0) << t.log;
  EXPECT_FALSE(io::read_column((out / "series.h5").string(), "time").empty());
  ASSERT_FALSE(t.diagnostic.empty()) << t.log;
  EXPECT_EQ(fs::path(t.diagnostic).filename().string(), "diagnostic_step_" + std::to_string(t.step) + ".h5");
  io::CheckpointReader r(t.diagnostic);
  EXPECT_EQ(r.value<std::int64_t>("simulation/steps_done"), t.step);
  EXPECT_GT(r.size(dataset), 0u) << dataset;
  EXPECT_TRUE(io::list_checkpoints((out / "checkpoints").string()).empty()) << "a diagnostic file is not for resuming";
}

}  // namespace

// Lattice speed on the free surface: the scene says the flow stays below 0.6 m/s (dt = 3.3 ms,
// u_lb = 0.1 at 0.6 m/s), the dam break reaches ~2.5 m/s, i.e. u_lb ~ 0.4 > 0.3 within 0.2 s.
TEST(Watchdogs, FreeSurfaceLatticeSpeed) {
  const auto dir = fresh_dir("wd_fs_speed");
  const Trip t = run_to_trip(dir, "speed", free_surface_scene("0.6", "0.6", "0.005"));
  expect_trip(t, dir / "speed", {"liquid/interface cells", "lattice speed > 0.3", "first at cell (", "time.max_velocity"},
              "free_surface/fill");
  EXPECT_TRUE(std::isfinite(t.value) && t.value > 0.3 && t.value < 1.0) << "a speed, not a blow-up: " << t.log;
  fs::remove_all(dir);
}

// Non-finite on the free surface, the physical route: a scene whose max_velocity (0.1 m/s) is 25
// times below the flow's, so dt = 20 ms and gravity alone moves 0.2 lattice units per step; the
// run blows up within the first record interval (10 steps) and the record finds non-finite cells.
TEST(Watchdogs, FreeSurfaceNonFinite) {
  const auto dir = fresh_dir("wd_fs_nan");
  const Trip t = run_to_trip(dir, "nan", free_surface_scene("0.4", "0.1", "0.2"));
  expect_trip(t, dir / "nan", {"liquid/interface cells", "non-finite", "first at cell ("}, "free_surface/fill");
  EXPECT_FALSE(std::isfinite(t.value)) << "the first bad cell holds a non-finite value: " << t.log;
  fs::remove_all(dir);
}

// Mass drift on the free surface: its mass is conserved to round-off (tests/free_surface), so no
// scene leaks; a bound below round-off (1e-18) is the scene built to trip it, as for the plain fluid.
TEST(Watchdogs, FreeSurfaceMassDrift) {
  const auto dir = fresh_dir("wd_fs_drift");
  const Trip t = run_to_trip(dir, "drift", free_surface_scene("0.1", "6.0", "0.005", "[watchdog]\nmax_mass_drift = 1e-18\n"));
  expect_trip(t, dir / "drift", {"the fluid mass drifted by", "max_mass_drift = 1e-18"}, "free_surface/mass");
  fs::remove_all(dir);
}

// Coupled scene, fluid-cell check: the miniature slope impact told the flow stays below 0.4 m/s
// (u_lb = 0.1 there); the released mixture reaches ~1.2 m/s (u_lb 0.3), the first trip at t ~ 0.13 s.
// Tau clamp on the free surface (issue 21): a Bingham dam break whose sheared cells want tau below
// a raised tau_min; the clamp counts come from the free-surface provider's state bytes.
TEST(Watchdogs, FreeSurfaceTauClamp) {
  const auto dir = fresh_dir("watchdog_fs_clamp");
  std::string text = free_surface_scene("0.3", "6.0", "0.005",
                                        "[rheology]\nyield_stress = 5.0\nplastic_viscosity = 0.05\ntau_min = 0.9\n"
                                        "[watchdog]\nmax_clamped_share = 0.05\n");
  replace(text, "turbulence = \"smagorinsky\"\n", "turbulence = \"smagorinsky\"\nrheology = \"bingham\"\n");
  const Trip t = run_to_trip(dir, "clamp", text);
  expect_trip(t, dir / "clamp", {"tau was clamped in", "watchdog.max_clamped_share = 0.05", "rheology.tau_max"}, "free_surface/fill");
}

// Tau clamp on the free surface with the Newtonian fluid and LES (the main job's relaxation): the
// Smagorinsky provider's register form records its state bytes too (issue 21), so a tau_max just
// above the water's tau_0 (0.5000025 here) clamps the sheared cells and the watchdog trips.
TEST(Watchdogs, FreeSurfaceNewtonianLesTauClamp) {
  const auto dir = fresh_dir("watchdog_fs_les_clamp");
  const std::string text = free_surface_scene("0.3", "6.0", "0.005", "[rheology]\ntau_max = 0.5001\n"
                                                                    "[watchdog]\nmax_clamped_share = 0.05\n");
  const Trip t = run_to_trip(dir, "clamp", text);
  expect_trip(t, dir / "clamp", {"tau was clamped in", "watchdog.max_clamped_share = 0.05", "rheology.tau_max"}, "free_surface/fill");
  fs::remove_all(dir);
}

TEST(Watchdogs, CoupledLatticeSpeed) {
  const auto dir = fresh_dir("wd_coupled_speed");
  std::string text = coupled_scene("0.6");
  replace(text, "max_velocity = 4.0", "max_velocity = 0.4");
  const Trip t = run_to_trip(dir, "speed", text);
  expect_trip(t, dir / "speed", {"liquid/interface cells", "lattice speed > 0.3", "first at cell ("}, "dem/particles/x");
  fs::remove_all(dir);
}

// Coupled scene, particle overlap: contacts 1e5 times too soft (young_scale 1e-8) let the spheres
// sink into the bed and each other under the fluid and their weight.
TEST(Watchdogs, CoupledParticleOverlap) {
  const auto dir = fresh_dir("wd_coupled_overlap");
  std::string text = coupled_scene("0.3");
  replace(text, "young_scale = 1e-3", "young_scale = 1e-8");
  const Trip t = run_to_trip(dir, "overlap", text);
  expect_trip(t, dir / "overlap", {"particle id ", "of the radius", "max_overlap = 0.25", "young_scale"}, "free_surface/fill");
  fs::remove_all(dir);
}

// Non-finite in a coupled run, the physical route of FreeSurfaceNonFinite (max_velocity 0.05 m/s:
// dt = 40 ms, records every 0.3 s). The fluid forces go non-finite between two records and with them
// the particle positions; the coupled step must stop before the coverage turns them into cell
// indices (it crashed with SIGSEGV in PsmCouplerOf::build before that check, found by this test).
TEST(Watchdogs, CoupledNonFinite) {
  const auto dir = fresh_dir("wd_coupled_nan");
  std::string text = coupled_scene("0.6");
  replace(text, "max_velocity = 4.0", "max_velocity = 0.05");
  replace(text, "interval = 0.005", "interval = 0.3");
  const Trip t = run_to_trip(dir, "nan", text);
  expect_trip(t, dir / "nan", {"non-finite", "particle id", "before the coverage"}, "dem/particles/x");
  fs::remove_all(dir);
}

// The fluid-cell check's branches one by one (coupling/fluid_watchdog.hpp), on values no scene can
// isolate: a finite non-positive density needs |drho| ~ 1, i.e. an acoustic speed ~ c_s = 0.58 >
// 0.3, so a record in time sees the speed first (and a later one a non-finite field).
TEST(Watchdogs, FluidCellCheckBranches) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  struct Case {
    double rho, s2;
    bool ok;
  };
  for (const Case& c : {Case{1.0, 0.29 * 0.29, true}, Case{1.0, 0.31 * 0.31, false}, Case{-1e-3, 0.0, false}, Case{0.0, 0.0, false},
                        Case{nan, 0.0, false}, Case{1.0, nan, false}, Case{inf, 0.0, false}, Case{1.0, inf, false}}) {
    coupling::FluidCellCheck check;
    EXPECT_EQ(check.ok(c.rho, c.s2, 3, 4, 5), c.ok) << "rho " << c.rho << " s2 " << c.s2;
    if (c.ok) {
      EXPECT_NO_THROW(check.throw_if_bad(7, 0.5, "cells"));
      continue;
    }
    try {
      check.throw_if_bad(7, 0.5, "cells");
      ADD_FAILURE() << "no throw for rho " << c.rho << " s2 " << c.s2;
    } catch (const coupling::WatchdogError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("watchdog: step 7, t = 0.5 s: 1 cells"), std::string::npos) << m;
      EXPECT_NE(m.find("first at cell (3,4,5)"), std::string::npos) << m;
    }
  }
}

// Particle non-finite (coupling/simulation.cpp, record()): a DEM step is refused above the stable
// one at load, and in a coupled run a non-finite particle makes its PSM cells non-finite, which the
// fluid-cell check (run first) reports; so no scene reaches this branch through `simulate`. Checked
// here by injecting a NaN velocity into a DEM-only Simulation (a finding: issue 20 report).
TEST(Watchdogs, ParticleNonFiniteByInjection) {
  std::string t = slurp(fs::path(DEBRIS_SOURCE_DIR) / "data/scenes/granular_collapse.toml");
  replace(t, "n_unbreakable = 3000", "n_unbreakable = 50");
  replace(t, "data/materials/table1.toml", std::string(DEBRIS_SOURCE_DIR) + "/data/materials/table1.toml");
  const auto sc = scene::parse_scene(scene::SceneReader::from_string(t, "injected.toml"));
  coupling::Simulation sim(sc);
  sim.step();
  EXPECT_NO_THROW(sim.record());
  auto& P = const_cast<dem::System*>(sim.dem_system())->particles();
  P.v[17].y = std::numeric_limits<double>::quiet_NaN();
  try {
    sim.record();
    ADD_FAILURE() << "a NaN particle velocity passed the watchdog";
  } catch (const coupling::WatchdogError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("particle id " + std::to_string(P.id[17]) + " has a non-finite position or velocity"), std::string::npos) << m;
    EXPECT_NE(m.find("particles.dt"), std::string::npos) << m;
  }
}
