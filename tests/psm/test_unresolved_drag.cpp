// Spheres a few cells across at the slope case's lattice (dx 1 cm, water, Smagorinsky 0.17, dt from
// u_lb at 6 m/s), under the drag closure (coupling/psm/drag_closure.hpp):
//  - seepage through a packed bed of fixed d = 2.4-cell spheres against Ergun (1952), at three
//    lattice velocities (the partially saturated cells' own drag, B = E, gives 1-3% of Ergun's
//    seepage, in proportion to dt: measured by the DISABLED_ case, docs/psm.md);
//  - a single sphere settling in a closed column against the closure's isolated-sphere terminal
//    velocity (Dallavalle's C_d, which Di Felice's law reduces to at voidage 1).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <utility>
#include <vector>

#include "coupling/psm/voidage_field.hpp"
#include "dem/packing.hpp"
#include "psm_fixture.hpp"

using namespace psmtest;

namespace {

struct Seepage {
  double U;        // superficial velocity [m/s], mean u_z over a clear cross-section
  double G;        // drag per bed volume [Pa/m]: the spheres' drag / (A L_bed)
  double eps;      // bed porosity
  double U_ergun;  // superficial velocity Ergun gives for G at the bed's porosity
  double U_closure;  // the superficial velocity at which the closure's drag, sphere by sphere at its own
                     // voidage, sums to G (0 without closure)
  long steps;
};

// Ergun (1952): G = 150 mu (1-eps)^2 U / (eps^3 d^2) + 1.75 rho (1-eps) U^2 / (eps^3 d), solved for U.
double ergun_velocity(double G, double eps, double d, double rho, double mu) {
  const double a = 1.75 * rho * (1.0 - eps) / (eps * eps * eps * d);
  const double b = 150.0 * mu * (1.0 - eps) * (1.0 - eps) / (eps * eps * eps * d * d);
  return (-b + std::sqrt(b * b + 4.0 * a * G)) / (2.0 * a);
}

// A column W x W cells (no-slip side walls), periodic along z: a bed of spheres of diameter d [m]
// packed (dem/packing.hpp) into its lower Hb cells, clear water above; the water driven down by a
// body acceleration a [m/s^2]. dx [m], u_lb the lattice velocity of max_velocity 6 m/s.
// One thread: these are physics tests of small boxes (the threaded paths have their own tests,
// tests/threads); under ctest -j2 two threaded tests oversubscribe the cores tenfold in time.
struct OneThread {
  int saved = omp_get_max_threads();
  OneThread() { omp_set_num_threads(1); }
  ~OneThread() { omp_set_num_threads(saved); }
};

Seepage seepage(double dx, double d, int W, int Hb, int Hc, double a, double u_lb, bool les,
                coupling::psm::DragModel drag) {
  const OneThread one;
  const double rho = 1000.0, nu = 1e-6, umax = 6.0;
  const double dt = u_lb * dx / umax;
  const lbm::UnitConverter units(dx, dt, rho);
  const double nu_lb = nu * dt / (dx * dx);
  // packing
  std::vector<dem::Material> mats = {material(2000.0), material(2000.0)};
  dem::PackingSpec ps;
  ps.box_size = {W * dx, W * dx, Hb * dx};
  const double target = 0.6 * ps.box_size.x * ps.box_size.y * ps.box_size.z;
  ps.n_breakable = int(target / (pi / 6.0 * d * d * d));
  ps.d_breakable = d;
  ps.d_unbreakable = d;
  ps.seed = 7;
  // one packing for every run of a size (settling it is most of this test's time)
  static std::map<std::pair<double, double>, dem::PackingResult> cache;
  const auto key = std::make_pair(dx, d);
  if (!cache.count(key)) cache[key] = dem::pack_release_box(mats, ps);
  const dem::PackingResult& pk = cache[key];
  double Vs = 0.0;
  for (const auto& p : pk.particles) Vs += 4.0 / 3.0 * pi * p.radius * p.radius * p.radius;
  const double A = (W * dx) * (W * dx);
  const double Lb = pk.surface_height;
  const double eps = 1.0 - Vs / (A * Lb);

  lbm::FluidParams fp;
  fp.model = lbm::CollisionModel::trt;
  fp.tau = 0.5 + 3.0 * nu_lb;
  fp.gravity = {0.0, 0.0, -a * dt * dt / dx};
  if (les) {
    fp.rheology.smagorinsky = true;
    fp.rheology.smagorinsky_constant = 0.17;
  }
  const int H = Hb + Hc;
  lbm::FluidSolver<double> fluid(box(W, W, H, {false, false, true}), fp);
  auto dem = dem_system(2000.0, {0, 0, 0});
  for (auto p : pk.particles) {
    p.material = 0;
    dem->add_particle(p);
  }
  coupling::CouplingParams cp;
  cp.move_particles = false;
  cp.psm.subcells = 3;
  cp.psm.drag.model = drag;
  cp.psm.viscosity = rho * nu;
  coupling::CoupledStep<double> cs(fluid, *dem, units, cp);
  const int zc = Hb + Hc / 2;
  double U = 0.0, U_old = 0.0, Fz = 0.0;
  long s = 0;
  const long max_steps = long(2.0 / dt);
  for (; s < max_steps; ++s) {
    cs.step();
    if (s % 100 == 99) {
      double sum = 0.0;
      for (int y = 1; y <= W; ++y)
        for (int x = 1; x <= W; ++x) sum += fluid.velocity(fluid.grid().index(x, y, zc))[2];
      U = -units.velocity_to_si(sum / (double(W) * W));
      Fz = 0.0;
      for (const auto& f : cs.hydro_force()) Fz -= f.z;
      if (s > 1000 && std::abs(U - U_old) < 1e-5 * std::abs(U)) break;
      U_old = U;
    }
  }
  // The spheres take the drag and the buoyancy -rho V a of the driving acceleration (a stands in for
  // gravity: the solid term hands each sphere the body force on the liquid it displaces). Ergun's
  // gradient is the one beyond that hydrostatic part, so the drag alone: Fz + rho a V_s.
  const double G = (Fz + rho * a * Vs) / (A * Lb);
  double U_closure = 0.0;
  if (drag != coupling::psm::DragModel::resolved) {
    const auto& ev = cs.psm().closure_voidage();
    auto G_of = [&](double u) {
      double g = 0.0;
      for (std::size_t i = 0; i < ev.size(); ++i)
        g += coupling::psm::di_felice_beta(d, u, ev[i], rho, rho * nu) / ev[i] * u;
      return g / (A * Lb);
    };
    double lo = 0.0, hi = 10.0;
    for (int it = 0; it < 100; ++it) (G_of(0.5 * (lo + hi)) < G ? lo : hi) = 0.5 * (lo + hi);
    U_closure = 0.5 * (lo + hi);
  }
  std::printf("  closure: %zu spheres of %zu, mean k %.3g, mean voidage %.3f\n", cs.psm().stats().closure_spheres,
              pk.particles.size(), cs.psm().stats().closure_weight_mean, cs.psm().stats().closure_porosity_mean);
  return {U, G, eps, ergun_velocity(G, eps, d, rho, rho * nu), U_closure, s};
}

}  // namespace

