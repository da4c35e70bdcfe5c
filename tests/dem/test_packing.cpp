// Packing of the release box: exact Table 2 counts for every case, reproducible from the seed.
// CI uses a short settle; the full settle of all eight cases (fractions in the issue note) is
// DISABLED_FullSettleAllCases (run with --gtest_also_run_disabled_tests, ~1-2 min per case).
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "dem/packing.hpp"

namespace {

std::vector<dem::Material> mats() {
  return dem::load_materials(std::string(DEBRIS_SOURCE_DIR) + "/data/materials/table1.toml");
}

dem::PackingSpec spec_for(int case_id, std::uint64_t seed) {
  const dem::Table2Case& c = dem::table2_case(case_id);
  dem::PackingSpec s;
  s.n_unbreakable = c.n_unbreakable;
  s.n_breakable = c.n_breakable;
  s.material_unbreakable = 0;
  s.material_breakable = 1;
  s.seed = seed;
  return s;
}

}  // namespace

TEST(Packing, Table2CountsExactForAllCases) {
  const auto m = mats();
  const double box = 0.5 * 0.4 * 0.3;
  for (const dem::Table2Case& c : dem::table2_cases()) {
    dem::PackingSpec s = spec_for(c.id, 11);
    s.max_time = 0.0;  // insertion + one check interval of settling
    s.check_every = 20;
    const dem::PackingResult r = dem::pack_release_box(m, s);
    int nb = 0, nu = 0;
    for (const dem::ParticleInit& p : r.particles) {
      if (p.breakable) {
        ++nb;
        EXPECT_DOUBLE_EQ(p.radius, 0.006);
      } else {
        ++nu;
        EXPECT_DOUBLE_EQ(p.radius, 0.01);
      }
      ASSERT_GE(p.position.x, p.radius - 1e-3);
      ASSERT_LE(p.position.x, 0.5 - p.radius + 1e-3);
      ASSERT_GE(p.position.y, p.radius - 1e-3);
      ASSERT_LE(p.position.y, 0.4 - p.radius + 1e-3);
    }
    EXPECT_EQ(nb, c.n_breakable) << "case " << c.id;
    EXPECT_EQ(nu, c.n_unbreakable) << "case " << c.id;
    const double vs = std::numbers::pi / 6 * (nb * 0.012 * 0.012 * 0.012 + nu * 0.02 * 0.02 * 0.02);
    EXPECT_NEAR(r.solid_volume, vs, 1e-12);
    EXPECT_NEAR(r.fraction_nominal, vs / box, 1e-12);
    std::printf("case %d: %d breakable + %d unbreakable, solid volume %.5f m^3, nominal fraction %.4f, "
                "loose column %.3f m\n", c.id, nb, nu, vs, vs / box, r.insertion_height);
  }
  EXPECT_THROW(dem::table2_case(9), std::out_of_range);
}

// Table 2's v_fines = V_b / (V_b + pore volume of the 0.5 x 0.4 x 0.3 m solid box): this
// reproduces every printed value, which also confirms the counts and the two diameters.
TEST(Packing, Table2FinesFractionsFollowFromCounts) {
  for (const dem::Table2Case& c : dem::table2_cases())
    EXPECT_NEAR(dem::fines_fraction_table2(c), c.v_fines, 0.00005) << "case " << c.id;
}

TEST(Packing, SameSeedSamePacking) {
  const auto m = mats();
  auto run = [&](std::uint64_t seed) {
    dem::PackingSpec s = spec_for(2, seed);
    s.max_time = 0.004;  // a few hundred steps: enough to touch, collide and rebuild lists
    s.check_every = 100;
    return dem::pack_release_box(m, s);
  };
  const dem::PackingResult a = run(5), b = run(5), c = run(6);
  ASSERT_EQ(a.particles.size(), b.particles.size());
  bool all_same = true, any_diff = false;
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    const auto &p = a.particles[i].position, &q = b.particles[i].position, &r = c.particles[i].position;
    all_same = all_same && p.x == q.x && p.y == q.y && p.z == q.z;
    any_diff = any_diff || p.x != r.x;
  }
  EXPECT_TRUE(all_same);
  EXPECT_TRUE(any_diff);
  EXPECT_GT(a.settle_steps, 0);
}

TEST(Packing, SmallBoxSettlesDenseBelowThreshold) {
  // a 0.1 x 0.1 m footprint with 1/20 of case 5's counts settles fully in CI time
  const auto m = mats();
  dem::PackingSpec s = spec_for(5, 3);
  s.box_size = {0.1, 0.1, 0.3};
  s.n_breakable /= 20;
  s.n_unbreakable /= 20;
  const dem::PackingResult r = dem::pack_release_box(m, s);
  EXPECT_TRUE(r.converged) << "KE ratio " << r.ke_ratio << " after " << r.settle_time << " s";
  // frictionless settling of a bidisperse mix: bulk fraction near random close packing
  EXPECT_GT(r.fraction_bulk, 0.60);
  EXPECT_LT(r.fraction_bulk, 0.70);
  std::printf("small box: bed %.4f m, bulk fraction %.4f, bed fraction %.4f, settle %.3f s (%d steps)\n",
              r.bed_height, r.fraction_bulk, r.fraction_bed, r.settle_time, r.settle_steps);
}

TEST(Packing, DISABLED_FullSettleAllCases) {
  const auto m = mats();
  for (const dem::Table2Case& c : dem::table2_cases()) {
    dem::PackingSpec s = spec_for(c.id, 1);
    const dem::PackingResult r = dem::pack_release_box(m, s);
    std::printf("case %d: N_b %d N_u %d | V_s %.5f m^3 | nominal %.4f | top %.4f m (fraction %.4f) | mean surface "
                "%.4f m (fraction %.4f) | bulk fraction %.4f | settled %d (KE ratio %.2e, compaction until %.2f s, "
                "total %.2f s, %d steps)\n",
                c.id, c.n_breakable, c.n_unbreakable, r.solid_volume, r.fraction_nominal, r.bed_height,
                r.fraction_bed, r.surface_height, r.fraction_surface, r.fraction_bulk, r.converged, r.ke_ratio,
                r.compact_time, r.settle_time, r.settle_steps);
    std::fflush(stdout);
    EXPECT_TRUE(r.converged);
  }
}
