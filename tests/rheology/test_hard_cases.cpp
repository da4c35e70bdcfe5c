// Hard cases that must stay numerically stable (issue 4): finite fields, bounded velocity and
// conserved mass, plus an analytic check where one exists. CI-sized boxes.
#include <gtest/gtest.h>

#include <cmath>

#include "lbm/rheology/cell_policies.hpp"
#include "lbm/rheology/smagorinsky.hpp"
#include "lbm/units.hpp"
#include "rheology_test_util.hpp"

using namespace lbm;

namespace {

struct Health {
  bool finite = true;
  double umax = 0, mass = 0;
};

template <class T>
Health health(const FluidSolver<T>& s) {
  Health h;
  const Grid& g = s.grid();
  for (int z = 1; z <= g.nz; ++z)
    for (int y = 1; y <= g.ny; ++y)
      for (int x = 1; x <= g.nx; ++x) {
        const std::size_t c = g.index(x, y, z);
        if (s.geometry().is_solid(c)) continue;
        const double r = s.density(c);
        const auto u = s.velocity(c);
        if (!std::isfinite(r) || !std::isfinite(u[0]) || !std::isfinite(u[1]) || !std::isfinite(u[2])) h.finite = false;
        h.umax = std::fmax(h.umax, std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
        h.mass += r;
      }
  return h;
}

// Closed box, lid (wall id 1) at z = N + 1/2 moving along x.
Geometry cavity(int n) { return Geometry(Grid(n, n, n), {false, false, false}, {0, 0, 0, 0, 0, 1}); }

// Runs `steps`, checking health every `every` steps; returns the worst state seen.
template <class T>
Health run_checked(FluidSolver<T>& s, long steps, long every, double m0, double* max_dm) {
  Health worst;
  *max_dm = 0;
  for (long k = 0; k < steps; k += every) {
    for (long j = 0; j < every; ++j) s.step();
    const Health h = health(s);
    worst.finite = worst.finite && h.finite;
    worst.umax = std::fmax(worst.umax, h.umax);
    *max_dm = std::fmax(*max_dm, std::fabs(h.mass - m0) / m0);
    if (!h.finite) break;
  }
  return worst;
}

}  // namespace

TEST(HardCases, WaterCavityAtHighReynoldsIsRefusedWithoutLesAndStableWithIt) {
  // Water (nu = 1e-6 m^2/s) in a 0.24 m cavity at dx = 1.5 cm, lid at 3 m/s: u_lb = 0.1 gives
  // dt = 5e-4 s and tau - 1/2 = 3 nu dt/dx^2 = 6.7e-6; Re = U L/nu = 7.2e5.
  const rtest::Threads serial(1);
  const int N = 16;
  const double dx = 0.015, U = 3.0, nu = 1e-6;
  const auto uc = UnitConverter::from_lattice_velocity(dx, U, 0.1, 1000.0);
  const double Re = U * N * dx / nu;
  ASSERT_GE(Re, 1e4);
  // Without LES the scene is refused, saying why and what to change.
  try {
    check_stability(uc, nu, U, CollisionModel::trt, false);
    ADD_FAILURE() << "the scene without LES was accepted";
  } catch (const UnitsError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("smagorinsky"), std::string::npos) << m;
    EXPECT_NE(m.find("tau - 1/2"), std::string::npos) << m;
  }
  const auto rep = check_stability(uc, nu, U, CollisionModel::trt, true);
  EXPECT_NEAR(rep.tau - 0.5, 6.6667e-6, 1e-9);

