// Fines: Eq. 1-3 at v = 0.5, and the total fines volume (in particles + in cells) constant to
// round-off in every mode while particles break.
#include <gtest/gtest.h>

#include <map>

#include "coupling/fines/fines_model.hpp"
#include "coupling/fines/yield_correlation.hpp"
#include "psm_fixture.hpp"

using namespace psmtest;
using coupling::fines::FinesModel;
using coupling::fines::FinesParams;
using coupling::fines::Mode;

namespace {

// Records what the fines model pushes to the fluid.
struct MockFluid {
  std::map<std::size_t, double> rho, mult;
  bool has_rheology_fields() const { return true; }
  void set_fluid_density(std::size_t c, double r) { rho[c] = r; }
  void set_viscosity_multiplier(std::size_t c, double m) { mult[c] = m; }
  double population(int i, std::size_t) const { return lbm::d3q19::w[i]; }
};

// A coverage of one cell with no solid left in it (E = 0): V_fluid = dx^3.
lbm::psm::SolidCoverage one_clear_cell(std::size_t cell) {
  lbm::psm::SolidCoverage cov;
  cov.covered.push_back({cell, 1, 0});
  cov.resize(1);
  cov.E[0] = 0.0;
  return cov;
}

}  // namespace

TEST(PsmFines, CellAtHalfGetsEquations2And3) {
  const lbm::Geometry geo = box(8, 8, 8, {true, true, true});
  const lbm::UnitConverter units(1e-2, 1e-3, 1000.0);
  FinesParams p;
  p.mode = Mode::seed;
  p.rho_ff = 1000.0;
  p.rho_s = 2000.0;
  p.seed_block = 1;  // the region is exactly the covered cell
  FinesModel fm(geo, geo.fluid_spans(), units, p);
  const std::size_t cell = geo.grid().index(3, 4, 5);
  const lbm::psm::SolidCoverage cov = one_clear_cell(cell);
  fm.add_broken(std::pow(units.dx(), 3), {0, 0, 0});  // V_fines = V_fluid -> v = 0.5
  MockFluid mf;
  fm.update(cov, mf);
  const double v = 0.5;
  EXPECT_NEAR(fm.fraction(cell), v, 1e-14);
  EXPECT_NEAR(mf.rho.at(cell), (2000.0 * v + 1000.0 * (1 - v)) / 1000.0, 1e-14);  // Eq. 2: 1500 kg/m^3
  const double mu_ratio = 1.0 + 2.5 * v + 10.05 * v * v + 0.00273 * std::exp(16.6 * v);   // Eq. 3
  EXPECT_NEAR(mf.mult.at(cell), mu_ratio, 1e-12);
  EXPECT_NEAR(mu_ratio, 4.7625 + 0.00273 * std::exp(8.3), 1e-12);  // = 15.748 (hand value)
  std::printf("[fines] v = 0.5: rho_f = %.1f kg/m^3, mu_f/mu_ff = %.4f\n", mf.rho.at(cell) * 1000.0, mf.mult.at(cell));
}

namespace {
// The same, with the yield-stress field of a law that reads one per cell.
struct MockYieldFluid : MockFluid {
  std::map<std::size_t, double> yield;
  bool has_yield_field() const { return true; }
  void set_yield_stress(std::size_t c, double y) { yield[c] = y; }
};
}  // namespace

