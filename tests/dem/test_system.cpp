// System-level checks: conservation in a free cluster, bed load of a resting column, walls
// (rectangles, gates, wall forces), external forces, neighbour lists against brute force,
// determinism, time-step refusal.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "dem/breakage.hpp"
#include "dem/wall_load.hpp"
#include "dem_test_util.hpp"

using dem_test::material;

namespace {

double rnd(std::uint64_t& k) { return dem::uniform_from_key(k++); }

dem::Vec3 total_momentum(const dem::Particles& p) {
  dem::Vec3 s{};
  for (std::size_t i = 0; i < p.size(); ++i) s += p.mass[i] * p.v[i];
  return s;
}
dem::Vec3 total_angular_momentum(const dem::Particles& p) {
  dem::Vec3 s{};
  for (std::size_t i = 0; i < p.size(); ++i) s += p.mass[i] * cross(p.x[i], p.v[i]) + p.inertia[i] * p.omega[i];
  return s;
}

// Random non-overlapping pile of n spheres (r 0.004..0.006) in a 0.1 m box with walls.
dem::System pile(int n, int sort_every, dem::RollingModel rm = dem::RollingModel::epsd2) {
  std::vector<dem::Material> m{material(1e7, 0.5, 0.5, 0.1)};
  std::vector<dem::Wall> w{dem::make_plane("bed", {0, 0, 0}, {0, 0, 1}, 0), dem::make_plane("x0", {0, 0, 0}, {1, 0, 0}, 0),
                           dem::make_plane("x1", {0.1, 0, 0}, {-1, 0, 0}, 0), dem::make_plane("y0", {0, 0, 0}, {0, 1, 0}, 0),
                           dem::make_plane("y1", {0, 0.1, 0}, {0, -1, 0}, 0)};
  dem::Parameters prm;
  prm.rolling = rm;
  prm.sort_every = sort_every;
  prm.skin = 0.001;
  prm.min_particles_per_thread = 50;  // use every thread even on this small pile
  dem::System s(m, w, prm);
  std::uint64_t key = 7;
  int placed = 0;
  for (int k = 0; placed < n; ++k) {
    const int site = (k * 131) % 343;  // lattice sites in scrambled order (tests reordering)
    const int ix = site % 7, iy = (site / 7) % 7, iz = site / 49;
    const double r = 0.004 + 0.002 * rnd(key);
    s.add_particle({{0.01 + 0.013 * ix + 0.001 * rnd(key), 0.01 + 0.013 * iy + 0.001 * rnd(key), 0.008 + 0.013 * iz},
                    r, 0, false, {0.2 * (rnd(key) - 0.5), 0.2 * (rnd(key) - 0.5), -0.5}});
    ++placed;
  }
  return s;
}

}  // namespace

TEST(Conservation, FreeClusterMomentumAndAngularMomentum) {
  std::vector<dem::Material> m{material(1e7, 0.5, 0.6, 0.1), material(2e7, 0.3, 0.4, 0.2, 1800)};
  dem::Parameters prm;
  prm.gravity = {0, 0, 0};
  prm.rolling = dem::RollingModel::epsd2;
  prm.sort_every = 3;
  prm.skin = 0.0005;
  dem::System s(m, {}, prm);
  std::uint64_t key = 99;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 4; ++k) {
        const dem::Vec3 x{0.014 * i + 0.002 * rnd(key), 0.014 * j + 0.002 * rnd(key), 0.014 * k + 0.002 * rnd(key)};
        const dem::Vec3 v = dem::Vec3{0.028, 0.028, 0.021} - x;  // converge on the centre
        s.add_particle({x, 0.005 + 0.001 * rnd(key), (i + j + k) % 2, false, 40.0 * v,
                        {20 * (rnd(key) - 0.5), 20 * (rnd(key) - 0.5), 20 * (rnd(key) - 0.5)}});
      }
  const dem::Vec3 p0 = total_momentum(s.particles()), l0 = total_angular_momentum(s.particles());
  double pscale = 0, lscale = 0;
  for (std::size_t i = 0; i < s.particles().size(); ++i) {
    pscale += s.particles().mass[i] * norm(s.particles().v[i]);
    lscale += s.particles().mass[i] * norm(s.particles().x[i]) * norm(s.particles().v[i]) +
              s.particles().inertia[i] * norm(s.particles().omega[i]);
  }
  const double e0 = s.kinetic_energy();
  std::size_t max_contacts = 0;
  for (int k = 0; k < 40; ++k) {
    s.advance(100, 2e-6);
    max_contacts = std::max(max_contacts, s.stats().contacts);
  }
  ASSERT_GT(max_contacts, 20u);
  ASSERT_LT(s.kinetic_energy(), 0.9 * e0);  // collisions happened and dissipated
  EXPECT_LT(norm(total_momentum(s.particles()) - p0) / pscale, 1e-12);
  EXPECT_LT(norm(total_angular_momentum(s.particles()) - l0) / lscale, 1e-12);
}

