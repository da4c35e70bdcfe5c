// Dam break against Martin & Moyce (1952): convergence with resolution (front Z, Table 2; residual
// height H at the back wall, Table 6, and why its one-column measure grows with resolution), the
// invariants over a whole run, and the hard case (real viscosity of water, the surge hitting the
// far wall).
//
// Every run here is the Martin & Moyce case (a = 0.05715 m, n^2 = 2) with water at its real
// viscosity (1e-3 Pa s, so tau - 1/2 = 2e-5 ... 2e-4 over the resolutions) on TRT + Smagorinsky
// (C_s = 0.17), a thin periodic span, no-slip walls, u_lb = 0.1 at 2 m/s (acoustic scaling).
//
// Gate delay: the experiment's gate takes a finite time to clear the column, the simulation
// releases it instantly. We do NOT fit a delay: we use the published shift of the Lethe dam-break
// example (simulated T + 0.175 compared with the measured T, noted in the reference CSV header),
// i.e. Z_sim(T_exp - 0.175) is compared with Z_exp(T_exp). The unshifted errors are printed too.
#include <gtest/gtest.h>

#include <cstdlib>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "lbm/free_surface/dam_break.hpp"

using namespace lbm;
using namespace lbm::fs;

namespace {
const std::string kFront = std::string(DEBRIS_SOURCE_DIR) + "/data/reference/martin_moyce_1952_front.csv";
const std::string kHeight = std::string(DEBRIS_SOURCE_DIR) + "/data/reference/martin_moyce_1952_height.csv";
constexpr double kGateDelayT = 0.175;

std::vector<std::array<double, 2>> front_curve(const DamBreakResult& r) {
  std::vector<std::array<double, 2>> c;
  for (const auto& s : r.samples) c.push_back({s.T, s.Z});
  return c;
}
std::vector<std::array<double, 2>> height_curve(const DamBreakResult& r) {
  std::vector<std::array<double, 2>> c;
  for (const auto& s : r.samples) c.push_back({s.tau, s.H});
  return c;
}

DamBreakSetup case_at(double cells_per_a) {
  DamBreakSetup s;
  s.cells_per_a = cells_per_a;
  s.length = 5 * s.a;
  s.height = 2.5 * s.a;
  s.span_cells = 1;
  s.end_T = 3.2;
  s.sample_dT = 0.02;
  return s;
}

// Residual height H over the band of columns within `width` [m] of the back wall (at least one
// column), from a frame: the same measure at every resolution, unlike the library's H (the one
// column next to the wall, dx/2 from it).
double band_height(const ActiveCells& a, const DamBreakSetup& s, double width) {
  const int nb = std::max(1, int(std::lround(width / a.dx)));
  int ny = 0;
  for (const auto& c : a.ijk) ny = std::max(ny, c[1] + 1);
  double h = 0.0;
  for (std::size_t k = 0; k < a.ijk.size(); ++k)
    if (a.ijk[k][0] < nb) h += a.fill[k];
  return h / (double(ny) * nb) * a.dx / (s.n2 * s.a);
}

void expect_invariants(const DamBreakResult& r, const char* what) {
  EXPECT_TRUE(r.finite) << what;
  EXPECT_LT(r.max_mass_drift, 1e-10) << what;
  EXPECT_EQ(r.max_liquid_touching_gas, 0u) << what;
  EXPECT_GE(r.min_fill, 0.0) << what;
  EXPECT_LE(r.max_fill, 1.0) << what;
}
}  // namespace