// fines.rheology = "viscosity_and_yield" (issue 21): the cell at v = 0.5 gets Eq. 3 on its
// consistency and the yield stress of O'Brien & Julien (1988) sample "aspen_pit_1", read from the
// shipped data file, tau_y = 0.0181 Pa exp(25.7 v), added to the base fluid's own; every other cell
// the model pushes keeps the base fluid's (v = 0: M = 1, tau_0 = base). In "viscosity" mode M
// multiplies the base yield stress as it does the consistency.
TEST(PsmFines, ViscosityAndYieldModeGivesTheCorrelationsYieldStress) {
  const lbm::Geometry geo = box(8, 8, 8, {true, true, true});
  const lbm::UnitConverter units(1e-2, 1e-3, 1000.0);
  const auto c = coupling::fines::load_yield_correlation(std::string(DEBRIS_SOURCE_DIR) + "/data/materials/obrien_julien_1988.toml",
                                                         "aspen_pit_1");
  EXPECT_DOUBLE_EQ(c.alpha1, 0.0181);  // 1.81e-1 dyn/cm^2 (Table 2)
  EXPECT_DOUBLE_EQ(c.beta1, 25.7);
  EXPECT_DOUBLE_EQ(c.cv_max, 0.45);
  EXPECT_DOUBLE_EQ(c.yield_stress(0.9), c.yield_stress(0.45));  // held beyond the measured range
  for (auto mode : {coupling::fines::FinesRheology::viscosity_and_yield, coupling::fines::FinesRheology::viscosity}) {
    FinesParams p;
    p.mode = Mode::seed;
    p.rho_ff = 1000.0;
    p.rho_s = 2000.0;
    p.seed_block = 2;  // the region: the 2^3 block of the covered cell; its other cells hold fluid
    p.rheology = mode;
    p.base_yield = 0.5;  // Pa
    p.yield_alpha1 = c.alpha1;
    p.yield_beta1 = c.beta1;
    p.yield_v_max = c.cv_max;
    FinesModel fm(geo, geo.fluid_spans(), units, p);
    const std::size_t cell = geo.grid().index(3, 4, 5);
    const lbm::psm::SolidCoverage cov = one_clear_cell(cell);
    fm.add_broken(std::pow(units.dx(), 3), {0, 0, 0});
    MockYieldFluid mf;
    fm.update(cov, mf);
    ASSERT_FALSE(mf.yield.empty());
    for (const auto& [k, y] : mf.yield) {
      const double v = fm.fraction(k), M = mf.mult.at(k);
      const double want = mode == coupling::fines::FinesRheology::viscosity ? M * 0.5
                          : v > 0 ? 0.5 + 0.0181 * std::exp(25.7 * v) : 0.5;
      EXPECT_NEAR(units.pressure_to_si(y), want, 1e-12 * want) << "cell " << k << " v = " << v;
      if (v == 0.0) {
        EXPECT_EQ(M, 1.0);
      }
    }
    EXPECT_GT(fm.fraction(cell), 0.0);
    if (mode == coupling::fines::FinesRheology::viscosity_and_yield)
      std::printf("[fines yield] v = %.3f: tau_y = %.3f Pa (base 0.5 Pa), mu_f/mu_ff = %.3f\n", fm.fraction(cell),
                  units.pressure_to_si(mf.yield.at(cell)), mf.mult.at(cell));
  }
}

namespace {

// Particles break one by one while the fluid moves; returns the worst relative drift of
// (fines in the fluid + volume of the unbroken particles).
double conservation(Mode mode) {
  const int n = 24;
  const lbm::UnitConverter units(1e-3, 1e-4, 1000.0);
  lbm::FluidParams fp;
  fp.tau = 0.8;
  fp.rheology.per_cell_fields = true;
  lbm::FluidSolver<double> fluid(box(n, n, n, {true, true, true}), fp);
  fluid.initialize([](int x, int y, int z, double& rho, std::array<double, 3>& u) {
    rho = 1.0;
    u = {0.04 * std::sin(2 * pi * z / 24.0), 0.03 * std::cos(2 * pi * x / 24.0), 0.02 * std::sin(2 * pi * y / 24.0)};
  });
  coupling::psm::PsmCoupler psm(fluid.geometry(), fluid.fluid_spans(), units, {});
  fluid.attach_coverage(&psm.coverage());
  FinesParams p;
  p.mode = mode;
  p.seed_block = 4;
  FinesModel fm(fluid.geometry(), fluid.fluid_spans(), units, p);
  dem::Particles P;
  const double R = units.length_to_si(2.6);
  for (int k = 0; k < 6; ++k)
    P.add({at(units, 4.0 + 3.1 * k, 6.0 + 2.3 * k, 12.0 + (k % 2) * 5.0), R, 0, true}, 2000.0, std::uint64_t(k));
  auto solid = [&] {
    double v = 0.0;
    for (std::size_t i = 0; i < P.size(); ++i) v += P.volume(i);
    return v;
  };
  const double total0 = solid() + fm.fines_volume();
  double worst = 0.0;
  std::size_t max_cells = 0;
  for (int s = 0; s < 240; ++s) {
    psm.build(P);
    fluid.step();
    if (s % 40 == 20 && P.size() > 0) {  // break the first particle
      fm.add_broken(P.volume(0), P.x[0]);
      std::vector<std::uint8_t> keep(P.size(), 1);
      keep[0] = 0;
      P.compact(keep);
    }
    fm.update(psm.coverage(), fluid);
    worst = std::max(worst, std::abs(solid() + fm.fines_volume() - total0) / total0);
    max_cells = std::max(max_cells, fm.stats().cells);
  }
  fluid.attach_coverage(nullptr);
  const auto st = fm.stats();
  std::printf("[fines] mode %d: %zu particles left, fines in cells %.4e m^3 (%zu cells, mean v %.3f, max v %.3f), "
              "pending %.2e, worst relative drift %.2e\n",
              int(mode), P.size(), st.in_cells, st.cells, st.mean_v, st.max_v, st.pending, worst);
  if (mode != Mode::off) {
    EXPECT_GT(max_cells, 0u);  // fines did reach cells during the run
  }
  EXPECT_EQ(P.size(), 0u);  // every particle broke
  return worst;
}

}  // namespace