  FluidParams p;
  p.tau = rep.tau;
  p.rheology.smagorinsky = true;
  p.rheology.smagorinsky_constant = 0.17;
  FluidSolver<double> s(cavity(N), p);
  const double Ulb = uc.velocity_to_lattice(U);
  s.set_wall_velocity(1, {Ulb, 0.0, 0.0});
  const double m0 = health(s).mass;
  double dm;
  const Health h = run_checked(s, 3000, 500, m0, &dm);  // ~19 lid transits
  std::printf("LES cavity Re %.2g: finite %d, max|u|/U %.3f, mass drift %.2e, clamped %zu\n", Re, int(h.finite),
              h.umax / Ulb, dm, s.rheology_stats().clamped());
  EXPECT_TRUE(h.finite);
  EXPECT_LT(h.umax, 1.5 * Ulb);
  EXPECT_LT(dm, 1e-10);
  // The LES is what carries the flow: the eddy viscosity under the lid dwarfs the molecular one.
  double tau_lid = 0;
  {
    double f[19], seq[19], rho, u[3];
    const double F[3] = {0, 0, 0};
    rtest::pre_collision(s, N / 2, N / 2, N - 1, f);
    rtest::macro(f, F, rho, u, seq);
    tau_lid = 1.0 / make_smagorinsky<double>(p.tau, 0.17)(0, f, seq, rho, u, F);
  }
  std::printf("eddy / molecular viscosity under the lid: %.0f\n", (tau_lid - p.tau) / (p.tau - 0.5));
  EXPECT_GT((tau_lid - p.tau) / (p.tau - 0.5), 100.0);
}

TEST(HardCases, BinghamMostlyUnyieldedFlowsAsTheCappedNewtonianFluid) {
  // Gravity-driven channel whose wall stress rho g h is below the yield stress: the whole domain
  // is unyielded and sits at the cap, so the bi-viscous fluid is Newtonian with mu_max:
  //   u(y) = g (h^2 - y^2) / (2 mu_max)   (walls at y = +-h).
  const rtest::Threads serial(1);
  const int H = 32;
  const double h = 0.5 * H, g = 1e-5, mp = 0.05, mu_max = 5.0;
  FluidParams p;
  p.tau = 0.8;
  p.gravity = {g, 0, 0};
  p.rheology.model = RheologyModel::bingham;
  p.rheology.yield_stress = 1.5 * g * h;  // 1.5 x the wall stress
  p.rheology.plastic_viscosity = mp;
  p.rheology.viscosity_cap = mu_max;
  FluidSolver<double> s(rtest::channel(1, 1, H), p);
  const double m0 = health(s).mass;
  rtest::run_to_steady(s, 1e-16, 200000, 500);
  const auto u = rtest::profile_x(s);
  double e2 = 0, n2 = 0;
  for (int z = 1; z <= H; ++z) {
    const double y = z - 0.5 * (H + 1), ua = g * (h * h - y * y) / (2.0 * mu_max);
    e2 += (u[z - 1] - ua) * (u[z - 1] - ua);
    n2 += ua * ua;
  }
  const Health hh = health(s);
  const auto st = s.rheology_stats();
  std::printf("unyielded Bingham: L2 vs capped Newtonian %.2e, capped %zu of %zu\n", std::sqrt(e2 / n2), st.capped, st.cells);
  EXPECT_TRUE(hh.finite);
  EXPECT_EQ(st.capped, st.cells);  // every cell at the cap
  EXPECT_EQ(st.clamped(), 0u);
  EXPECT_LT(std::sqrt(e2 / n2), 1e-3);
  EXPECT_LT(std::fabs(hh.mass - m0) / m0, 1e-12);
}

TEST(HardCases, BinghamCavityWithMostCellsUnyieldedStaysStable) {
  // A lid drags a strongly yield-stress fluid: only a thin layer under the lid yields.
  const rtest::Threads serial(1);
  const int N = 16;
  const double U = 0.1, mp = 0.02;
  FluidParams p;
  p.tau = 0.5 + 3 * mp;
  p.rheology.model = RheologyModel::bingham;
  p.rheology.plastic_viscosity = mp;
  p.rheology.yield_stress = 2e-3;  // Bn = tau_0 N/(mu_p U) = 16
  p.rheology.viscosity_cap = 100 * mp;
  FluidSolver<double> s(cavity(N), p);
  s.set_wall_velocity(1, {U, 0, 0});
  const double m0 = health(s).mass;
  double dm;
  const Health h = run_checked(s, 3000, 500, m0, &dm);
  const auto st = s.rheology_stats();
  // Velocity in the lower quarter of the box (the unyielded bulk): nearly at rest.
  double ulow = 0;
  for (int z = 1; z <= N / 4; ++z)
    for (int y = 1; y <= N; ++y)
      for (int x = 1; x <= N; ++x) ulow = std::fmax(ulow, std::fabs(s.velocity(s.grid().index(x, y, z))[0]));
  std::printf("Bingham cavity: finite %d, max|u|/U %.3f, capped %zu of %zu, lower-quarter max|u|/U %.2e, mass drift %.1e\n",
              int(h.finite), h.umax / U, st.capped, st.cells, ulow / U, dm);
  EXPECT_TRUE(h.finite);
  EXPECT_LT(h.umax, 1.05 * U);
  EXPECT_GT(st.capped, st.cells / 2);
  EXPECT_LT(ulow, 0.05 * U);
  EXPECT_LT(dm, 1e-10);
}