TEST(DamBreak, ConvergesToMartinMoyce) {
  const auto ref = read_reference(kFront, "MM_table2", "T", "Z");
  const auto refh = read_reference(kHeight, "MM_table6", "tau", "H");
  const std::vector<double> res = {8, 16, 32, 64};
  std::vector<DamBreakResult> runs;
  std::vector<std::vector<std::array<double, 2>>> bands;  // (tau, H) over the a/8 next to the back wall
  for (double n : res) {
    DamBreakSetup s = case_at(n);
    s.frame_dT = s.sample_dT;
    bands.emplace_back();
    runs.push_back(run_dam_break(s, {}, [&](const DamBreakSample& m, const ActiveCells& a) {
      bands.back().push_back({m.tau, band_height(a, s, s.a / 8)});
    }));
    expect_invariants(runs.back(), "convergence run");
  }
  const auto fine = front_curve(runs.back());
  std::vector<double> err_ref, err_fine, err_h;
  std::printf("  a/dx   RMS(Z) vs MM (T<=3, gate delay %.3f)   unshifted   RMS(H) vs MM   RMS(Z) vs finest   wall s\n", kGateDelayT);
  for (std::size_t k = 0; k < res.size(); ++k) {
    const auto fc = front_curve(runs[k]);
    err_ref.push_back(rms_error(fc, ref, 3.0, kGateDelayT));
    const double unshifted = rms_error(fc, ref, 3.0, 0.0);
    const double eh = rms_error(height_curve(runs[k]), refh, 3.0 / std::sqrt(2.0), kGateDelayT / std::sqrt(2.0));
    err_h.push_back(eh);
    err_fine.push_back(k + 1 < res.size() ? rms_difference(fc, fine, 0.2, 3.0, 0.02) : 0.0);
    std::printf("  %4g   %.4f                                 %.4f      %.4f         %.4f             %.2f\n", res[k], err_ref[k], unshifted, eh,
                err_fine[k], runs[k].wall_seconds);
  }
  // Residual height H at the back wall against Martin & Moyce Table 6 (tau <= 2.12, 9 points), with
  // the same gate delay; the signed errors H_sim - H_MM per reference point, shifted and unshifted.
  auto h_at = [](const std::vector<std::array<double, 2>>& c, double x) {
    for (std::size_t i = 1; i < c.size(); ++i)
      if (c[i - 1][0] <= x && c[i][0] >= x) return c[i - 1][1] + (c[i][1] - c[i - 1][1]) * (x - c[i - 1][0]) / (c[i][0] - c[i - 1][0]);
    return double(NAN);
  };
  for (std::size_t k = 0; k < res.size(); ++k) {
    const auto c = height_curve(runs[k]);
    for (double shift : {kGateDelayT / std::sqrt(2.0), 0.0}) {
      std::printf("  a/dx %2g, %s H_sim - H_MM:", res[k], shift > 0 ? "shifted  " : "unshifted");
      for (const auto& r : refh)
        if (r[0] <= 3.0 / std::sqrt(2.0)) std::printf(" %+.3f@%.2f", h_at(c, r[0] - shift) - r[1], r[0]);
      std::printf("  RMS %.4f\n", rms_error(c, refh, 3.0 / std::sqrt(2.0), shift));
    }
  }
  // The simulated column stands higher than the experiment's at every point (drains more slowly),
  // increasingly so with time. The reference gives no scatter (2-digit values, +-0.005), so the
  // bound is the measured value with a margin: RMS(H) 0.075, 0.080, 0.083, 0.091 at a/dx = 8 .. 64,
  // bound 0.11; a column that kept its height (H = 1 throughout) scores 0.31.
  for (std::size_t k = 0; k < res.size(); ++k) EXPECT_LT(err_h[k], 0.11) << "RMS(H) at a/dx = " << res[k];
  // Why RMS(H) grows with resolution: the library's H is the fill of the ONE column next to the
  // back wall, whose width dx shrinks with resolution (a/8 .. a/64) towards the liquid held back by
  // the no-slip wall (boundary layer sqrt(nu t) ~ 0.4 mm at t = 0.15 s, against dx = 0.9 mm at
  // a/dx = 64). Measured over a fixed band of a/8 next to the wall instead, the error falls with
  // resolution (0.075, 0.070, 0.053, 0.041; unshifted 0.049, 0.039, 0.021, 0.011): the growth is
  // the measure's, not the collapse's. Asserted: the band error falls at each refinement, and the
  // finest is within 0.06 (measured 0.041; margin 0.02, above the 0.012 gained from a/dx = 32 to 64).
  std::vector<double> err_band;
  for (std::size_t k = 0; k < res.size(); ++k) {
    err_band.push_back(rms_error(bands[k], refh, 3.0 / std::sqrt(2.0), kGateDelayT / std::sqrt(2.0)));
    std::printf("  a/dx %2g  RMS(H) over the a/8 next to the back wall %.4f (one column: %.4f)\n", res[k], err_band[k], err_h[k]);
  }
  for (std::size_t k = 1; k < res.size(); ++k) EXPECT_LT(err_band[k], err_band[k - 1]) << "a/dx = " << res[k];
  EXPECT_LT(err_band.back(), 0.06);
  // Error against the experiment falls with resolution, the finest is within 0.15.
  for (std::size_t k = 1; k < res.size(); ++k) EXPECT_LT(err_ref[k], err_ref[k - 1]) << "a/dx = " << res[k];
  EXPECT_LT(err_ref.back(), 0.15);
  // Self-convergence against the finest run: least-squares slope of log e over log dx.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const int m = int(res.size()) - 1;
  for (int k = 0; k < m; ++k) {
    const double x = std::log(1.0 / res[k]), y = std::log(err_fine[k]);
    sx += x; sy += y; sxx += x * x; sxy += x * y;
  }
  const double order = (m * sxy - sx * sy) / (m * sxx - sx * sx);
  std::printf("  self-convergence order (vs a/dx = %g): %.2f\n", res.back(), order);
  EXPECT_GE(order, 0.8);
  ::testing::Test::RecordProperty("order", std::to_string(order));
}

