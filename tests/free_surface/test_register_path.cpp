// The free surface's register path (lbm/free_surface/liquid_run_simd.hpp: liquid cells a
// simd::Vec of cells at a time, wall links lane by lane, partial registers at run ends;
// interface_run_simd.hpp: runs of interface cells, double populations) against its
// scalar path on the same scene: a dam break in a y-periodic box with walls on x and z, so that
// bulk, near-wall and interface cells, short and long runs all occur. The providers with a register
// form (ConstantOmega, SmagorinskyOmega with or without state bytes) are compared with providers of
// the same physics that have none (FieldOmega holding the same rate, SmagorinskyOmega with its
// register form hidden): the same flags in every cell and the same mass and populations to
// round-off, and with state bytes the same byte in every active cell (a register writes the bytes
// of its lanes below the end of the span it works on: lanes of a partial register past its cells
// within the span are overwritten by the span's later cells, those past the span's end are not
// written).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "lbm/free_surface/free_surface_solver.hpp"
#include "lbm/rheology/smagorinsky.hpp"

using namespace lbm;

namespace {

// A provider with its register form hidden: the kernels take the scalar path for it.
template <class R>
struct ScalarOnly : R {
  static constexpr bool register_form = false;
  static constexpr bool records_state = false;
};

const int nx = 43, ny = 5, nz = 24;  // 43: runs that end inside a register

fs::Reconstruction reconstruction = fs::Reconstruction::gas_links;  // set by a test
bool surface_datum = true;
bool stress_at_surface = false;

FreeSurfaceParams params(CollisionModel model) {
  FreeSurfaceParams p;
  p.reconstruction = reconstruction;
  p.surface_at_fill = surface_datum;
  p.stress_at_surface = stress_at_surface;
  p.model = model;
  p.tau = 0.52;
  p.gravity = {0.0, 0.0, -4e-4};
  return p;
}

template <class Solver>
void start(Solver& s) {
  s.initialize([&](int x, int, int z, double& fill, double& rho, std::array<double, 3>& u) {
    fill = (x <= 14 && z <= 18) ? 1.0 : 0.0;
    rho = 1.0 + 3.0 * 4e-4 * std::max(0.0, 18.0 - (z - 0.5));
    u = {0.0, 0.0, 0.0};
  });
}

Geometry box() { return Geometry(Grid(nx, ny, nz), {false, true, false}, {0, 1, 2, 2, 3, 4}); }

struct Diff {
  std::size_t flag_mismatch = 0, liquid = 0;
  double mass = 0.0, population = 0.0;
};

template <class A, class B>
Diff compare(const A& a, const B& b) {
  Diff d;
  const Grid& g = a.grid();
  for (int z = 1; z <= nz; ++z)
    for (int y = 1; y <= ny; ++y)
      for (int x = 1; x <= nx; ++x) {
        const std::size_t c = g.index(x, y, z);
        if (a.flag(c) != b.flag(c)) { ++d.flag_mismatch; continue; }
        if (!(a.flag(c) & (fs::kLiquid | fs::kInterface))) continue;
        d.liquid += a.flag(c) == fs::kLiquid;
        d.mass = std::max(d.mass, std::fabs(a.mass(c) - b.mass(c)));
        for (int i = 0; i < d3q19::Q; ++i) d.population = std::max(d.population, std::fabs(a.population(i, c) - b.population(i, c)));
      }
  return d;
}

template <class T, class RA, class RB>
void run_pair(RA ra, RB rb, CollisionModel model, int steps, double tol) {
  static_assert(has_register_form<RA>::value && !has_register_form<RB>::value);
  FreeSurfaceSolver<T, RA> a(box(), params(model), ra);
  FreeSurfaceSolver<T, RB> b(box(), params(model), rb);
  start(a);
  start(b);
  const double m0 = a.total_mass();
  std::size_t conversions = 0;
  for (int n = 0; n < steps; ++n) {
    a.step();
    b.step();
    conversions += a.last_conversions().filled + a.last_conversions().emptied;
  }
  const Diff d = compare(a, b);
  EXPECT_EQ(d.flag_mismatch, 0u);
  EXPECT_GT(d.liquid, 1000u) << "the scene must hold liquid cells for the comparison to mean anything";
  EXPECT_LT(d.mass, tol);
  EXPECT_LT(d.population, tol);
  EXPECT_LT(std::fabs(a.total_mass() - m0) / m0, 1e-12) << "the register path conserves mass";
  EXPECT_GT(conversions, 50u) << "the surface must move for the comparison to mean anything";
  ::testing::Test::RecordProperty("max_population_difference", std::to_string(d.population));
}

}  // namespace