TEST(HardCases, ImpulsiveStartToLatticeVelocityPointTwo) {
  // A Herschel-Bulkley fluid with LES at rest; the lid jumps to u = 0.2 at t = 0.
  const rtest::Threads serial(1);
  const int N = 12;
  const double U = 0.2;
  FluidParams p;
  p.tau = 0.6;
  p.rheology.model = RheologyModel::herschel_bulkley;
  p.rheology.yield_stress = 1e-4;
  p.rheology.consistency = 0.01;
  p.rheology.flow_index = 0.6;
  p.rheology.viscosity_cap = 1.0;
  p.rheology.smagorinsky = true;
  p.rheology.smagorinsky_constant = 0.17;
  FluidSolver<double> s(cavity(N), p);
  s.set_wall_velocity(1, {U, 0, 0});
  const double m0 = health(s).mass;
  double dm;
  const Health h = run_checked(s, 1200, 100, m0, &dm);
  std::printf("impulsive start: finite %d, max|u|/U %.3f, mass drift %.1e, clamped %zu\n", int(h.finite), h.umax / U, dm,
              s.rheology_stats().clamped());
  EXPECT_TRUE(h.finite);
  EXPECT_LT(h.umax, 1.25 * U);
  EXPECT_LT(dm, 1e-10);
}

namespace {

// Two-layer Couette flow: cells z <= H/2 have kinematic viscosity nu1, the others nu2; the
// kinematic shear stress s = nu du/dz is uniform, the interface is the face z = H/2 + 1/2:
//   s = U / (h1/nu1 + h2/nu2),  h1 = h2 = H/2;  u = s h/nu1 below, U - s (H - h)/nu2 above.
double two_layer_u(double hz, int H, double U, double nu1, double nu2) {
  const double h1 = 0.5 * H, sig = U / (h1 / nu1 + h1 / nu2);
  return hz <= h1 ? sig * hz / nu1 : U - sig * (H - hz) / nu2;
}

double two_layer_l2(FluidSolver<double>& s, int H, double U, double nu1, double nu2, double* umax_seen) {
  const double h1 = 0.5 * H, sig = U / (h1 / nu1 + h1 / nu2);
  // start 20% off the answer so that the test sees the profile converge to it
  s.initialize([&](int, int, int z, double& rho, std::array<double, 3>& u) {
    rho = 1.0;
    u = {0.8 * two_layer_u(z - 0.5, H, U, nu1, nu2), 0, 0};
  });
  rtest::run_to_steady(s, 1e-15, 400000, 1000);
  const auto u = rtest::profile_x(s);
  double e2 = 0, n2 = 0;
  *umax_seen = 0;
  for (int z = 1; z <= H; ++z) {
    const double hz = z - 0.5;
    const double ua = hz <= h1 ? sig * hz / nu1 : U - sig * (H - hz) / nu2;
    e2 += (u[z - 1] - ua) * (u[z - 1] - ua);
    n2 += ua * ua;
    *umax_seen = std::fmax(*umax_seen, std::fabs(u[z - 1]));
  }
  return std::sqrt(e2 / n2);
}

}  // namespace

TEST(HardCases, FiftyTimesViscosityJumpOverOneCell) {
  // A fines-laden layer (viscosity multiplier 50) under water-like fluid, sheared by the lid.
  const rtest::Threads serial(1);
  const int H = 16;
  const double U = 0.05, nu_w = 1e-2;
  FluidParams p;
  p.tau = 0.5 + 3 * nu_w;
  p.rheology.per_cell_fields = true;
  FluidSolver<double> s(rtest::channel(1, 1, H), p);
  for (int z = 1; z <= H / 2; ++z) s.set_viscosity_multiplier(s.grid().index(1, 1, z), 50.0);
  s.set_wall_velocity(1, {U, 0, 0});
  const double m0 = health(s).mass;
  double um;
  const double l2 = two_layer_l2(s, H, U, 50 * nu_w, nu_w, &um);
  const Health h = health(s);
  std::printf("50x viscosity jump: L2 vs two-layer Couette %.2e, mass drift %.1e\n", l2, std::fabs(h.mass - m0) / m0);
  EXPECT_TRUE(h.finite);
  EXPECT_LE(um, U * (1 + 1e-9));
  EXPECT_LT(l2, 1e-2);
  EXPECT_LT(std::fabs(h.mass - m0) / m0, 1e-12);
}

