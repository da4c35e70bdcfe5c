// Normal contact: restitution (sphere-wall, sphere-sphere), Hertz duration and peak force,
// energy conservation of an undamped collision.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/contact_laws.hpp"
#include "dem_test_util.hpp"

using dem_test::material;

namespace {

dem::Parameters no_gravity() {
  dem::Parameters p;
  p.gravity = {0, 0, 0};
  p.sort_every = 0;
  return p;
}

double wall_restitution(double e, double v0) {
  std::vector<dem::Material> m{material(1e7, e, 0.5)};
  dem::System s(m, {dem::make_plane("bed", {0, 0, 0}, {0, 0, 1}, 0)}, no_gravity());
  s.add_particle({{0, 0, 0.0101}, 0.01, 0, false, {0, 0, -v0}});
  const double tc = dem::hertz_contact_time(s.particles().mass[0], 0.01, s.pairs()(0, 0).y_eff, v0);
  const int steps = dem_test::run_through_contact(s, tc / 1000, 100000);
  EXPECT_GT(steps, 900);
  return s.particles().v[0].z / v0;
}

double sphere_restitution(double e, double v0) {
  std::vector<dem::Material> m{material(1e7, e, 0.5, 0.0, 2500), material(1e7, e, 0.5, 0.0, 1500)};
  dem::System s(m, {}, no_gravity());
  s.add_particle({{0, 0, 0}, 0.01, 0, false, {0.5 * v0, 0, 0}});
  s.add_particle({{0.0161, 0, 0}, 0.006, 1, false, {-0.5 * v0, 0, 0}});
  const dem::Particles& p = s.particles();
  const double meff = p.mass[0] * p.mass[1] / (p.mass[0] + p.mass[1]);
  const double tc = dem::hertz_contact_time(meff, 0.01 * 0.006 / 0.016, s.pairs()(0, 1).y_eff, v0);
  dem_test::run_through_contact(s, tc / 1000, 100000);
  return (p.v[1].x - p.v[0].x) / v0;
}

}  // namespace

TEST(Restitution, SphereWallWithin2Percent) {
  for (double e : {0.3, 0.7}) {
    for (double v0 : {0.3, 2.0}) {
      const double got = wall_restitution(e, v0);
      EXPECT_NEAR(got / e, 1.0, 0.02) << "e = " << e << " v0 = " << v0 << " measured " << got;
    }
  }
}

TEST(Restitution, SphereSphereWithin2Percent) {
  for (double e : {0.3, 0.7}) {
    const double got = sphere_restitution(e, 1.0);
    EXPECT_NEAR(got / e, 1.0, 0.02) << "e = " << e << " measured " << got;
  }
}

// Undamped head-on impact of two unequal spheres against the analytic Hertz solution.
TEST(Hertz, ContactDurationAndPeakForceWithin2Percent) {
  std::vector<dem::Material> m{material(5e7, 1.0, 0.0, 0.0, 2500), material(5e7, 1.0, 0.0, 0.0, 2000)};
  dem::System s(m, {}, no_gravity());
  const double v0 = 1.5, r1 = 0.01, r2 = 0.006;
  s.add_particle({{0, 0, 0}, r1, 0, false, {v0, 0, 0}});
  s.add_particle({{r1 + r2 + 1e-5, 0, 0}, r2, 1, false, {0, 0, 0}});
  const dem::Particles& p = s.particles();
  const double meff = p.mass[0] * p.mass[1] / (p.mass[0] + p.mass[1]);
  const double reff = r1 * r2 / (r1 + r2);
  const double y = s.pairs()(0, 1).y_eff;
  const double tc = dem::hertz_contact_time(meff, reff, y, v0);
  const double fmax = dem::hertz_peak_force(meff, reff, y, v0);
  const double dt = tc / 2000;
  int in_contact = 0;
  double peak = 0.0;
  bool touched = false;
  for (int k = 0; k < 100000; ++k) {
    s.step(dt);
    if (s.stats().contacts > 0) {
      touched = true;
      ++in_contact;
      peak = std::max(peak, p.fn_max[0]);
    } else if (touched) {
      break;
    }
  }
  EXPECT_NEAR(in_contact * dt / tc, 1.0, 0.02) << "duration " << in_contact * dt << " analytic " << tc;
  EXPECT_NEAR(peak / fmax, 1.0, 0.02) << "peak " << peak << " analytic " << fmax;
  EXPECT_NEAR(p.fn_max[1], 0.0, 0.0);
}