TEST(FreeSurfaceRegisterPath, ConstantRateTrtEqualsScalarPathDouble) {
  const int n = box().grid().cells();
  std::vector<double> omega(n, 1.0 / 0.52);
  run_pair<double>(ConstantOmega<double>{1.0 / 0.52}, FieldOmega<double>{omega.data()}, CollisionModel::trt, 400, 1e-12);
}

TEST(FreeSurfaceRegisterPath, ConstantRateBgkEqualsScalarPathDouble) {
  const int n = box().grid().cells();
  std::vector<double> omega(n, 1.0 / 0.52);
  run_pair<double>(ConstantOmega<double>{1.0 / 0.52}, FieldOmega<double>{omega.data()}, CollisionModel::bgk, 400, 1e-12);
}

TEST(FreeSurfaceRegisterPath, CellFaceDatumEqualsScalarPathDouble) {
  // the other pressure datum of the interface cells' reconstruction
  const int n = box().grid().cells();
  std::vector<double> omega(n, 1.0 / 0.52);
  surface_datum = false;
  run_pair<double>(ConstantOmega<double>{1.0 / 0.52}, FieldOmega<double>{omega.data()}, CollisionModel::trt, 400, 1e-12);
  surface_datum = true;
}

TEST(FreeSurfaceRegisterPath, StressAtTheSurfaceEqualsScalarPathDouble) {
  // the stress condition at the surface (surface_stress.hpp) on runs of interface cells
  const int n = box().grid().cells();
  std::vector<double> omega(n, 1.0 / 0.52);
  stress_at_surface = true;
  run_pair<double>(ConstantOmega<double>{1.0 / 0.52}, FieldOmega<double>{omega.data()}, CollisionModel::trt, 400, 1e-12);
  stress_at_surface = false;
}

TEST(FreeSurfaceRegisterPath, NormalRuleEqualsScalarPathDouble) {
  // The normal rule reconstructs the links with c_i.n < 0: on the flat top of the column the
  // tangential links have c_i.n = 0 up to round-off, and the two paths' 1e-16 differences in the
  // fills flip that decision within a few steps (a 1e-5..1e-4 jump in those populations, not a
  // fault of either path; when depends on the compiler's contractions). So the paths are compared
  // over the first step, whose fills are the exact initial ones in both, from a rippled surface
  // (interface fills varying along x and y) so that normals have every component.
  const int n = box().grid().cells();
  std::vector<double> omega(n, 1.0 / 0.52);
  reconstruction = fs::Reconstruction::gas_and_normal;
  FreeSurfaceSolver<double, ConstantOmega<double>> a(box(), params(CollisionModel::trt), {1.0 / 0.52});
  FreeSurfaceSolver<double, FieldOmega<double>> b(box(), params(CollisionModel::trt), {omega.data()});
  reconstruction = fs::Reconstruction::gas_links;
  FreeSurfaceSolver<double, ConstantOmega<double>> gas_links_only(box(), params(CollisionModel::trt), {1.0 / 0.52});
  auto rippled = [](auto& s) {
    s.initialize([&](int x, int y, int z, double& fill, double& rho, std::array<double, 3>& u) {
      fill = (x <= 14 && z <= 17) ? 1.0 : (x <= 14 && z == 18) ? 0.5 + 0.35 * std::sin(0.9 * x + 1.7 * y) : 0.0;
      rho = 1.0 + 3.0 * 4e-4 * std::max(0.0, 18.0 - (z - 0.5));
      u = {0.0, 0.0, 0.0};
    });
  };
  rippled(a);
  rippled(b);
  a.step();
  b.step();
  const Diff d = compare(a, b);
  EXPECT_EQ(d.flag_mismatch, 0u);
  EXPECT_LT(d.mass, 1e-12);
  EXPECT_LT(d.population, 1e-12);
  // and the rule matters in that step (else the comparison would not test it)
  rippled(gas_links_only);
  gas_links_only.step();
  EXPECT_GT(compare(a, gas_links_only).population, 1e-6);
}