// Tolerances:
//  - dt: the closure's drag depends on dt only through its explicit lag (the weight k of one step
//    from the last step's fluid); measured 0.07% apart over u_lb 0.05-0.15, asserted 1%. The
//    resolved path differs by 3x over the same range.
//  - the lattice against its closure (the same spheres and voidages, the slip taken as the
//    superficial velocity): measured +3.1%, from the slip the lattice gives at the sphere's centre,
//    below the section's mean. Asserted within 6%.
//  - against Ergun at the bed's porosity: Di Felice and Ergun differ by 7% at eps = 0.41, Re 2900,
//    and the spheres by the walls and in the top layer have a larger voidage than the bed's mean
//    (mean 0.445 against 0.409); measured +15%. Asserted within 20%: a grey-cell drag (1.4%) or a
//    law off by its eps^-chi (a factor 1.5 for 10% in eps) fails.
TEST(PsmUnresolvedDrag, PackedBedSeepageAgainstErgunAtThreeLatticeVelocities) {
  std::vector<Seepage> r;
  for (double u_lb : {0.05, 0.1, 0.15}) {
    r.push_back(seepage(0.01, 0.024, 20, 20, 12, 5.0, u_lb, true, coupling::psm::DragModel::di_felice));
    std::printf("u_lb %.2f: U %.4g m/s, G %.4g Pa/m, eps %.3f, Ergun U %.4g m/s (U/U_E %.3f), closure U %.4g "
                "(U/U_c %.3f), %ld steps\n", u_lb, r.back().U, r.back().G, r.back().eps, r.back().U_ergun,
                r.back().U / r.back().U_ergun, r.back().U_closure, r.back().U / r.back().U_closure, r.back().steps);
  }
  for (const auto& x : r) {
    EXPECT_NEAR(x.U / r[1].U, 1.0, 0.01);
    EXPECT_NEAR(x.U / x.U_closure, 1.0, 0.06);
    EXPECT_NEAR(x.U / x.U_ergun, 1.0, 0.20);
  }
}