// Hard case: real viscosity of water at the finest CI resolution of the invariant runs, with a
// short tank so that the surge hits the far wall, runs up and falls back (T up to 8).
TEST(DamBreak, RealViscosityHittingFarWallStaysSane) {
  DamBreakSetup s = case_at(32);
  s.length = 3 * s.a;
  s.span_cells = 2;
  s.end_T = 8.0;
  s.sample_dT = 0.05;
  const auto r = run_dam_break(s);
  std::printf("  %s\n", r.summary().c_str());
  expect_invariants(r, "hard case");
  EXPECT_LT(r.stability.tau - 0.5, 1e-4);  // really water: tau - 1/2 ~ 1e-4 at this resolution
  // The front reached the far wall.
  double zmax = 0, umax = 0;
  for (const auto& m : r.samples) { zmax = std::max(zmax, m.Z); umax = std::max(umax, m.max_speed); }
  EXPECT_NEAR(zmax, 3.0, 0.05);
  // Bounded velocities: the run-up jet at the far wall is the fastest flow (several times the free-fall
  // speed sqrt(2 g 2a) = 1.5 m/s); it must stay below the lattice limit u_lb = 0.3 (6 m/s here).
  const auto uc = dam_break_units(s);
  EXPECT_LT(uc.velocity_to_lattice(umax), 0.3);
  std::printf("  max speed %.2f m/s (u_lb %.3f)\n", umax, uc.velocity_to_lattice(umax));
}

// Single precision populations keep the mass (summed in double) over a whole dam break too.
TEST(DamBreak, FloatKeepsMassAndInvariants) {
  DamBreakSetup s = case_at(16);
  s.single_precision = true;
  const auto r = run_dam_break(s);
  EXPECT_LT(r.max_mass_drift, 1e-9);
  EXPECT_EQ(r.max_liquid_touching_gas, 0u);
  const auto ref = read_reference(kFront, "MM_table2", "T", "Z");
  EXPECT_LT(rms_error(front_curve(r), ref, 3.0, kGateDelayT), 0.35);
}


// Free-slip bed (issue 23; docs/free_surface_front_diagnosis.md): the coarse front's lag is mostly
// the drag of the no-slip bounce-back bed under an unresolved boundary layer (the eddy viscosity at
// the wall). With the bed reflecting specularly the shifted error against Table 2 falls from 0.305 /
// 0.160 (no-slip, measured) to 0.153 / 0.091 at a/dx = 16 / 32, still falling with resolution, mass
// kept to round-off. Bounds: the measured values + 0.02 (the noise floor of one-cell events at the
// tip, measured across variants that should not matter), and below the no-slip run of the same
// resolution by at least 0.05.
TEST(DamBreak, FreeSlipBedRemovesMostOfTheCoarseLag) {
  const auto ref = read_reference(kFront, "MM_table2", "T", "Z");
  double last = 1e9;
  for (const auto& [n, bound] : {std::pair{16, 0.175}, std::pair{32, 0.11}}) {
    DamBreakSetup s = case_at(n);
    s.span_cells = 2;  // as the shipped scene and the diagnosis
    const double no_slip = rms_error(front_curve(run_dam_break(s)), ref, 3.0, kGateDelayT);
    s.free_slip_bed = true;
    const auto r = run_dam_break(s);
    const double slip = rms_error(front_curve(r), ref, 3.0, kGateDelayT);
    std::printf("[free-slip bed] a/dx = %d: RMS(Z) shifted %.4f (no-slip %.4f), unshifted %.4f\n", n, slip, no_slip,
                rms_error(front_curve(r), ref, 3.0, 0.0));
    EXPECT_LT(slip, bound);
    EXPECT_LT(slip, no_slip - 0.05);
    EXPECT_LT(slip, last);
    last = slip;
    EXPECT_LT(r.max_mass_drift, 1e-12);
    EXPECT_EQ(r.max_liquid_touching_gas, 0u);
    EXPECT_GE(r.samples.back().T, 3.0) << "the run must reach the end of the comparison window";
  }
}