TEST(Walls, RestingColumnLoadsBedWithItsWeight) {
  // 8 spheres stacked in a square tube slightly wider than a sphere, each shifted sideways by
  // up to 0.4 mm so they lean on each other and on the tube; the tube is frictionless, so the
  // bed must carry the whole weight. With and without rolling resistance.
  for (auto rm : {dem::RollingModel::none, dem::RollingModel::epsd2}) {
    std::vector<dem::Material> m{material(1e7, 0.3, 0.5, 0.1), material(1e7, 0.3, 0.5, 0.1, 2500, 0.3, "tube")};
    const double r = 0.01, half = r + 5e-4;
    std::vector<dem::Wall> w{dem::make_plane("bed", {0, 0, 0}, {0, 0, 1}, 0),
                             dem::make_plane("x0", {-half, 0, 0}, {1, 0, 0}, 1), dem::make_plane("x1", {half, 0, 0}, {-1, 0, 0}, 1),
                             dem::make_plane("y0", {0, -half, 0}, {0, 1, 0}, 1), dem::make_plane("y1", {0, half, 0}, {0, -1, 0}, 1)};
    dem::Parameters prm;
    prm.rolling = rm;
    dem::System s(m, w, prm);
    s.pairs().set(0, 1, 0.3, 0.0, 0.0);
    std::uint64_t key = 3;
    for (int k = 0; k < 8; ++k)
      s.add_particle({{8e-4 * (rnd(key) - 0.5), 8e-4 * (rnd(key) - 0.5), r + 2.0005 * r * k}, r, 0, false});
    double weight = 0;
    for (double mi : s.particles().mass) weight += mi * 9.81;
    s.advance(60000, 1e-5);  // 0.6 s
    const dem::Vec3 i0 = s.walls()[0].impulse;
    const double t0 = s.time();
    s.advance(10000, 1e-5);
    const double fz = (s.walls()[0].impulse.z - i0.z) / (s.time() - t0);  // mean bed load over 0.1 s
    EXPECT_NEAR(-fz / weight, 1.0, 0.005) << "bed load " << -fz << " N, weight " << weight << " N";
    // instantaneous load: the leaning chain still creeps (rolling resistance slows its final
    // collapse; potential energy goes into rotation) and rings at the percent level after 0.7 s
    EXPECT_NEAR(-s.walls()[0].force.z / weight, 1.0, 0.03);
    int touching_tube = 0;
    for (int k = 1; k < 5; ++k) touching_tube += s.walls()[k].contacts;
    EXPECT_GE(touching_tube, 1);  // the column does lean on the tube
    // at rest: kinetic energy tiny against the potential-energy scale m g d per particle
    EXPECT_LT(s.kinetic_energy(), 1e-3 * weight * 2 * r);
  }
}