// The interface speed bound (FreeSurfaceParams::interface_speed_limit) on the column of the tests
// above: above every speed of the run it changes nothing, bit for bit; at 0.8 of the run's top
// interface speed it acts (cells counted), keeps every interface cell at or below it after each
// step, conserves mass to round-off and stays stable.
TEST(FreeSurfaceRegisterPath, InterfaceSpeedBoundActsOnlyAboveItAndKeepsMass) {
  using Solver = FreeSurfaceSolver<double, ConstantOmega<double>>;
  struct Run {
    std::unique_ptr<Solver> s;
    double vmax = 0.0;  // the top interface speed after a step
  };
  auto run = [](double limit) {
    FreeSurfaceParams p = params(CollisionModel::trt);
    p.interface_speed_limit = limit;
    Run r{std::make_unique<Solver>(box(), p, ConstantOmega<double>{1.0 / 0.52})};
    start(*r.s);
    for (int k = 0; k < 400; ++k) {
      r.s->step();
      r.s->for_each_active([&](std::size_t c, int, int, int) {
        if (!(r.s->flag(c) & fs::kInterface)) return;
        const auto u = r.s->velocity(c);
        r.vmax = std::max(r.vmax, std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
      });
    }
    return r;
  };
  const Run free = run(0.0);
  ASSERT_GT(free.vmax, 0.05) << "the column must run fast for the bound to mean anything";
  const Run above = run(1.01 * free.vmax), below = run(0.8 * free.vmax);
  const Diff same = compare(*free.s, *above.s), changed = compare(*free.s, *below.s);
  EXPECT_EQ(above.s->speed_limited(), 0u);
  EXPECT_EQ(same.flag_mismatch, 0u);
  EXPECT_EQ(same.population, 0.0) << "a bound above every interface cell's speed changes nothing";
  EXPECT_EQ(same.mass, 0.0);
  EXPECT_GT(below.s->speed_limited(), 10u) << "a bound below the top speed acts";
  EXPECT_GT(changed.population + double(changed.flag_mismatch), 1e-6);
  EXPECT_LE(below.vmax, 0.8 * free.vmax * (1.0 + 1e-12)) << "no interface cell is left above the bound";
  EXPECT_LT(std::fabs(below.s->total_mass() - free.s->total_mass()) / free.s->total_mass(), 1e-12) << "mass is kept";
  const auto inv = below.s->invariants();
  EXPECT_TRUE(inv.finite);
  EXPECT_EQ(inv.liquid_touching_gas, 0u);
  std::printf("interface speed bound: top speed %.4f free, %.4f under a bound of %.4f; %zu cells limited\n", free.vmax,
              below.vmax, 0.8 * free.vmax, below.s->speed_limited());
}

TEST(FreeSurfaceRegisterPath, SceneHoldsRunsOfInterfaceCells) {
  // the comparisons above mean something for the interface registers only if runs of 4 or more
  // interface cells occur (the top of the column, the spreading sheet)
  FreeSurfaceSolver<double, ConstantOmega<double>> a(box(), params(CollisionModel::trt), {1.0 / 0.52});
  start(a);
  std::size_t runs = 0;
  for (int k = 0; k < 400; ++k) {
    a.step();
    std::size_t len = 0;
    a.for_each_active([&](std::size_t c, int, int, int) {
      len = a.flag(c) != fs::kInterface ? 0 : (a.flag(c - 1) == fs::kInterface ? len + 1 : 1);
      if (len == 4) ++runs;
    });
  }
  EXPECT_GT(runs, 1000u);
}

TEST(FreeSurfaceRegisterPath, ConstantRateTrtEqualsScalarPathFloat) {
  const int n = box().grid().cells();
  std::vector<float> omega(n, float(1.0 / 0.52));
  run_pair<float>(ConstantOmega<float>{float(1.0 / 0.52)}, FieldOmega<float>{omega.data()}, CollisionModel::trt, 60, 2e-5);
}

TEST(FreeSurfaceRegisterPath, SmagorinskyEqualsScalarPathDouble) {
  const int n = box().grid().cells();
  std::vector<std::uint8_t> state(n, 0);
  const auto les = make_smagorinsky<double>(0.5 + 1e-4, 0.17);
  using Scalar = ScalarOnly<SmagorinskyOmega<double, rheology::UniformCells<double>, rheology::CellFlags>>;
  Scalar les_scalar;
  static_cast<SmagorinskyOmega<double, rheology::UniformCells<double>, rheology::CellFlags>&>(les_scalar) = {
      les.mu0, les.c2x3, les.tau_min, les.tau_max, {}, {state.data()}};
  run_pair<double>(les, les_scalar, CollisionModel::trt, 400, 1e-12);
}

// State bytes from the register form (issue 21: clamp counts from every path): with tau_max just
// above tau_0 the sheared cells clamp; the register path writes the same byte in every active cell
// as the scalar path, and no byte outside them.
namespace {

using Les = SmagorinskyOmega<double, rheology::UniformCells<double>, rheology::CellFlags>;
// LES with tau_max just above tau_0 (the sheared cells clamp), its state bytes into `state`.
Les clamping_les(std::uint8_t* state) { return Les{1e-4 / 3.0, 3 * 0.17 * 0.17, 0.5 + 1e-9, 0.5 + 1.5e-3, {}, {state}}; }
ScalarOnly<Les> clamping_les_scalar(std::uint8_t* state) {
  ScalarOnly<Les> b;
  static_cast<Les&>(b) = clamping_les(state);
  return b;
}

// The state bytes of two runs over the cells of `ra`: the active cells' (and how many clamped
// high), and those outside them, which differ when a register wrote lanes past its cells.
struct StateBytes {
  std::size_t active = 0, clamped = 0, differ = 0, outside = 0;
};
template <class A>
StateBytes compare_state_bytes(const A& ra, const std::vector<std::uint8_t>& sa, const std::vector<std::uint8_t>& sb) {
  StateBytes r;
  const Grid& g = ra.grid();
  for (int z = 1; z <= nz; ++z)
    for (int y = 1; y <= ny; ++y)
      for (int x = 1; x <= nx; ++x) {
        const std::size_t c = g.index(x, y, z);
        if (!(ra.flag(c) & (fs::kLiquid | fs::kInterface))) {
          // a gas cell keeps the byte of its last update as a fluid cell in both runs
          r.outside += sa[c] != sb[c];
          continue;
        }
        ++r.active;
        r.clamped += (sa[c] & rheology::kClampedHigh) != 0;
        r.differ += sa[c] != sb[c];
      }
  std::printf("state bytes: %zu active cells, %zu clamped high, %zu differ, %zu differ outside\n", r.active, r.clamped,
              r.differ, r.outside);
  EXPECT_GT(r.clamped, r.active / 20) << "the scene must clamp for the comparison to mean anything";
  EXPECT_LT(r.clamped, r.active) << "and not everywhere";
  return r;
}

}  // namespace

TEST(FreeSurfaceRegisterPath, SmagorinskyStateBytesEqualScalarPathDouble) {
  const int n = box().grid().cells();
  std::vector<std::uint8_t> sa(n, 0), sb(n, 0);
  static_assert(records_state<Les>::value && !records_state<ScalarOnly<Les>>::value);
  FreeSurfaceSolver<double, Les> ra(box(), params(CollisionModel::trt), clamping_les(sa.data()));
  FreeSurfaceSolver<double, ScalarOnly<Les>> rb(box(), params(CollisionModel::trt), clamping_les_scalar(sb.data()));
  start(ra);
  start(rb);
  for (int k = 0; k < 200; ++k) {
    ra.step();
    rb.step();
  }
  const Diff d = compare(ra, rb);
  EXPECT_EQ(d.flag_mismatch, 0u);
  EXPECT_LT(d.population, 1e-12);
  const StateBytes st = compare_state_bytes(ra, sa, sb);
  EXPECT_EQ(st.differ, 0u);
  EXPECT_EQ(st.outside, 0u);
}

TEST(FreeSurfaceRegisterPath, SmagorinskyPerCellFieldsEqualsScalarPathDouble) {
  // per-cell viscosity multiplier and density (the fines' fields), varying from cell to cell
  const int n = box().grid().cells();
  std::vector<double> mult(n), dens(n);
  for (int c = 0; c < n; ++c) { mult[c] = 1.0 + 0.5 * std::sin(0.37 * c); dens[c] = 1.0 + 0.2 * std::cos(0.11 * c); }
  std::vector<std::uint8_t> state(n, 0);
  using Reg = SmagorinskyOmega<double, rheology::PerCellFields<double>>;
  using Flagged = SmagorinskyOmega<double, rheology::PerCellFields<double>, rheology::CellFlags>;
  const Reg a{1e-3, 3 * 0.17 * 0.17, 0.5 + 1e-9, 1e3, {mult.data(), dens.data()}, {}};
  ScalarOnly<Flagged> b;
  static_cast<Flagged&>(b) = Flagged{1e-3, 3 * 0.17 * 0.17, 0.5 + 1e-9, 1e3, {mult.data(), dens.data()}, {state.data()}};
  run_pair<double>(a, b, CollisionModel::trt, 400, 1e-12);
}

namespace {

// A coverage of the box x0..x0+len-1, z0..z1, every y (default: the lower part of the column, x
// 3..20, z 1..12): solid fraction 0.05..0.65 varying from cell to cell, the solid moving at
// u_s = (0.01, 0, -0.005).
psm::SolidCoverage make_coverage(const Grid& g, int x0 = 3, std::uint32_t len = 18, int z0 = 1, int z1 = 12) {
  psm::SolidCoverage cov;
  std::uint32_t slot = 0;
  for (int z = z0; z <= z1; ++z)
    for (int y = 1; y <= ny; ++y) {
      cov.covered.push_back({g.index(x0, y, z), len, slot});
      slot += len;
    }
  cov.resize(slot);
  const double us[3] = {0.01, 0.0, -0.005};
  for (std::uint32_t k = 0; k < slot; ++k) {
    const double E = 0.35 + 0.3 * std::sin(0.7 * k);
    cov.E[k] = E;
    for (int a = 0; a < 3; ++a) cov.EU[a][k] = E * us[a];
    const int ab[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
    for (int a = 0; a < 6; ++a) cov.EUU[a][k] = E * us[ab[a][0]] * us[ab[a][1]];
  }
  return cov;
}

}  // namespace

// Runs a (register path) and b (scalar path) 200 steps with the same coverage attached; the same
// flags, mass and populations, and the same slot outputs, to round-off.
template <class A, class B>
void run_covered_pair(A& a, B& b, psm::Weighting weighting, psm::SolidCoverage ca, psm::SolidCoverage cb) {
  ca.weighting = cb.weighting = weighting;
  a.attach_coverage(&ca);
  b.attach_coverage(&cb);
  start(a);
  start(b);
  double qmax = 0.0, dq = 0.0;
  for (int k = 0; k < 200; ++k) {
    a.step();
    b.step();
    for (std::size_t s = 0; s < ca.slots; ++s) {
      qmax = std::max(qmax, std::fabs(ca.q[s]));
      dq = std::max(dq, std::fabs(ca.q[s] - cb.q[s]));
      for (int d = 0; d < 3; ++d) dq = std::max(dq, std::fabs(ca.m[d][s] - cb.m[d][s]));
    }
  }
  a.attach_coverage(nullptr);
  b.attach_coverage(nullptr);
  const Diff d = compare(a, b);
  EXPECT_EQ(d.flag_mismatch, 0u);
  EXPECT_LT(d.mass, 1e-12);
  EXPECT_LT(d.population, 1e-12);
  EXPECT_GT(qmax, 0.01) << "covered cells must have been updated with the solid term";
  EXPECT_LT(dq, 1e-12) << "the particles' momentum exchange outputs";
}

TEST(FreeSurfaceRegisterPath, CoveredLiquidCellsEqualScalarPathDouble) {
  // covered liquid cells take the PSM collision in registers; the scalar path does them one by one
  const int n = box().grid().cells();
  std::vector<double> omega(n, 1.0 / 0.52);
  for (auto weighting : {psm::Weighting::solid_fraction, psm::Weighting::noble_torczynski}) {
    FreeSurfaceSolver<double, ConstantOmega<double>> a(box(), params(CollisionModel::trt), {1.0 / 0.52});
    FreeSurfaceSolver<double, FieldOmega<double>> b(box(), params(CollisionModel::trt), {omega.data()});
    run_covered_pair(a, b, weighting, make_coverage(a.grid()), make_coverage(b.grid()));
  }
}

TEST(FreeSurfaceRegisterPath, CoveredInterfaceCellsEqualScalarPathDouble) {
  // the coverage over the column's top (x 1..20, z 14..20): its surface layer is runs of covered
  // interface cells, updated in registers with the solid term and the fluid share phi
  const int n = box().grid().cells();
  std::vector<double> omega(n, 1.0 / 0.52);
  for (bool normal_rule : {false, true}) {
    reconstruction = normal_rule ? fs::Reconstruction::gas_and_normal : fs::Reconstruction::gas_links;
    FreeSurfaceSolver<double, ConstantOmega<double>> a(box(), params(CollisionModel::trt), {1.0 / 0.52});
    FreeSurfaceSolver<double, FieldOmega<double>> b(box(), params(CollisionModel::trt), {omega.data()});
    run_covered_pair(a, b, psm::Weighting::solid_fraction, make_coverage(a.grid(), 1, 20, 14, 20),
                     make_coverage(b.grid(), 1, 20, 14, 20));
  }
  reconstruction = fs::Reconstruction::gas_links;
}

TEST(FreeSurfaceRegisterPath, CoveredLiquidCellsWithStateBytesEqualScalarPathDouble) {
  // Smagorinsky with state bytes on covered cells: the covered runs of 18 cells end in partial
  // registers (18 = 2 x 8 + 2 with AVX-512, 4 x 4 + 2 with AVX), which take the register form when
  // the register's window lies within the span; their lanes past the run write state bytes that
  // the cells after them overwrite. Every active cell's byte must equal the scalar path's.
  const int n = box().grid().cells();
  std::vector<std::uint8_t> sa(n, 0), sb(n, 0);
  FreeSurfaceSolver<double, Les> ra(box(), params(CollisionModel::trt), clamping_les(sa.data()));
  FreeSurfaceSolver<double, ScalarOnly<Les>> rb(box(), params(CollisionModel::trt), clamping_les_scalar(sb.data()));
  run_covered_pair(ra, rb, psm::Weighting::solid_fraction, make_coverage(ra.grid()), make_coverage(rb.grid()));
  EXPECT_EQ(compare_state_bytes(ra, sa, sb).differ, 0u);
}