// Ritter (1892): a dam of depth h0 breaking onto a dry, frictionless bed sends its front out at
// 2 sqrt(g h0) in the shallow-water (hydrostatic, inviscid) limit, dZ/dT = 2 in Martin & Moyce's
// units for any n. The engine's front on a free-slip bed (water, LES; a tank 12 a long so that the
// front runs free until T = 6) over T in [5, 6]: below Ritter, since the front of a full
// (non-hydrostatic) flow is still accelerating there and the lattice's tip is a cell thick and
// fills before it advances (docs/free_surface_front_diagnosis.md); rising with resolution.
// Measured (session 24): 0.68, 0.80, 0.85 of Ritter at a/dx 16, 32, 64 (deficit 0.32, 0.20, 0.15;
// 64 is not run here). Bounds: at most Ritter, the resolution's order kept (16 below 32), and the
// deficit at 32 within 0.28 (the measured 0.20 and the step to 16, 0.12, as margin: the coarse run
// would fail it).
TEST(DamBreak, FrontOnAFreeSlipBedApproachesRitterWithResolution) {
  std::vector<double> v;
  for (const int n : {16, 32}) {
    DamBreakSetup s = case_at(n);
    s.span_cells = 2;
    s.length = 12 * s.a;
    s.end_T = 6.05;
    s.free_slip_bed = true;
    const auto r = run_dam_break(s);
    const auto c = front_curve(r);
    auto Z = [&](double T) {
      for (std::size_t k = 1; k < c.size(); ++k)
        if (c[k][0] >= T) return c[k - 1][1] + (c[k][1] - c[k - 1][1]) * (T - c[k - 1][0]) / (c[k][0] - c[k - 1][0]);
      ADD_FAILURE() << "the run ends before T = " << T;
      return 0.0;
    };
    v.push_back((Z(6.0) - Z(5.0)) / 2.0);  // over Ritter's dZ/dT = 2
    std::printf("[Ritter] a/dx = %d: front speed over T in [5, 6] = %.3f of 2 sqrt(g h0) (Z(6) = %.3f)\n", n, v.back(), Z(6.0));
    EXPECT_LT(Z(6.0), 11.0) << "the front must run free of the far wall";
    EXPECT_LT(v.back(), 1.0) << "faster than Ritter's inviscid front";
    EXPECT_LT(r.max_mass_drift, 1e-12);
    EXPECT_EQ(r.max_liquid_touching_gas, 0u);
  }
  EXPECT_LT(v[0], v[1]) << "the front must approach Ritter's with resolution";
  EXPECT_GT(v[1], 1.0 - 0.28);
}

