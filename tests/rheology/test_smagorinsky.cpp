// Smagorinsky LES provider (lbm/rheology/smagorinsky.hpp): the eddy viscosity must equal
// nu_t = (C_s dx)^2 |S|, |S| = sqrt(2 S:S), with tau = tau_0 + 3 nu_t (Hou et al. 1996).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lbm/rheology/smagorinsky.hpp"
#include "lbm/rheology/strain_rate.hpp"
#include "rheology_test_util.hpp"

using namespace lbm;

namespace {

// Populations of a cell in a uniform strain S (symmetric, traceless) at relaxation time tau, from
// the Chapman-Enskog first order:  f_i^neq = -(w_i rho tau / c_s^2) (c_i c_i - c_s^2 I) : S,
// whose flux is Pi^neq = -2 rho c_s^2 tau S  (Krueger et al. 2017, ch. 4).
void strained_cell(double rho, const double* u, const double S[3][3], double tau, double* s, double* seq) {
  using namespace d3q19;
  equilibrium_shifted(rho - 1.0, rho, u, seq);
  for (int i = 0; i < Q; ++i) {
    double q = 0;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) q += (c[i][a] * c[i][b] - (a == b ? cs2 : 0.0)) * S[a][b];
    s[i] = seq[i] - w[i] * rho * tau / cs2 * q;
  }
}

double norm_S(const double S[3][3]) {
  double ss = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) ss += S[a][b] * S[a][b];
  return std::sqrt(2.0 * ss);
}

}  // namespace

TEST(Smagorinsky, EddyViscosityOfAnImposedStrainState) {
  // Random strain states; the populations are built with the tau the model must return, so the
  // provider has to recover tau_t = 3 (C_s dx)^2 |S| from the populations alone.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double cs = 0.17, tau0 = 0.5 + 3e-5;  // water-like: tau0 - 1/2 = 3e-5
  const auto les = make_smagorinsky<double>(tau0, cs);
  for (int k = 0; k < 200; ++k) {
    double S[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = a; b < 3; ++b) S[a][b] = S[b][a] = 1e-3 * U(rng);
    const double tr = (S[0][0] + S[1][1] + S[2][2]) / 3.0;
    for (int a = 0; a < 3; ++a) S[a][a] -= tr;
    const double rho = 1.0 + 0.05 * U(rng), u[3] = {0.05 * U(rng), 0.05 * U(rng), 0.05 * U(rng)}, F[3] = {0, 0, 0};
    const double nS = norm_S(S), nu_t = cs * cs * nS, tau = tau0 + 3.0 * nu_t;
    double s[19], seq[19];
    strained_cell(rho, u, S, tau, s, seq);
    const double got = 1.0 / les(0, s, seq, rho, u, F);
    // The equilibrium is second order in u: its flux error is O(u^3) ~ 1e-4 relative to the strain part.
    EXPECT_NEAR((got - tau0) / 3.0, nu_t, 2e-3 * nu_t) << "k = " << k;
  }
}

TEST(Smagorinsky, GuoCorrectionRemovesTheStrainOfUniformAcceleration) {
  // Uniform flow in a periodic box accelerated by a uniform force: there is no strain, so the
  // corrected flux Pc must vanish while the raw Pi^neq tends to -(uF + Fu)/2 (strain_rate.hpp).
  FluidParams p;
  p.tau = 0.9;
  p.gravity = {2e-5, -1e-5, 3e-5};
  const rtest::Threads serial(1);
  FluidSolver<double> sol(Geometry(Grid(2, 2, 2), {true, true, true}, {}), p);
  sol.initialize([](int, int, int, double& rho, std::array<double, 3>& u) { rho = 1.0; u = {0.02, 0.01, -0.03}; });
  for (int k = 0; k < 200; ++k) sol.step();
  double s[19], seq[19], rho, u[3];
  const double F[3] = {p.gravity[0], p.gravity[1], p.gravity[2]};  // rho = 1 up to round-off
  rtest::pre_collision(sol, 1, 1, 1, s);
  rtest::macro(s, F, rho, u, seq);
  const double Fd[3] = {rho * F[0], rho * F[1], rho * F[2]};
  double P[6];
  rheology::corrected_neq_flux(s, seq, u, Fd, P);
  const double zero[3] = {0, 0, 0};
  double Praw[6];
  rheology::corrected_neq_flux(s, seq, u, zero, Praw);
  const double uF = std::fabs(u[0] * Fd[0]) + std::fabs(u[2] * Fd[2]);
  EXPECT_GT(std::fabs(Praw[0]) + std::fabs(Praw[2]), 0.5 * uF);  // the raw flux is not zero...
  for (int c = 0; c < 6; ++c) EXPECT_LT(std::fabs(P[c]), 1e-3 * uF) << "component " << c;  // ...the corrected one is
}