TEST(PsmFines, VolumeConservedSeed) { EXPECT_LT(conservation(Mode::seed), 1e-13); }
TEST(PsmFines, VolumeConservedTransport) { EXPECT_LT(conservation(Mode::transport), 1e-13); }
TEST(PsmFines, VolumeConservedOff) { EXPECT_LT(conservation(Mode::off), 1e-13); }
TEST(PsmFines, OffTouchesNoCell) {
  const lbm::Geometry geo = box(8, 8, 8, {true, true, true});
  FinesModel fm(geo, geo.fluid_spans(), lbm::UnitConverter(1e-3, 1e-4, 1000.0), {});
  fm.add_broken(1.0, {0, 0, 0});
  lbm::psm::SolidCoverage cov;
  MockFluid mf;
  fm.update(cov, mf);
  EXPECT_TRUE(mf.rho.empty() && mf.mult.empty());  // off: the fluid never changes
  EXPECT_EQ(fm.fines_volume(), 1.0);               // but the broken volume is still accounted for
  EXPECT_EQ(fm.stats().cells, 0u);
}

namespace {

struct Moments {
  double volume = 0, mean[3] = {0, 0, 0}, var_x = 0;
};

// A blob of fines carried by a uniform flow through a periodic box: the transport is then a
// Markov chain with the link jump shares p_c = 6 w_c |c.u| (equilibrium populations: the net flux
// over link c is 6 w_c rho c.u; upwind), so the centroid moves by exactly u per step, and k
// steps' flux taken at once (transport_interval k) moves it by k u with the variance of the
// jumps, k S - (k u_x)^2 per k steps, S = sum over the link pairs of p_c c_x^2.
Moments advected_blob(int interval, int steps, const std::array<double, 3>& u) {
  const int nx = 40, ny = 40, nz = 40;  // wide enough that no tail wraps around (it would bias the moments)
  const lbm::UnitConverter units(1e-3, 1e-4, 1000.0);
  lbm::FluidParams fp;
  fp.tau = 0.8;
  fp.rheology.per_cell_fields = true;
  lbm::FluidSolver<double> fluid(box(nx, ny, nz, {true, true, true}), fp);
  fluid.initialize([&](int, int, int, double& rho, std::array<double, 3>& v) { rho = 1.0; v = u; });
  coupling::psm::PsmCoupler psm(fluid.geometry(), fluid.fluid_spans(), units, {});
  fluid.attach_coverage(&psm.coverage());
  FinesParams p;
  p.mode = Mode::transport;
  p.rho_s = p.rho_ff;  // the fines leave the density alone: the flow stays uniform
  p.transport_interval = interval;
  FinesModel fm(fluid.geometry(), fluid.fluid_spans(), units, p);
  fm.add_broken(units.length_to_si(1.0) * units.length_to_si(1.0) * units.length_to_si(1.0) * 30.0, at(units, 12.3, 19.1, 20.6));
  const dem::Particles none;
  for (int s = 0; s < steps; ++s) {
    psm.build(none);
    fm.update(psm.coverage(), fluid);  // the flux of the coming streaming (post-collision populations)
    fluid.step();
  }
  fluid.attach_coverage(nullptr);
  Moments m;
  const auto& g = fluid.geometry().grid();
  double s1[3] = {0, 0, 0}, s2 = 0;
  for (int z = 1; z <= nz; ++z)
    for (int y = 1; y <= ny; ++y)
      for (int x = 1; x <= nx; ++x) {
        const double v = fm.fines_in_cell(g.index(x, y, z));
        m.volume += v;
        s1[0] += v * x;
        s1[1] += v * y;
        s1[2] += v * z;
        s2 += v * x * x;
      }
  for (int a = 0; a < 3; ++a) m.mean[a] = s1[a] / m.volume;
  m.var_x = s2 / m.volume - m.mean[0] * m.mean[0];
  return m;
}

}  // namespace

