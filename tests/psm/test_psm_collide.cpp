// The fused PSM cell update (lbm/psm/psm_kernel.hpp, psm_collide) against its definition:
//  - with no solid (E = 0) it is the plain BGK / TRT collision with Guo forcing (lbm/collision.hpp);
//  - mass is conserved and the momentum changes by F + B rho (u_s - u) (Noble & Torczynski 1998,
//    eq. 9; several contributions: sum_s B_s rho (u_s - u));
//  - with 0 < E < 1 and two contributions it is that sum term by term, both weightings;
//  - with E = 1 and B = E the post-collision populations are the equilibrium at u_s plus the
//    bounce-back of the non-equilibrium part (NT's solid term alone);
//  - the register kernel (simd::Vec) gives the scalar result lane by lane.
#include <gtest/gtest.h>

#include <array>
#include <random>

#include "lbm/collision.hpp"
#include "lbm/d3q19.hpp"
#include "lbm/equilibrium.hpp"
#include "lbm/psm/psm_kernel.hpp"
#include "lbm/simd.hpp"

namespace {

using namespace lbm;
using namespace lbm::d3q19;

struct Cell {
  double s[Q], drho, rho, u[3], F[3];
};

// Shifted populations near equilibrium at a random velocity, with a random non-equilibrium part.
Cell random_cell(std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Cell c;
  const double u0[3] = {0.05 * U(rng), 0.05 * U(rng), 0.05 * U(rng)};
  double seq[Q];
  equilibrium_shifted(0.02 * U(rng), 1.0, u0, seq);
  for (int i = 0; i < Q; ++i) c.s[i] = seq[i] + 1e-3 * w[i] * U(rng);
  double j[3];
  moments(c.s, c.drho, j);
  c.rho = 1.0 + c.drho;
  for (int a = 0; a < 3; ++a) c.F[a] = 1e-4 * U(rng);
  for (int a = 0; a < 3; ++a) c.u[a] = (j[a] + 0.5 * c.F[a]) / c.rho;
  return c;
}

// The solid moments E, EU, EUU of two contributions (eps_k, u_k) sharing a cell.
psm::CellSolid<double> two_contributions(const double (&eps)[2], const double (&us)[2][3]) {
  psm::CellSolid<double> sol{eps[0] + eps[1], {0, 0, 0}, {0, 0, 0, 0, 0, 0}};
  for (int k = 0; k < 2; ++k) {
    const double* v = us[k];
    for (int a = 0; a < 3; ++a) sol.EU[a] += eps[k] * v[a];
    const double uu[6] = {v[0] * v[0], v[1] * v[1], v[2] * v[2], v[0] * v[1], v[0] * v[2], v[1] * v[2]};
    for (int a = 0; a < 6; ++a) sol.EUU[a] += eps[k] * uu[a];
  }
  return sol;
}

template <class Col>
void expect_plain_when_uncovered(const Col& col) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    Cell c = random_cell(rng);
    const double omega = 1.0 / (0.51 + 0.4 * trial / 20.0);
    double seq[Q], plain[Q], psm[Q];
    equilibrium_shifted(c.drho, c.rho, c.u, seq);
    for (int i = 0; i < Q; ++i) plain[i] = c.s[i];
    col.collide(plain, seq, omega, c.u, c.F);
    psm::CellSolid<double> none{0.0, {0, 0, 0}, {0, 0, 0, 0, 0, 0}};
    const double beta = psm::collide_cell(c.s, c.drho, c.rho, c.u, c.F, omega, col, none, psm);
    EXPECT_EQ(beta, 0.0);
    for (int i = 0; i < Q; ++i) EXPECT_NEAR(psm[i], plain[i], 1e-15) << "direction " << i;
  }
}

TEST(PsmCollide, UncoveredCellIsThePlainBgkCollision) { expect_plain_when_uncovered(BGK{}); }
TEST(PsmCollide, UncoveredCellIsThePlainTrtCollision) { expect_plain_when_uncovered(TRT{}); }