// The partially saturated cells' own drag on the same bed (docs/psm.md): seepage at 1-3% of Ergun's,
// in proportion to dt. A measurement, not a test (the reason for the closure).
TEST(PsmUnresolvedDrag, DISABLED_ResolvedDragOfThePackedBed) {
  for (double u_lb : {0.05, 0.1, 0.15}) {
    const Seepage x = seepage(0.01, 0.024, 20, 20, 12, 5.0, u_lb, true, coupling::psm::DragModel::resolved);
    std::printf("resolved, u_lb %.2f: U %.4g m/s, Ergun U %.4g m/s (U/U_E %.4f)\n", u_lb, x.U, x.U_ergun,
                x.U / x.U_ergun);
  }
}

namespace {

struct Fall {
  double v;    // mean settling velocity over the last third of the fall [m/s]
  double v_t;  // the closure's isolated terminal velocity [m/s]
};

// A sphere of diameter d [m] and density rho_s released at rest near the top of a closed water
// column W x W x H cells (dx 1 cm), falling under gravity. rho_factor, mu_factor: the liquid's density
// and viscosity over water's in every cell (the per-cell fields the fines set, Eq. 1-4).
Fall fall(double d, double rho_s, int W, int H, double u_lb, double rho_factor = 1.0, double mu_factor = 1.0) {
  const OneThread one;
  const double dx = 0.01, rho = 1000.0, nu = 1e-6, g = 9.81;
  const double dt = u_lb * dx / 6.0;
  const lbm::UnitConverter units(dx, dt, rho);
  lbm::FluidParams fp;
  fp.model = lbm::CollisionModel::trt;
  fp.tau = 0.5 + 3.0 * nu * dt / (dx * dx);
  const double g_lb = g * dt * dt / dx;
  fp.gravity = {0.0, 0.0, -g_lb};
  fp.rheology.smagorinsky = true;
  fp.rheology.smagorinsky_constant = 0.17;
  fp.rheology.per_cell_fields = rho_factor != 1.0 || mu_factor != 1.0;
  lbm::FluidSolver<double> fluid(box(W, W, H, {false, false, false}), fp);
  if (fp.rheology.per_cell_fields)
    for (int z = 1; z <= H; ++z)
      for (int y = 1; y <= W; ++y)
        for (int x = 1; x <= W; ++x) {
          fluid.set_fluid_density(fluid.grid().index(x, y, z), rho_factor);
          fluid.set_viscosity_multiplier(fluid.grid().index(x, y, z), mu_factor);
        }
  fluid.initialize([&](int, int, int z, double& r, std::array<double, 3>& u) {
    r = 1.0 + 3.0 * g_lb * (0.5 * H - (z - 0.5));
    u = {0, 0, 0};
  });
  auto dem = dem_system(rho_s, {0, 0, -g});
  dem->add_particle({at(units, 0.5 * W + 0.3, 0.5 * W + 0.1, H - 8.0), 0.5 * d, 0, false});
  coupling::CouplingParams cp;
  cp.psm.subcells = 3;
  cp.psm.drag.model = coupling::psm::DragModel::di_felice;
  cp.psm.viscosity = rho * nu;
  coupling::CoupledStep<double> cs(fluid, *dem, units, cp);
  const double z_start = units.length_to_si(H - 8.0 - 0.5), z_end = units.length_to_si(8.0);
  const double fall_len = z_start - z_end;
  double t0 = -1, z0 = 0;
  long s = 0;
  for (; s < long(5.0 / dt); ++s) {
    cs.step();
    const double z = dem->particles().x[0].z;
    if (t0 < 0 && z < z_start - 2.0 * fall_len / 3.0) { t0 = s * dt; z0 = z; }
    if (z < z_end) break;
  }
  const double v = (z0 - dem->particles().x[0].z) / (s * dt - t0);
  // (rho_s - rho_f) g V = (pi/8) C_d rho_f d^2 v^2, C_d = (0.63 + 4.8/sqrt(Re))^2: solved for v
  const double rf = rho * rho_factor, mu = rho * nu * mu_factor;
  double v_t = 0.1;
  for (int it = 0; it < 200; ++it) {
    const double cd = std::pow(0.63 + 4.8 / std::sqrt(rf * v_t * d / mu), 2.0);
    v_t = std::sqrt((rho_s - rf) * g * (d / 6.0) * 8.0 / (cd * rf));
  }
  return {v, v_t};
}

}  // namespace