TEST(PsmFines, TransportIntervalTakesKStepsOfFluxAtOnce) {
  const std::array<double, 3> u{0.05, 0.02, 0.0};
  double S = 0.0;  // sum over link pairs (one direction each, c.u > 0) of 6 w |c.u| c_x^2
  for (int i = 1; i < lbm::d3q19::Q; ++i) {
    const auto& c = lbm::d3q19::c[i];
    const double cu = c[0] * u[0] + c[1] * u[1] + c[2] * u[2];
    if (cu > 0.0) S += 6.0 * lbm::d3q19::w[i] * cu * c[0] * c[0];
  }
  // 8 steps place the blob (every interval divides 8), then 96 steps of transport; k = 8 is the
  // main job's interval (upwind Courant number k |u_x| = 0.4 here)
  const int n0 = 8, n1 = 104;
  for (const int k : {1, 2, 4, 8}) {
    const Moments a = advected_blob(k, n0, u), b = advected_blob(k, n1, u);
    const double steps = n1 - n0;
    EXPECT_NEAR(b.volume, a.volume, 1e-13 * a.volume) << "k = " << k;
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(b.mean[d] - a.mean[d], steps * u[d], 1e-9) << "k = " << k << ", axis " << d;
    const double want = steps * (S - k * u[0] * u[0]);
    EXPECT_NEAR(b.var_x - a.var_x, want, 1e-9 * want + 1e-9) << "k = " << k;
    std::printf("[fines interval] k = %d: centroid moved %.6f cells in x (u t = %.6f), variance +%.6f (Markov chain %.6f)\n", k,
                b.mean[0] - a.mean[0], steps * u[0], b.var_x - a.var_x, want);
  }
}

namespace {

// A fluid whose populations and cell masses the test sets: a uniform flow, one cell nearly empty.
struct NearlyEmptyCellFluid {
  std::array<std::vector<double>, lbm::d3q19::Q> P;
  std::vector<double> m;
  std::map<std::size_t, double> rho, mult;
  bool has_rheology_fields() const { return true; }
  void set_fluid_density(std::size_t c, double r) { rho[c] = r; }
  void set_viscosity_multiplier(std::size_t c, double x) { mult[c] = x; }
  const std::array<std::vector<double>, lbm::d3q19::Q>& populations() const { return P; }
  double population(int i, std::size_t c) const { return P[i][c]; }
  double cell_mass(std::size_t c) const { return m[c]; }
};

}  // namespace

// An interface cell emptied down to a denormal mass (1e-318, met on the slope run) while it still
// holds fines: its concentration per unit mass overflows. The transport must stay finite and
// conservative (it produced NaN: inf concentration times a zero limiter).
TEST(PsmFines, NearlyEmptyCellHoldingFinesStaysFinite) {
  const int n = 8;
  const lbm::Geometry geo = box(n, n, n, {true, true, true});
  const lbm::UnitConverter units(1e-3, 1e-4, 1000.0);
  NearlyEmptyCellFluid fl;
  const std::size_t cells = geo.grid().cells();
  for (int i = 0; i < lbm::d3q19::Q; ++i) {
    const auto& c = lbm::d3q19::c[i];
    fl.P[i].assign(cells, lbm::d3q19::w[i] * (1.0 + 3.0 * 0.05 * c[0]));  // uniform flow along x, rho = 1
  }
  fl.m.assign(cells, 1.0);
  FinesParams p;
  p.mode = Mode::transport;
  FinesModel fm(geo, geo.fluid_spans(), units, p);
  const double V = 2.0 * units.length_to_si(1.0) * units.length_to_si(1.0) * units.length_to_si(1.0);
  fm.add_broken(V, at(units, 4.0, 4.0, 4.0));
  lbm::psm::SolidCoverage cov;
  fm.update(cov, fl);  // places the fines, one transport step
  const std::size_t empty = geo.grid().index(4, 4, 4);
  ASSERT_GT(fm.fines_in_cell(empty), 0.0);
  fl.m[empty] = 1e-318;
  for (int s = 0; s < 3; ++s) fm.update(cov, fl);
  double sum = 0.0;
  for (std::size_t c = 0; c < cells; ++c) {
    ASSERT_TRUE(std::isfinite(fm.fines_in_cell(c))) << "cell " << c;
    ASSERT_GE(fm.fines_in_cell(c), -1e-18) << "cell " << c;
    sum += fm.fines_in_cell(c);
  }
  EXPECT_NEAR(sum, V, 1e-13 * V);
}