TEST(PsmCollide, MassConservedMomentumChangesByForcePlusSolidExchange) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (bool nt : {false, true})
    for (int trial = 0; trial < 20; ++trial) {
      Cell c = random_cell(rng);
      const double omega = 1.0 / (0.55 + 0.5 * U(rng));
      // two contributions sharing the cell
      const double eps[2] = {0.6 * U(rng), 0.3 * U(rng)};
      const double us[2][3] = {{0.03, -0.01, 0.02}, {-0.02, 0.04, 0.0}};
      const psm::CellSolid<double> sol = two_contributions(eps, us);
      double out[Q];
      const double beta = psm::collide_cell(c.s, c.drho, c.rho, c.u, c.F, omega, TRT{}, sol, out, nt);
      double m0 = 0, m1 = 0, j0[3] = {0, 0, 0}, j1[3] = {0, 0, 0};
      for (int i = 0; i < Q; ++i) {
        m0 += c.s[i];
        m1 += out[i];
        for (int a = 0; a < 3; ++a) {
          j0[a] += d3q19::c[i][a] * c.s[i];
          j1[a] += d3q19::c[i][a] * out[i];
        }
      }
      EXPECT_NEAR(m1, m0, 1e-15);
      for (int a = 0; a < 3; ++a) {
        // sum_s B_s rho (u_s - u) = beta rho (EU - E u)
        const double expected = c.F[a] + beta * c.rho * (sol.EU[a] - sol.E * c.u[a]);
        EXPECT_NEAR(j1[a] - j0[a], expected, 1e-15) << "component " << a << (nt ? " (NT weighting)" : "");
      }
    }
}

TEST(PsmCollide, PartlyCoveredCellIsTheDefinitionTermByTerm) {
  // Two contributions, both weightings: out_i = s_i + (1 - B)(Omega^fluid_i + S_i) + sum_s B_s Omega^s_i,
  // Omega^s_i = s_ibar - seq_ibar(rho, u) + seq_i(rho, u_s) - s_i (NT 1998 eq. 9, Owen et al. 2011),
  // each term computed directly: checks the pair form of psm_collide (sig/del factors) at 0 < E < 1.
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (bool nt : {false, true})
    for (int trial = 0; trial < 20; ++trial) {
      Cell c = random_cell(rng);
      const double tau = 0.55 + 0.5 * U(rng), omega = 1.0 / tau;
      const double eps[2] = {0.5 * U(rng), 0.4 * U(rng)};
      const double us[2][3] = {{0.03 * U(rng), -0.01, 0.02 * U(rng)}, {-0.02, 0.04 * U(rng), 0.01}};
      const double E = eps[0] + eps[1];
      const psm::CellSolid<double> sol = two_contributions(eps, us);
      const double B = nt ? E * (tau - 0.5) / ((1.0 - E) + (tau - 0.5)) : E;
      double seq[Q], plain[Q], out[Q], seq_s[2][Q];
      equilibrium_shifted(c.drho, c.rho, c.u, seq);
      for (int k = 0; k < 2; ++k) equilibrium_shifted(c.drho, c.rho, us[k], seq_s[k]);
      for (int i = 0; i < Q; ++i) plain[i] = c.s[i];
      TRT{}.collide(plain, seq, omega, c.u, c.F);
      psm::collide_cell(c.s, c.drho, c.rho, c.u, c.F, omega, TRT{}, sol, out, nt);
      for (int i = 0; i < Q; ++i) {
        double expected = c.s[i] + (1.0 - B) * (plain[i] - c.s[i]);
        for (int k = 0; k < 2; ++k)
          expected += B * eps[k] / E * (c.s[opp[i]] - seq[opp[i]] + seq_s[k][i] - c.s[i]);
        EXPECT_NEAR(out[i], expected, 2e-16) << "direction " << i << (nt ? " (NT weighting)" : "");
      }
    }
}

