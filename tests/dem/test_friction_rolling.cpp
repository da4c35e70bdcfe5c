// Tangential friction and rolling resistance: a sphere on an incline (stick below atan(mu),
// slide with g(sin - mu cos) above it), rolling down with rolling resistance, and a rolling
// sphere stopping where the rolling-resistance torque says.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_test_util.hpp"

using dem_test::material;

namespace {

constexpr double g0 = 9.81;
constexpr double R = 0.01;

// Sphere resting on the plane z = 0 with gravity tilted by theta (degrees) in x-z.
dem::System incline(double theta_deg, double mu, double mu_r, dem::RollingModel model) {
  const double a = theta_deg * std::numbers::pi / 180.0;
  std::vector<dem::Material> m{material(1e7, 0.3, mu, mu_r)};
  dem::Parameters prm;
  prm.gravity = {g0 * std::sin(a), 0, -g0 * std::cos(a)};
  prm.rolling = model;
  prm.sort_every = 0;
  dem::System s(m, {dem::make_plane("bed", {0, 0, 0}, {0, 0, 1}, 0)}, prm);
  s.add_particle({{0, 0, R}, R, 0, false});
  return s;
}

}  // namespace

TEST(Incline, SticksBelowFrictionAngle) {
  // tan 25 deg = 0.466 < mu = 0.5; rolling locked by EPSD2 since tan(theta) < mu_r = 0.6
  dem::System s = incline(25.0, 0.5, 0.6, dem::RollingModel::epsd2);
  s.advance(20000, 1e-5);  // 0.2 s
  const double x0 = s.particles().x[0].x;
  s.advance(30000, 1e-5);  // 0.3 s more: sliding would travel ~0.5 * 0.4 * 0.09 m
  EXPECT_LT(std::fabs(s.particles().x[0].x - x0), 1e-6);
  EXPECT_LT(std::fabs(s.particles().v[0].x), 1e-4);
  EXPECT_LT(std::fabs(s.particles().omega[0].y), 1e-2);
}

TEST(Incline, SlidesWithCoulombAcceleration) {
  // tan 35 deg = 0.700 > mu = 0.5; friction torque mu Fn R < mu_r Fn R: no rolling, pure sliding
  const double theta = 35.0, mu = 0.5;
  dem::System s = incline(theta, mu, 0.6, dem::RollingModel::epsd2);
  s.advance(5000, 1e-5);
  const double v1 = s.particles().v[0].x, t1 = s.time();
  s.advance(20000, 1e-5);
  const double acc = (s.particles().v[0].x - v1) / (s.time() - t1);
  const double a = theta * std::numbers::pi / 180.0;
  const double expected = g0 * (std::sin(a) - mu * std::cos(a));
  EXPECT_NEAR(acc / expected, 1.0, 0.01) << "measured " << acc << " expected " << expected;
  EXPECT_LT(std::fabs(s.particles().omega[0].y * R), 0.01 * s.particles().v[0].x);
}

TEST(Incline, RollsWithRollingResistanceAboveMuR) {
  // tan 10 deg = 0.176 < mu = 0.5 (no slip), > mu_r = 0.05: rolls with
  // a = g (sin - mu_r cos) / (1 + I/(m R^2)) = g (sin - mu_r cos) / 1.4
  const double theta = 10.0, mu_r = 0.05;
  for (auto model : {dem::RollingModel::cdt, dem::RollingModel::epsd2}) {
    dem::System s = incline(theta, 0.5, mu_r, model);
    s.advance(5000, 1e-5);
    const double v1 = s.particles().v[0].x, t1 = s.time();
    s.advance(20000, 1e-5);
    const double acc = (s.particles().v[0].x - v1) / (s.time() - t1);
    const double a = theta * std::numbers::pi / 180.0;
    const double expected = g0 * (std::sin(a) - mu_r * std::cos(a)) / 1.4;
    EXPECT_NEAR(acc / expected, 1.0, 0.02) << "model " << static_cast<int>(model) << " measured " << acc;
  }
}

TEST(Rolling, SphereStopsWhereRollingResistanceSays) {
  // Flat bed, rolling start v0, omega = v0/R: deceleration mu_r g / 1.4, stop distance
  // s = 1.4 v0^2 / (2 mu_r g) (rolling torque mu_r R Fn, R* = R for a wall).
  const double v0 = 0.5, mu_r = 0.1;
  const double expected = 1.4 * v0 * v0 / (2 * mu_r * g0);
  for (auto model : {dem::RollingModel::cdt, dem::RollingModel::epsd2}) {
    dem::System s = incline(0.0, 0.5, mu_r, model);
    s.advance(2000, 1e-5);  // settle the normal contact
    dem::Particles& p = s.particles();
    p.v[0] = {v0, 0, 0};
    p.omega[0] = {0, v0 / R, 0};
    const double x0 = p.x[0].x;
    int k = 0;
    for (; k < 200000 && p.v[0].x > 1e-4 * v0; ++k) s.step(1e-5);
    ASSERT_LT(k, 200000);
    const double dist = p.x[0].x - x0;
    EXPECT_NEAR(dist / expected, 1.0, 0.03) << "model " << static_cast<int>(model) << " stopped after " << dist;
    // without rolling resistance it would still roll at v0
  }
  dem::System free = incline(0.0, 0.5, mu_r, dem::RollingModel::none);
  free.advance(2000, 1e-5);
  free.particles().v[0] = {v0, 0, 0};
  free.particles().omega[0] = {0, v0 / R, 0};
  free.advance(20000, 1e-5);
  EXPECT_NEAR(free.particles().v[0].x, v0, 1e-3 * v0);
}