// Tolerance: the sphere drags the liquid of its own cells along, so the slip the lattice gives at its
// centre is below its velocity against the still water and it settles faster than the closure's
// terminal velocity. Estimate: the liquid crossing the sphere's kernel (side L = d) in L / v takes
// the drag's momentum, a speed of about (1/2) C_d (pi/4) d^2 / L^2 v = 0.18 v at C_d = 0.45, i.e. a
// slip 18% low and, at C_d ~ const, a settling speed up to 9% high; measured +5.6 to +6.2%. The bar:
// within 12%, and the same at u_lb 0.1 and 0.2 within 2% (measured 0.6% over 0.05-0.15).
TEST(PsmUnresolvedDrag, SettlingSphereReachesTheClosuresTerminalVelocity) {
  std::vector<Fall> f;
  for (double u_lb : {0.1, 0.2}) {
    f.push_back(fall(0.024, 2000.0, 16, 110, u_lb));
    std::printf("u_lb %.2f: settling %.4g m/s, closure terminal %.4g m/s (ratio %.3f)\n", u_lb, f.back().v,
                f.back().v_t, f.back().v / f.back().v_t);
  }
  for (const auto& x : f) {
    EXPECT_NEAR(x.v / x.v_t, 1.0, 0.12);
    EXPECT_NEAR(x.v / f[0].v, 1.0, 0.02);
  }
}

// The fines' lever on a grain (issue 24, cause 2): in a liquid 1.5 times as dense and 50 times as
// viscous as water (a fines-laden fluid, Eq. 1-4, set cell by cell) the buoyancy takes rho_f and the
// drag rho_f and mu_f, so the grain settles at the closure's terminal velocity for that liquid.
// Tolerances: the self-induced slip of the test above grows with C_d (0.45 in water, 0.62 here: the
// estimate gives up to 12.5% on the velocity; measured +10.9%), so 15% on the velocity; and 6% on
// the ratio to water (measured +4.6%): a closure that took water's density for the buoyancy would be
// off by 40% in the ratio, one that took water's viscosity for the drag by 17%.
TEST(PsmUnresolvedDrag, FinesLadenLiquidSlowsTheGrainAsTheClosureSays) {
  const Fall w = fall(0.024, 2000.0, 16, 110, 0.1);
  const Fall f = fall(0.024, 2000.0, 16, 110, 0.1, 1.5, 50.0);
  std::printf("water: %.4g (closure %.4g); fines-laden: %.4g (closure %.4g) m/s; ratio %.4f against %.4f\n", w.v, w.v_t,
              f.v, f.v_t, f.v / w.v, f.v_t / w.v_t);
  EXPECT_NEAR(f.v / f.v_t, 1.0, 0.15);
  EXPECT_NEAR((f.v / w.v) / (f.v_t / w.v_t), 1.0, 0.06);
}