TEST(Walls, RectangleFaceEdgeAndMiss) {
  const dem::Wall r = dem::make_rectangle("plate", {0, 0, 0}, {0, 0, 1}, {1, 0, 0}, 0.05, 0.03, 0);
  dem::WallPoint wp;
  ASSERT_TRUE(dem::wall_closest(r, {0.01, 0.01, 0.008}, 0.01, wp));
  EXPECT_NEAR(wp.dist, 0.008, 1e-15);
  EXPECT_NEAR(wp.n.z, 1.0, 1e-15);
  ASSERT_TRUE(dem::wall_closest(r, {0.055, 0.0, -0.003}, 0.01, wp));  // beside the edge, below the plane
  EXPECT_NEAR(wp.dist, std::hypot(0.005, 0.003), 1e-15);
  EXPECT_NEAR(wp.n.x, 0.005 / std::hypot(0.005, 0.003), 1e-12);
  EXPECT_NEAR(wp.n.z, -0.003 / std::hypot(0.005, 0.003), 1e-12);
  EXPECT_FALSE(dem::wall_closest(r, {0.08, 0.0, 0.001}, 0.01, wp));

  // a sphere resting on the plate loads it with its weight; one beside it falls past
  std::vector<dem::Material> m{material(1e7, 0.3, 0.5)};
  dem::Parameters prm;
  prm.sort_every = 0;
  dem::System s(m, {r}, prm);
  s.add_particle({{0.0, 0.0, 0.0101}, 0.01, 0, false});
  s.add_particle({{0.08, 0.0, 0.0101}, 0.01, 0, false});
  s.advance(20000, 1e-5);
  const dem::Particles& p = s.particles();
  EXPECT_NEAR(p.x[0].z, 0.01, 1e-4);
  EXPECT_LT(p.x[1].z, -0.1);
  EXPECT_NEAR(-s.walls()[0].force.z / (p.mass[0] * 9.81), 1.0, 1e-3);
  EXPECT_EQ(s.walls()[0].contacts, 1);
}

TEST(Walls, GateOpensAtItsTime) {
  for (double open_at : {0.0, 1.0}) {
    std::vector<dem::Material> m{material(1e7, 0.7, 0.5)};
    dem::Wall gate = dem::make_plane("gate", {0.05, 0, 0}, {-1, 0, 0}, 0);
    gate.active_until = open_at;
    dem::Parameters prm;
    prm.gravity = {0, 0, 0};
    dem::System s(m, {gate}, prm);
    s.add_particle({{0.0, 0, 0}, 0.01, 0, false, {1.0, 0, 0}});
    s.advance(10000, 1e-5);  // 0.1 s: reaches the gate at ~0.04 s
    if (open_at == 0.0) {
      EXPECT_NEAR(s.particles().x[0].x, 0.1, 1e-9);  // passed freely
      EXPECT_NEAR(s.walls()[0].impulse.x, 0.0, 0.0);
    } else {
      EXPECT_LT(s.particles().v[0].x, -0.6);  // bounced with e = 0.7
      // impulse on the gate = momentum change of the particle
      EXPECT_NEAR(s.walls()[0].impulse.x / (s.particles().mass[0] * (1.0 - s.particles().v[0].x)), 1.0, 1e-6);
    }
  }
}

TEST(Walls, LoadRecorderSeriesMatchesImpulse) {
  // a sphere bouncing on the bed (e = 0.5) and coming to rest: the recorded mean forces
  // integrate to the bed's impulse and end at the sphere's weight
  std::vector<dem::Material> m{material(1e7, 0.5, 0.5)};
  dem::System s(m, {dem::make_plane("bed", {0, 0, 0}, {0, 0, 1}, 0)}, dem::Parameters{});
  s.add_particle({{0, 0, 0.03}, 0.01, 0, false});
  dem::WallLoadRecorder rec(s);
  for (int k = 0; k < 500; ++k) {
    s.advance(100, 1e-5);  // e.g. 100 DEM sub-steps per fluid step
    rec.record(s);
  }
  ASSERT_EQ(rec.times().size(), 500u);
  double iz = 0, t_prev = 0;
  for (std::size_t k = 0; k < rec.times().size(); ++k) {
    iz += rec.forces()[0][k].z * (rec.times()[k] - t_prev);
    t_prev = rec.times()[k];
  }
  EXPECT_NEAR(iz / s.walls()[0].impulse.z, 1.0, 1e-12);
  EXPECT_NEAR(-rec.forces()[0].back().z / (s.particles().mass[0] * 9.81), 1.0, 1e-3);
  const auto path = (std::filesystem::temp_directory_path() / "dem_wall_load.csv").string();
  rec.write_csv(path, s.walls());
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,bed_fx,bed_fy,bed_fz");
}