namespace {

struct CouetteLes {
  double nu_t_min, nu_t_max, profile_err, lid_force, bed_force;
  std::size_t clamped;
};

CouetteLes couette_les(CollisionModel m, int H, double U, double cs, double nu0) {
  FluidParams p;
  p.model = m;
  p.tau = 0.5 + 3.0 * nu0;
  p.rheology.smagorinsky = true;
  p.rheology.smagorinsky_constant = cs;
  FluidSolver<double> sol(rtest::channel(1, 1, H), p);
  sol.set_wall_velocity(1, {U, 0.0, 0.0});
  sol.initialize([&](int, int, int z, double& rho, std::array<double, 3>& u) { rho = 1.0; u = {U * (z - 0.5) / H, 0, 0}; });
  const double nu_t = cs * cs * U / H;
  rtest::run_to_steady(sol, 1e-14, long(60 * H * H / (M_PI * M_PI * (nu0 + nu_t))));
  CouetteLes r{1e300, -1e300, 0, -sol.wall_force(1)[0], sol.wall_force(0)[0], sol.rheology_stats().clamped()};
  const auto u = rtest::profile_x(sol);
  for (int z = 1; z <= H; ++z) r.profile_err = std::fmax(r.profile_err, std::fabs(u[z - 1] - U * (z - 0.5) / H));
  const auto les = make_smagorinsky<double>(p.tau, cs);
  for (int z = 2; z < H; ++z) {  // bulk cells: the pre-collision state is pulled from fluid neighbours
    double s[19], seq[19], rho, uu[3];
    const double F[3] = {0, 0, 0};
    rtest::pre_collision(sol, 1, 1, z, s);
    rtest::macro(s, F, rho, uu, seq);
    const double nt = (1.0 / les(0, s, seq, rho, uu, F) - p.tau) / 3.0;
    r.nu_t_min = std::fmin(r.nu_t_min, nt);
    r.nu_t_max = std::fmax(r.nu_t_max, nt);
  }
  return r;
}

}  // namespace

TEST(Smagorinsky, EddyViscosityEqualsCsDxSquaredTimesShearInCouetteFlow) {
  // Imposed uniform shear: Couette flow between the bed (at rest) and a lid moving at U, H cells.
  // The shear is uniform, |S| = U/H, so nu_t = (C_s dx)^2 U/H is uniform and the profile stays
  // linear, u = U h/H. Checked two ways: the provider's tau in the bulk, and the momentum flux
  // through the walls: F_lid = -F_bed = -rho (nu_0 + nu_t) U/H per cell of area (independent of
  // the provider's own arithmetic: it is what the dynamics transported).
  const rtest::Threads serial(1);
  {
    // BGK: the pulled Pi^neq is exactly the Navier-Stokes one for a linear profile.
    const int H = 8;
    const double U = 0.1, cs = 0.3, nu0 = 1e-3, nu_t = cs * cs * U / H, tw = (nu0 + nu_t) * U / H;
    const auto r = couette_les(CollisionModel::bgk, H, U, cs, nu0);
    EXPECT_NEAR(r.nu_t_min, nu_t, 1e-5 * nu_t);
    EXPECT_NEAR(r.nu_t_max, nu_t, 1e-5 * nu_t);
    EXPECT_LT(r.profile_err, 1e-6 * U);
    EXPECT_NEAR(r.lid_force, tw, 1e-4 * tw);
    EXPECT_NEAR(r.bed_force, tw, 1e-4 * tw);
    EXPECT_EQ(r.clamped, 0u);
  }
  {
    // TRT (Lambda = 3/16): its odd modes relax with tau- = 1/2 + Lambda/(tau+ - 1/2), which adds a
    // normal-stress term ~ gamma_dot^2 to Pi^neq, growing with the cell Reynolds number
    // gamma_dot dx^2/nu (measured: Pxx/Pxz ~ 0.13 gamma_dot/nu). At cell Re ~ 0.6 the eddy
    // viscosity is still within 1%; the lead's note has the consequence for LES at high Re.
    const int H = 8;
    const double U = 0.05, cs = 0.3, nu0 = 1e-2, nu_t = cs * cs * U / H, tw = (nu0 + nu_t) * U / H;
    const auto r = couette_les(CollisionModel::trt, H, U, cs, nu0);
    EXPECT_NEAR(r.nu_t_min, nu_t, 1e-2 * nu_t);
    EXPECT_NEAR(r.nu_t_max, nu_t, 1e-2 * nu_t);
    EXPECT_LT(r.profile_err, 1e-3 * U);
    EXPECT_NEAR(r.lid_force, tw, 1e-3 * tw);
  }
}