// e = 1, mu = 0: an oblique collision of unequal spheres conserves kinetic energy.
TEST(Energy, UndampedObliqueCollisionConservesEnergy) {
  std::vector<dem::Material> m{material(1e7, 1.0, 0.0, 0.0, 2500), material(1e7, 1.0, 0.0, 0.0, 1200)};
  dem::System s(m, {}, no_gravity());
  s.add_particle({{0, 0, 0}, 0.01, 0, false, {1.0, 0.2, 0}, {0, 0, 30}});
  s.add_particle({{0.03, 0.008, 0.002}, 0.008, 1, false, {-0.5, 0, 0.1}});
  const double e0 = s.kinetic_energy();
  const int steps = dem_test::run_through_contact(s, 2e-6, 200000);
  ASSERT_GT(steps, 100);
  EXPECT_NEAR(s.kinetic_energy() / e0, 1.0, 1e-5);
}

// The stateless laws against hand-computed values.
TEST(ContactLaws, FormulasByHand) {
  const double y = 3e6, g = 1.1e6, beta = dem::restitution_beta(0.5), reff = 0.004, meff = 0.002, dn = 1e-4;
  const double c = -2.0 * std::sqrt(5.0 / 6.0) * beta;
  const dem::NormalContact nc =
      dem::hertz_normal(y, g, c * std::sqrt(2 * y), c * std::sqrt(8 * g), reff, meff, dn, -0.3);
  const double s = std::sqrt(reff * dn);
  EXPECT_NEAR(nc.kn, 4.0 / 3.0 * y * s, 1e-9);
  EXPECT_NEAR(nc.kt, 8 * g * s, 1e-9);
  const double gn = c * std::sqrt(2 * y * s * meff);  // -2 sqrt(5/6) beta sqrt(S_n m*)
  EXPECT_NEAR(nc.fn, nc.kn * dn + gn * 0.3, 1e-12);
  EXPECT_NEAR(nc.gamma_t, c * std::sqrt(8 * g * s * meff), 1e-12);

  // tangential: sticking (damped), then sliding at the Coulomb limit with the spring rescaled
  dem::Vec3 shear{};
  const dem::Vec3 n{0, 0, 1}, vt{0.01, 0, 0};
  dem::Vec3 ft = dem::tangential_history(shear, vt, n, 1e-4, 1000.0, 2.0, 0.5, 10.0);
  EXPECT_NEAR(shear.x, 1e-6, 1e-18);
  EXPECT_NEAR(ft.x, -1000.0 * 1e-6 - 2.0 * 0.01, 1e-15);
  shear = {0.02, 0, 0.001};  // would give 20 N > mu Fn = 5 N; normal part projected away
  ft = dem::tangential_history(shear, {}, n, 1e-4, 1000.0, 2.0, 0.5, 10.0);
  EXPECT_NEAR(ft.x, -5.0, 1e-12);
  EXPECT_NEAR(shear.x, 0.005, 1e-15);
  EXPECT_EQ(shear.z, 0.0);

  // EPSD2: spring kt R*^2 on the tangential relative rotation, capped at mu_r R* |Fn|
  dem::Vec3 rt{};
  dem::Vec3 m = dem::rolling_epsd2(rt, {0, 2.0, 5.0}, n, 1e-4, 1000.0, 0.01, 0.1, 10.0);
  EXPECT_NEAR(m.y, -1000.0 * 1e-4 * 1e-4 * 2.0, 1e-15);
  EXPECT_EQ(m.z, 0.0);  // torsion ignored
  const dem::Vec3 md = dem::rolling_epsd2(rt, {0, 2.0, 0}, n, 0.0, 1000.0, 0.01, 0.1, 10.0, 0.3);
  EXPECT_NEAR(md.y, m.y - 0.3 * std::sqrt(1000.0 * 1e-4) * 2.0, 1e-15);  // optional dashpot
  dem::Vec3 big{0, 1.0, 0};
  m = dem::rolling_epsd2(big, {}, n, 1e-4, 1000.0, 0.01, 0.1, 10.0);
  EXPECT_NEAR(m.y, -0.1 * 0.01 * 10.0, 1e-15);  // plastic limit

  // CDT: -mu_r R* kn dn w/|w|, torsional part removed
  m = dem::rolling_cdt({3.0, 0, 4.0}, n, 0.01, 0.1, 10.0);
  EXPECT_NEAR(m.x, -0.1 * 0.01 * 10.0 * 0.6, 1e-15);
  EXPECT_NEAR(m.z, 0.0, 1e-15);
}