TEST(System, ExternalForceHeldOverSubSteps) {
  std::vector<dem::Material> m{material(1e7, 0.5, 0.5)};
  dem::Parameters prm;
  prm.gravity = {0, 0, -9.81};
  dem::System s(m, {}, prm);
  s.add_particle({{0, 0, 0}, 0.01, 0, false});
  dem::Particles& p = s.particles();
  const dem::Vec3 f{0.3, 0.0, p.mass[0] * 9.81};  // cancels gravity, pushes along x
  p.ext_force[0] = f;
  p.ext_torque[0] = {0, 0, 1e-6};
  s.advance(2000, 5e-5);
  const double t = s.time();
  EXPECT_NEAR(p.x[0].x, 0.5 * f.x / p.mass[0] * t * t, 1e-12);  // Verlet is exact for constant force
  EXPECT_NEAR(p.x[0].z, 0.0, 1e-12);
  EXPECT_NEAR(p.omega[0].z, 1e-6 / p.inertia[0] * t, 1e-9);
}

TEST(System, NeighbourListFindsEveryContact) {
  dem::System s = pile(300, 1);
  for (int round = 0; round < 6; ++round) {
    s.advance(400, 1e-5);
    const dem::Particles& p = s.particles();
    std::size_t brute = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (std::size_t j = i + 1; j < p.size(); ++j)
        if (norm(p.x[i] - p.x[j]) < p.radius[i] + p.radius[j]) ++brute;
      for (const dem::Wall& w : s.walls()) {
        dem::WallPoint wp;
        if (dem::wall_closest(w, p.x[i], p.radius[i], wp) && wp.dist < p.radius[i]) ++brute;
      }
    }
    // the force evaluation is at the same positions as the end-of-step state
    EXPECT_EQ(s.stats().contacts, brute) << "round " << round;
  }
  EXPECT_GT(s.stats().neighbor_builds, 3);
  EXPECT_GT(s.stats().contacts, 50u);
}

TEST(System, SameBitsOnOneAndTwoThreadsAndSortInvariant) {
  const int saved = omp_get_max_threads();
  int steps = 3000;
  auto run = [&](int threads, int sort_every) {
    omp_set_num_threads(threads);
    dem::System s = pile(300, sort_every);
    s.advance(steps, 1e-5);
    std::vector<dem::Vec3> x(s.particles().size());
    for (std::size_t i = 0; i < x.size(); ++i) x[s.particles().id[i]] = s.particles().x[i];
    return x;
  };
  const auto a = run(2, 2), b = run(2, 2);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].x, b[i].x);
    ASSERT_EQ(a[i].y, b[i].y);
    ASSERT_EQ(a[i].z, b[i].z);
  }
  // the force sums take the serial loop's order on any team (dem_system.cpp, compute_forces_impl):
  // one thread gives the same bits as two, over 3000 steps of a chaotic pile
  const auto a1 = run(1, 2);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].x, a1[i].x) << "particle id " << i;
    ASSERT_EQ(a[i].y, a1[i].y) << "particle id " << i;
    ASSERT_EQ(a[i].z, a1[i].z) << "particle id " << i;
  }
  // other thread count / no reordering: same physics up to summation order
  steps = 1200;  // short: granular dynamics amplify round-off differences exponentially
  const auto a2 = run(2, 2);
  const auto c = run(1, 0);
  double dmax = 0;
  for (std::size_t i = 0; i < a2.size(); ++i) dmax = std::max(dmax, norm(a2[i] - c[i]));
  std::printf("max position difference 2 threads sorted vs 1 thread unsorted: %.3e m\n", dmax);
  EXPECT_LT(dmax, 1e-9);
  omp_set_num_threads(saved);
}

TEST(System, RefusesUnsafeTimeStep) {
  std::vector<dem::Material> m{material(70e9, 0.7, 0.7)};
  dem::System s(m, {}, dem::Parameters{});
  s.add_particle({{0, 0, 0}, 0.01, 0, false});
  EXPECT_THROW(s.step(1e-5), std::invalid_argument);
  EXPECT_NO_THROW(s.step(5e-7));
}