TEST(PsmCollide, FullySolidCellTakesTheSolidVelocity) {
  // E = 1, B = E: out_i = seq_i(u_s) + (s_ibar - seq_ibar(u)) (the non-equilibrium part bounced back);
  // no force, so u is the fluid velocity itself
  std::mt19937 rng(3);
  Cell c = random_cell(rng);
  c.F[0] = c.F[1] = c.F[2] = 0.0;
  double j[3];
  moments(c.s, c.drho, j);
  for (int a = 0; a < 3; ++a) c.u[a] = j[a] / c.rho;
  const double us[3] = {0.02, -0.03, 0.01};
  psm::CellSolid<double> sol{1.0, {us[0], us[1], us[2]},
                             {us[0] * us[0], us[1] * us[1], us[2] * us[2], us[0] * us[1], us[0] * us[2], us[1] * us[2]}};
  double seq[Q], seq_s[Q], out[Q];
  equilibrium_shifted(c.drho, c.rho, c.u, seq);
  equilibrium_shifted(c.drho, c.rho, us, seq_s);
  psm::collide_cell(c.s, c.drho, c.rho, c.u, c.F, 1.0 / 0.8, TRT{}, sol, out);
  for (int i = 0; i < Q; ++i) EXPECT_NEAR(out[i], seq_s[i] + (c.s[opp[i]] - seq[opp[i]]), 1e-15) << "direction " << i;
}

TEST(PsmCollide, RegisterKernelMatchesScalarLaneByLane) {
  using V = simd::Vec<double>;
  constexpr int W = V::width;
  std::mt19937 rng(5);
  Cell cells[W];
  psm::CellSolid<double> sol[W];
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int l = 0; l < W; ++l) {
    cells[l] = random_cell(rng);
    const double e = l == 0 ? 0.0 : U(rng);  // lane 0 uncovered
    const double v[3] = {0.02 * U(rng), -0.01 * U(rng), 0.03 * U(rng)};
    sol[l] = {e, {e * v[0], e * v[1], e * v[2]}, {e * v[0] * v[0], e * v[1] * v[1], e * v[2] * v[2], e * v[0] * v[1], e * v[0] * v[2], e * v[1] * v[2]}};
  }
  const double omega_p = 1.0 / 0.7, omega_m = TRT{}.omega_minus(omega_p), x = 0.7 - 0.5;
  V s[Q], u[3], F[3], drho, rho, E, EU[3], EUU[6];
  for (int l = 0; l < W; ++l) {
    for (int i = 0; i < Q; ++i) s[i].v[l] = cells[l].s[i];
    for (int a = 0; a < 3; ++a) {
      u[a].v[l] = cells[l].u[a];
      F[a].v[l] = cells[l].F[a];
      EU[a].v[l] = sol[l].EU[a];
    }
    for (int a = 0; a < 6; ++a) EUU[a].v[l] = sol[l].EUU[a];
    drho.v[l] = cells[l].drho;
    rho.v[l] = cells[l].rho;
    E.v[l] = sol[l].E;
  }
  for (bool nt : {false, true}) {
    V sv[Q];
    for (int i = 0; i < Q; ++i) sv[i] = s[i];
    const V beta = psm::solid_beta(E, V(x), nt);
    psm::psm_collide<true>(sv, drho, rho, u, F, V(omega_p), V(omega_m), beta, EU, EUU, E);
    for (int l = 0; l < W; ++l) {
      double out[Q];
      const double b = psm::collide_cell(cells[l].s, cells[l].drho, cells[l].rho, cells[l].u, cells[l].F, omega_p, TRT{},
                                         sol[l], out, nt);
      EXPECT_EQ(beta.v[l], b) << "lane " << l;
      for (int i = 0; i < Q; ++i) EXPECT_NEAR(sv[i].v[l], out[i], 1e-15) << "lane " << l << " direction " << i;
    }
  }
}

}  // namespace