TEST(HardCases, DensityJumpOverOneCell) {
  // rho_f = 2.5 in the lower layer (fines, DESIGN 5.6): its kinematic viscosity is mu/rho_f.
  // The populations carry the kinematic field, so the kinematic stress nu du/dz is what is
  // continuous across the jump (the documented approximation of DESIGN 5.6).
  const rtest::Threads serial(1);
  const int H = 16;
  const double U = 0.05, nu_w = 1e-2, rho_f = 2.5;
  FluidParams p;
  p.tau = 0.5 + 3 * nu_w;
  p.rheology.per_cell_fields = true;
  p.rheology.smagorinsky = true;  // and with the LES on top
  p.rheology.smagorinsky_constant = 0.05;
  FluidSolver<double> s(rtest::channel(1, 1, H), p);
  for (int z = 1; z <= H / 2; ++z) s.set_fluid_density(s.grid().index(1, 1, z), rho_f);
  s.set_wall_velocity(1, {U, 0, 0});
  s.initialize([&](int, int, int z, double& rho, std::array<double, 3>& u) {
    rho = 1.0;
    u = {two_layer_u(z - 0.5, H, U, nu_w / rho_f, nu_w), 0, 0};
  });
  const double m0 = health(s).mass;
  rtest::run_to_steady(s, 1e-15, 400000, 1000);
  const Health h = health(s);
  EXPECT_TRUE(h.finite);
  EXPECT_LT(std::fabs(h.mass - m0) / m0, 1e-12);
  // LES makes nu depend on the shear; the jump itself must still show: slope ratio between the
  // layers equals the ratio of total viscosities, (nu_w + nu_t2)/(nu_w/rho_f + nu_t1), nu_t = C^2 gd.
  const auto u = rtest::profile_x(s);
  const double g1 = u[H / 4] - u[H / 4 - 1], g2 = u[3 * H / 4] - u[3 * H / 4 - 1];
  const double c2 = 0.05 * 0.05;
  const double ratio = (nu_w + c2 * g2) / (nu_w / rho_f + c2 * g1);
  std::printf("density jump: slope ratio %.5f, expected %.5f\n", g1 / g2, ratio);
  EXPECT_NEAR(g1 / g2, ratio, 1e-2 * ratio);
}

TEST(HardCases, ViscosityPocketInsideTheLesCavityStaysStable) {
  // The water cavity with a 50x fines pocket in its lower corner: LES + per-cell multiplier.
  const rtest::Threads serial(1);
  const int N = 16;
  const double U = 0.1;
  FluidParams p;
  p.tau = 0.5 + 1e-5;
  p.rheology.smagorinsky = true;
  p.rheology.smagorinsky_constant = 0.17;
  p.rheology.per_cell_fields = true;
  FluidSolver<double> s(cavity(N), p);
  for (int z = 1; z <= N / 2; ++z)
    for (int y = 1; y <= N; ++y)
      for (int x = 1; x <= N / 2; ++x) {
        s.set_viscosity_multiplier(s.grid().index(x, y, z), 50.0);
        s.set_fluid_density(s.grid().index(x, y, z), 1.8);
      }
  s.set_wall_velocity(1, {U, 0, 0});
  const double m0 = health(s).mass;
  double dm;
  const Health h = run_checked(s, 2000, 500, m0, &dm);
  std::printf("LES cavity with pocket: finite %d, max|u|/U %.3f, mass drift %.1e\n", int(h.finite), h.umax / U, dm);
  EXPECT_TRUE(h.finite);
  EXPECT_LT(h.umax, 1.5 * U);
  EXPECT_LT(dm, 1e-10);
}
