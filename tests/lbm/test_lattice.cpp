// Lattice invariants of D3Q19 and the moments of the equilibrium (DESIGN 5.1).
#include <gtest/gtest.h>

#include <cmath>

#include "lbm/d3q19.hpp"
#include "lbm/equilibrium.hpp"

using namespace lbm::d3q19;

TEST(Lattice, WeightsSumToOneAndOppositesPair) {
  double s = 0;
  for (int i = 0; i < Q; ++i) s += w[i];
  EXPECT_NEAR(s, 1.0, 1e-15);
  for (int i = 0; i < Q; ++i) {
    EXPECT_EQ(opp[opp[i]], i);
    for (int d = 0; d < 3; ++d) EXPECT_EQ(c[opp[i]][d], -c[i][d]);
    EXPECT_DOUBLE_EQ(w[opp[i]], w[i]);
  }
}

TEST(Lattice, MomentIsotropyToFourthOrder) {
  for (int a = 0; a < 3; ++a) {
    double m1 = 0;
    for (int i = 0; i < Q; ++i) m1 += w[i] * c[i][a];
    EXPECT_NEAR(m1, 0.0, 1e-15);
    for (int b = 0; b < 3; ++b) {
      double m2 = 0;
      for (int i = 0; i < Q; ++i) m2 += w[i] * c[i][a] * c[i][b];
      EXPECT_NEAR(m2, a == b ? cs2 : 0.0, 1e-15) << a << b;
      for (int g = 0; g < 3; ++g) {
        double m3 = 0;
        for (int i = 0; i < Q; ++i) m3 += w[i] * c[i][a] * c[i][b] * c[i][g];
        EXPECT_NEAR(m3, 0.0, 1e-15);
        for (int d = 0; d < 3; ++d) {
          double m4 = 0;
          for (int i = 0; i < Q; ++i) m4 += w[i] * c[i][a] * c[i][b] * c[i][g] * c[i][d];
          const double iso = cs2 * cs2 * ((a == b && g == d) + (a == g && b == d) + (a == d && b == g));
          EXPECT_NEAR(m4, iso, 1e-15) << a << b << g << d;
        }
      }
    }
  }
}

TEST(Lattice, EquilibriumMomentsToRoundOff) {
  const double rho = 1.037, u[3] = {0.05, -0.03, 0.08};
  double seq[Q];
  lbm::equilibrium_shifted(rho - 1.0, rho, u, seq);
  double r = 0, j[3] = {0, 0, 0}, P[3][3] = {};
  for (int i = 0; i < Q; ++i) {
    const double f = seq[i] + w[i];
    r += f;
    for (int a = 0; a < 3; ++a) {
      j[a] += f * c[i][a];
      for (int b = 0; b < 3; ++b) P[a][b] += f * c[i][a] * c[i][b];
    }
  }
  EXPECT_NEAR(r, rho, 1e-15);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(j[a], rho * u[a], 1e-15);
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(P[a][b], rho * cs2 * (a == b) + rho * u[a] * u[b], 1e-15);
  }
}