// Level gauges ([[probe]] kind "level", issue 25 item 3): a gauge inside the column reads its height
// n^2 a at the release; a gauge at x = 2a starts dry and wets as the surge front passes it. The
// front Z is where the bed cell's fill crosses 1/2; the gauge sums fill over its column, so it
// sees the thin tip first: it must wet (level above 0.25 dx) no later than the front reaches it
// and no earlier than the front's time to cover two cells (measured: 0.04 in T, one cell).
TEST(DamBreak, LevelGaugeWetsWhenTheFrontPassesIt) {
  DamBreakSetup s = case_at(16);
  s.end_T = 2.0;
  s.gauges = {{DamBreakGauge::Kind::level, 0.5 * s.a, 0.0}, {DamBreakGauge::Kind::level, 2.0 * s.a, 0.0}};
  const auto r = run_dam_break(s);
  ASSERT_FALSE(r.samples.empty());
  ASSERT_EQ(r.samples[0].gauge_values.size(), 2u);
  const double dx = s.a / s.cells_per_a;
  EXPECT_NEAR(r.samples[0].gauge_values[0], s.n2 * s.a, 1e-9 * s.a);  // the column at rest
  EXPECT_EQ(r.samples[0].gauge_values[1], 0.0);
  long wet = -1, front = -1;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    if (wet < 0 && r.samples[k].gauge_values[1] > 0.25 * dx) wet = long(k);
    if (front < 0 && r.samples[k].Z >= 2.0) front = long(k);
  }
  ASSERT_GE(wet, 0);
  ASSERT_GE(front, 0);
  std::printf("[gauge] x = 2a wets at T = %.3f, the front reaches Z = 2 at T = %.3f; level at the end %.4f m\n",
              r.samples[std::size_t(wet)].T, r.samples[std::size_t(front)].T, r.samples.back().gauge_values[1]);
  const std::size_t f = std::size_t(front);
  const double speed = (r.samples[f + 1].Z - r.samples[f - 1].Z) / (r.samples[f + 1].T - r.samples[f - 1].T);  // dZ/dT
  EXPECT_LE(wet, front);
  EXPECT_LE(r.samples[f].T - r.samples[std::size_t(wet)].T, 2.0 * dx / s.a / speed) << "front speed dZ/dT " << speed;
  EXPECT_GT(r.samples.back().gauge_values[1], r.samples[std::size_t(wet)].gauge_values[1]);
}

// Pressure and velocity gauges ([[probe]] kinds "pressure", "velocity"): inside the column at the
// release the pressure is hydrostatic, rho g (n^2 a - z_c) at the cell centre z_c (the column starts
// at rest, hydrostatic); on the bed under the surge at x = 2a, once wet, the pressure follows the
// local depth as shallow water has it, rho g (h - z_c), in the mean over the samples, and the
// velocity points down the tank. A single sample is not hydrostatic: the weakly compressible
// lattice carries acoustic waves, here +-250 Pa about a 135 Pa load (a/dx = 16, u_lb 0.1), so the
// means are compared, within three standard errors of the samples' scatter plus 5%.
TEST(DamBreak, PressureAndVelocityGaugesReadHydrostaticsAndTheSurge) {
  using K = DamBreakGauge::Kind;
  DamBreakSetup s = case_at(16);
  s.end_T = 3.0;
  const double dx = s.a / s.cells_per_a, zc = 0.5 * dx, zin = (std::floor(0.5 * s.n2 * s.a / dx) + 0.5) * dx;
  s.gauges = {{K::pressure, 0.5 * s.a, 0.5 * s.n2 * s.a}, {K::level, 2.0 * s.a, 0.0}, {K::pressure, 2.0 * s.a, zc},
              {K::velocity, 2.0 * s.a, zc}};
  const auto r = run_dam_break(s);
  ASSERT_FALSE(r.samples.empty());
  ASSERT_EQ(r.samples[0].gauge_values.size(), 6u);  // p; level; p; ux, uy, uz
  const double rg = s.density * s.gravity;
  EXPECT_NEAR(r.samples[0].gauge_values[0], rg * (s.n2 * s.a - zin), 1e-9 * rg * s.n2 * s.a);
  EXPECT_EQ(r.samples[0].gauge_values[2], 0.0);  // dry: the atmosphere
  double sum_p = 0.0, sum_h = 0.0, sum_d2 = 0.0, umin = 1e9;
  int n = 0;
  for (const auto& m : r.samples) {
    const double h = m.gauge_values[1];
    if (h < 3.0 * dx) continue;  // a sheet at least three cells deep
    const double hydro = rg * (h - zc), d = m.gauge_values[2] - hydro;
    sum_p += m.gauge_values[2];
    sum_h += hydro;
    sum_d2 += d * d;
    umin = std::min(umin, m.gauge_values[3]);
    ++n;
  }
  ASSERT_GT(n, 20);
  const double mean_p = sum_p / n, mean_h = sum_h / n;
  const double sd = std::sqrt(std::max(0.0, sum_d2 / n - (mean_p - mean_h) * (mean_p - mean_h)));
  std::printf("[gauges] %d samples with the sheet at x = 2a over 3 cells: mean p %.1f Pa, mean rho g (h - z) %.1f Pa, "
              "scatter %.1f Pa; smallest u_x %.3f m/s\n", n, mean_p, mean_h, sd, umin);
  EXPECT_GT(umin, 0.0);
  EXPECT_LT(std::fabs(mean_p - mean_h), 3.0 * sd / std::sqrt(double(n)) + 0.05 * mean_h);
}