// The voidage tables kept only up to a limit (coupling/psm/voidage_field.hpp, set_limit): every box
// within the limit sums to the bits of the whole-grid table, and both to the blocks' brute-force
// sum (the deposits of solid volume and the liquid flags of a small grid, seeded pseudo-randomly).
TEST(PsmUnresolvedDrag, VoidageTablesUpToALimitGiveTheWholeTablesBoxSums) {
  const lbm::Grid g(21, 14, 17);
  std::vector<lbm::Span> spans;
  for (int z = 1; z <= g.nz; ++z)
    for (int y = 1; y <= g.ny; ++y) spans.push_back({g.index(1, y, z), std::uint32_t(g.nx)});
  std::vector<std::uint8_t> flags(g.cells(), 0);
  std::uint32_t s = 12345u;
  auto rnd = [&] { s = s * 1664525u + 1013904223u; return double(s >> 8) / double(1u << 24); };
  for (int z = 1; z <= g.nz; ++z)
    for (int y = 1; y <= g.ny; ++y)
      for (int x = 1; x <= g.nx; ++x) flags[g.index(x, y, z)] = rnd() < 0.7 ? 1 : 0;
  struct Deposit { int b[3]; double f[3], v; };
  std::vector<Deposit> deps;
  for (int i = 0; i < 60; ++i)
    deps.push_back({{int(rnd() * 11) - 1, int(rnd() * 7) - 1, int(rnd() * 9) - 1}, {rnd(), rnd(), rnd()}, 1.0 + rnd()});
  auto build = [&](coupling::psm::BlockSums& solid, coupling::psm::BlockSums& liquid, const int* limit) {
    solid.resize(g);
    liquid.resize(g);
    if (limit) { solid.set_limit(limit); liquid.set_limit(limit); }
    solid.clear(false);
    liquid.clear(false);
    for (const Deposit& d : deps) solid.deposit(d.b, d.f, d.v);
    liquid.add_flags(spans, g, flags.data(), 1, false);
    solid.integrate(false);
    liquid.integrate(false);
  };
  coupling::psm::BlockSums sw, lw, sl, ll;
  const int limit[3] = {6, 4, 5};  // of 11 x 7 x 9 blocks
  build(sw, lw, nullptr);
  build(sl, ll, limit);
  int boxes = 0;
  for (int a = -1; a <= limit[0]; a += 2)
    for (int b = a; b <= limit[0]; b += 3)
      for (int c = -1; c <= limit[1]; ++c)
        for (int e = -1; e <= limit[2]; e += 2) {
          const int lo[3] = {a, c, e}, hi[3] = {b, limit[1], std::min(e + 2, limit[2])};
          EXPECT_EQ(sl.box(lo, hi), sw.box(lo, hi));
          EXPECT_EQ(ll.box(lo, hi), lw.box(lo, hi));
          // the liquid cells of the box by brute force (the flags' count is exact in doubles)
          double n = 0.0;
          for (int z = 1; z <= g.nz; ++z)
            for (int y = 1; y <= g.ny; ++y)
              for (int x = 1; x <= g.nx; ++x) {
                const int q[3] = {(x - 1) / 2, (y - 1) / 2, (z - 1) / 2};
                bool in = true;
                for (int k = 0; k < 3; ++k) in = in && q[k] >= std::max(lo[k], 0) && q[k] <= hi[k];
                if (in && flags[g.index(x, y, z)]) n += 1.0;
              }
          EXPECT_EQ(ll.box(lo, hi), n);
          ++boxes;
        }
  EXPECT_GT(boxes, 100);
}
