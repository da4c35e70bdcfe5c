// Breakage: the right particles break (max normal contact force above F_c = sigma_c d^2), they
// are removed in the same step and reported, and solid + broken volume stays constant.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <numbers>
#include <set>

#include "dem/breakage.hpp"
#include "dem/contact_laws.hpp"
#include "dem/material.hpp"
#include "dem_test_util.hpp"

namespace {

// The Table 1 materials and the indices of the unbreakable, breakable and wall materials.
struct Table1 {
  std::vector<dem::Material> mats = dem::load_materials(std::string(DEBRIS_SOURCE_DIR) + "/data/materials/table1.toml");
  int U = static_cast<int>(dem::material_index(mats, "unbreakable"));
  int B = static_cast<int>(dem::material_index(mats, "breakable"));
  int W = static_cast<int>(dem::material_index(mats, "wall"));
};

}  // namespace

TEST(Breakage, HitParticlesBreakOthersSurvive) {
  // Table 1 materials at their real stiffness; 4 breakable grains on the bed, two are hit
  // by falling coarse spheres at 2 m/s, two are not.
  const Table1 t1;
  const auto& mats = t1.mats;
  const int U = t1.U, B = t1.B, W = t1.W;
  const double rb = 0.006, ru = 0.01, v0 = 2.0;
  // peak force of the hit (analytic Hertz, coarse on grain) to place sigma_c between the
  // static load of a grain (~0.02 N) and the impact
  const dem::PairTable pt(mats);
  const double mb = mats[B].density * 4.0 / 3.0 * std::numbers::pi * rb * rb * rb;
  const double mu_ = mats[U].density * 4.0 / 3.0 * std::numbers::pi * ru * ru * ru;
  const double f_hit = dem::hertz_peak_force(mb * mu_ / (mb + mu_), rb * ru / (rb + ru), pt(U, B).y_eff, v0);
  dem::Parameters prm;
  prm.breakage.criterion = dem::BreakageCriterion::max_normal_force;
  prm.breakage.crushing_strength = 0.2 * f_hit / (4 * rb * rb);  // F_c = 0.2 F_hit
  prm.time_step.expected_impact_speed = v0;
  prm.sort_every = 1;
  dem::System s(mats, {dem::make_plane("bed", {0, 0, 0}, {0, 0, 1}, W)}, prm);
  std::vector<std::uint64_t> grains;
  for (int k = 0; k < 4; ++k) grains.push_back(s.add_particle({{0.05 * k, 0, rb}, rb, B, true}));
  for (int k : {0, 2}) s.add_particle({{0.05 * k, 0, 2 * rb + ru + 1e-4}, ru, U, false, {0, 0, -v0}});
  const double v_total = s.solid_volume();
  std::set<std::uint64_t> broken;
  std::size_t heard = 0;
  s.set_breakage_listener([&](const dem::BreakageEvent&) { ++heard; });
  for (int k = 0; k < 3000; ++k) {
    s.step(2e-7);
    for (const dem::BreakageEvent& e : s.take_breakage_events()) {
      broken.insert(e.id);
      EXPECT_NEAR(e.volume, 4.0 / 3.0 * std::numbers::pi * rb * rb * rb, 1e-18);
      EXPECT_NEAR(e.position.z, rb, 0.1 * rb);
      EXPECT_GT(e.force, 0.2 * f_hit);
      EXPECT_EQ(s.slot_of(e.id), -1);  // removed in the same step
    }
    EXPECT_NEAR(s.solid_volume() + s.broken_volume(), v_total, 1e-15 * v_total);
  }
  EXPECT_EQ(broken, (std::set<std::uint64_t>{grains[0], grains[2]}));
  EXPECT_EQ(heard, 2u);
  EXPECT_EQ(s.particles().size(), 4u);
  EXPECT_NEAR(s.broken_volume(), 2 * 4.0 / 3.0 * std::numbers::pi * rb * rb * rb, 1e-18);
  // the coarse spheres then fall onto the bed where the grains were
  s.advance(20000, 2e-7);
  for (std::size_t i = 0; i < s.particles().size(); ++i) {
    if (!s.particles().breakable[i]) {
      EXPECT_LT(s.particles().x[i].z, 2 * rb + ru - 1e-4);
    }
  }
}

// Young's modulus scaled by 1e-3: impact forces drop by (1e-3)^(2/5) = 0.063, so nothing breaks
// at F_c = 0.2 F_hit unless force_scale = s^(-2/5) restores the real-stiffness peak.
TEST(Breakage, YoungScaleCompensation) {
  const Table1 t1;
  const auto& mats = t1.mats;
  const int U = t1.U, B = t1.B, W = t1.W;
  const double rb = 0.006, ru = 0.01, v0 = 2.0, s_young = 1e-3;
  const dem::PairTable pt(mats);
  const double mb = mats[B].density * 4.0 / 3.0 * std::numbers::pi * rb * rb * rb;
  const double mu_ = mats[U].density * 4.0 / 3.0 * std::numbers::pi * ru * ru * ru;
  const double f_hit = dem::hertz_peak_force(mb * mu_ / (mb + mu_), rb * ru / (rb + ru), pt(U, B).y_eff, v0);
  for (double fscale : {1.0, std::pow(s_young, -0.4)}) {
    dem::Parameters prm;
    prm.young_scale = s_young;
    prm.breakage.criterion = dem::BreakageCriterion::max_normal_force;
    prm.breakage.crushing_strength = 0.2 * f_hit / (4 * rb * rb);
    prm.breakage.force_scale = fscale;
    prm.time_step.expected_impact_speed = v0;
    dem::System s(mats, {dem::make_plane("bed", {0, 0, 0}, {0, 0, 1}, W)}, prm);
    s.add_particle({{0, 0, rb}, rb, B, true});
    s.add_particle({{0, 0, 2 * rb + ru + 1e-4}, ru, U, false, {0, 0, -v0}});
    s.advance(5000, 2e-6);  // 10 ms: longer than the whole (softened) contact
    EXPECT_EQ(s.broken_volume() > 0.0, fscale > 1.0) << "force_scale " << fscale;
  }
}

// impact_force (dem/breakage.hpp): with Young's modulus scaled by 1e-3 the grain hit at v0 breaks
// iff the Hertz peak of that impact at the real stiffness exceeds F_c. The approach speed at the
// contact's first step differs from v0 by gravity over the 1e-4 m gap (0.03%) and that step's
// deceleration (< 1%), and F_max ~ v^(6/5): F_c at 0.97 / 1.03 of the peak must break / spare it.
TEST(Breakage, ImpactForceBreaksAtTheRealStiffnessPeak) {
  const Table1 t1;
  const auto& mats = t1.mats;
  const int U = t1.U, B = t1.B, W = t1.W;
  const double rb = 0.006, ru = 0.01, v0 = 2.0, s_young = 1e-3;
  const dem::PairTable pt(mats);  // the real stiffness
  const double mb = mats[B].density * 4.0 / 3.0 * std::numbers::pi * rb * rb * rb;
  const double mu_ = mats[U].density * 4.0 / 3.0 * std::numbers::pi * ru * ru * ru;
  const double f_hit = dem::hertz_peak_force(mb * mu_ / (mb + mu_), rb * ru / (rb + ru), pt(U, B).y_eff, v0);
  for (double margin : {0.97, 1.03}) {
    dem::Parameters prm;
    prm.young_scale = s_young;
    prm.breakage.criterion = dem::BreakageCriterion::impact_force;
    prm.breakage.crushing_strength = margin * f_hit / (4 * rb * rb);
    prm.breakage.stiffness_ratio = 1.0 / s_young;
    prm.time_step.expected_impact_speed = v0;
    dem::System s(mats, {dem::make_plane("bed", {0, 0, 0}, {0, 0, 1}, W)}, prm);
    s.add_particle({{0, 0, rb}, rb, B, true});
    s.add_particle({{0, 0, 2 * rb + ru + 1e-4}, ru, U, false, {0, 0, -v0}});
    double force = 0.0;
    for (int k = 0; k < 5000 && s.broken_volume() == 0.0; ++k) {
      s.step(2e-6);
      for (const auto& e : s.take_breakage_events()) force = e.force;
    }
    std::printf("[breakage] impact: F_c = %.2f F_hit (%.4g N): %s%s\n", margin, margin * f_hit,
                s.broken_volume() > 0 ? "broke at " : "survived", s.broken_volume() > 0 ? std::to_string(force).c_str() : "");
    EXPECT_EQ(s.broken_volume() > 0.0, margin < 1.0) << "F_c = " << margin << " F_hit";
    if (s.broken_volume() > 0.0) {
      EXPECT_NEAR(force, f_hit, 0.01 * f_hit);
    }
  }
}

// A grain under a resting load: a coarse sphere set down on it (no impact speed) presses it with
// its weight, at most twice that while the contact rings down. With F_c = 3 M g, impact_force
// spares it; max_normal_force with force_scale = s^(-2/5) (15.8 at s = 1e-3) breaks it under the
// static load alone, the defect of that rescaling (the seed study's grains broke under the column).
TEST(Breakage, ImpactForceSparesAGrainUnderAStaticLoad) {
  const Table1 t1;
  const auto& mats = t1.mats;
  const int U = t1.U, B = t1.B, W = t1.W;
  const double rb = 0.006, ru = 0.01, s_young = 1e-3;
  const double mu_ = mats[U].density * 4.0 / 3.0 * std::numbers::pi * ru * ru * ru;
  for (auto criterion : {dem::BreakageCriterion::impact_force, dem::BreakageCriterion::max_normal_force}) {
    dem::Parameters prm;
    prm.young_scale = s_young;
    prm.breakage.criterion = criterion;
    prm.breakage.crushing_strength = 3.0 * mu_ * 9.81 / (4 * rb * rb);
    prm.breakage.force_scale = std::pow(s_young, -0.4);
    prm.breakage.stiffness_ratio = 1.0 / s_young;
    dem::System s(mats, {dem::make_plane("bed", {0, 0, 0}, {0, 0, 1}, W)}, prm);
    s.add_particle({{0, 0, rb}, rb, B, true});
    s.add_particle({{0, 0, 2 * rb + ru}, ru, U, false});
    s.advance(20000, 5e-6);  // 0.1 s: the pair settles onto the bed and rings down
    const bool impact = criterion == dem::BreakageCriterion::impact_force;
    EXPECT_EQ(s.broken_volume() > 0.0, !impact) << (impact ? "impact_force" : "max_normal_force x s^(-2/5)");
    if (impact) {  // and the load is really there: the grain's bed contact carries both weights
      const double mb = mats[B].density * 4.0 / 3.0 * std::numbers::pi * rb * rb * rb, w = (mb + mu_) * 9.81;
      const auto& P = s.particles();
      for (std::size_t i = 0; i < P.size(); ++i)
        if (P.breakable[i]) {
          EXPECT_GT(P.fn_max[i], 0.95 * w);  // the weight (the contact still rings a little)
          EXPECT_LT(P.fn_max[i], 2.0 * w);
        }
    }
  }
}

TEST(Breakage, WeibullStrengthsReproducible) {
  dem::BreakageParams b;
  b.criterion = dem::BreakageCriterion::max_normal_force;
  b.crushing_strength = 1e6;
  b.weibull_modulus = 3.0;
  b.seed = 42;
  const double d = 0.012;
  double mean = 0, mean2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double f = dem::crushing_force(b, d, i);
    EXPECT_EQ(f, dem::crushing_force(b, d, i));
    mean += f;
    mean2 += f * f;
  }
  mean /= n;
  mean2 /= n;
  const double scale = b.crushing_strength * d * d;
  // Weibull(scale, m): mean = scale Gamma(1 + 1/m), second moment = scale^2 Gamma(1 + 2/m)
  EXPECT_NEAR(mean / (scale * std::tgamma(1 + 1 / 3.0)), 1.0, 0.01);
  EXPECT_NEAR(mean2 / (scale * scale * std::tgamma(1 + 2 / 3.0)), 1.0, 0.02);
  dem::BreakageParams other = b;
  other.seed = 43;
  EXPECT_NE(dem::crushing_force(b, d, 5), dem::crushing_force(other, d, 5));
  b.weibull_modulus = 0;
  EXPECT_DOUBLE_EQ(dem::crushing_force(b, d, 5), 1e6 * d * d);
  b.criterion = dem::BreakageCriterion::none;
  EXPECT_TRUE(std::isinf(dem::crushing_force(b, d, 5)));
}

// impact_energy (dem/breakage.hpp, Vogel & Peukert 2003): 400 breakable grains, far apart, hit the
// bed once at v0 (no gravity). Each takes the mass-specific energy W = s v0^2 / 2 (s the grain's
// share of the collision energy against the steel bed, 0.9997) and breaks when its threshold
// T = -ln u lies below D = f_Mat x (W - W_min): the broken fraction is 1 - exp(-D) within the binomial
// scatter, and each grain's fate follows its own T (within 2% of D: the approach speed at the
// contact's first step differs from v0 by that step's deceleration). The same at the real stiffness
// and at young_scale 1e-3 (the softened contact lasts 16 times longer; its energy is the same).
TEST(Breakage, ImpactEnergyBreaksWithVogelPeukertsProbability) {
  const Table1 t1;
  const auto& mats = t1.mats;
  const int B = t1.B, W = t1.W;
  const double rb = 0.006, v0 = 2.0, x = 2 * rb;
  const double share = dem::PairTable(mats)(B, W).energy_share;
  EXPECT_NEAR(share, (1 / 70e6) / (1 / 70e6 + 1 / 200e9), 1e-12);
  const double w = share * 0.5 * v0 * v0, w_min = 0.4 * w;
  dem::BreakageParams bp;
  bp.criterion = dem::BreakageCriterion::impact_energy;
  bp.xw_min = w_min * x;
  bp.f_mat = std::log(2.0) / (x * (w - w_min));  // D = ln 2: half of them break
  bp.seed = 7;
  const double D = dem::impact_damage(bp, x, w);
  ASSERT_NEAR(D, std::log(2.0), 1e-12);
  EXPECT_EQ(dem::impact_damage(bp, x, 0.99 * w_min), 0.0);  // below the threshold energy: nothing
  for (const double s_young : {1.0, 1e-3}) {
    dem::Parameters prm;
    prm.gravity = {0, 0, 0};
    prm.young_scale = s_young;
    prm.breakage = bp;
    prm.time_step.expected_impact_speed = v0;
    dem::System s(mats, {dem::make_plane("bed", {0, 0, 0}, {0, 0, 1}, W)}, prm);
    const int n = 400;
    for (int k = 0; k < n; ++k) s.add_particle({{3 * x * (k % 20), 3 * x * (k / 20), rb + 1e-5}, rb, B, true, {0, 0, -v0}});
    const double dt = s_young == 1.0 ? 2e-7 : 2e-6;
    std::set<std::uint64_t> broken;
    for (int k = 0; k < 4000; ++k) {  // 0.8 / 8 ms: the whole contact, and the rebound
      s.step(dt);
      for (const auto& e : s.take_breakage_events()) broken.insert(e.id);
    }
    const double p = 1.0 - std::exp(-D), se = std::sqrt(p * (1 - p) / n);
    const double frac = double(broken.size()) / n;
    std::printf("[breakage] impact_energy, young_scale %g: %zu of %d broke (%.3f; 1 - exp(-D) = %.3f +- %.3f)\n", s_young,
                broken.size(), n, frac, p, se);
    EXPECT_NEAR(frac, p, 4 * se);
    int misplaced = 0;
    for (std::uint64_t id = 0; id < std::uint64_t(n); ++id) {
      const double T = dem::crushing_force(bp, x, id);
      if (T < 0.98 * D && !broken.count(id)) ++misplaced;
      if (T > 1.02 * D && broken.count(id)) ++misplaced;
    }
    EXPECT_EQ(misplaced, 0);
  }
}

// A resting load breaks nothing under impact_energy: a coarse sphere of 6 times the grain's mass
// set down on it (no approach speed), with f_Mat such that an impact at 0.5 m/s spends about 90
// thresholds. The same sphere arriving at 0.5 m/s breaks it.
TEST(Breakage, ImpactEnergySparesAGrainUnderAStaticLoad) {
  const Table1 t1;
  const auto& mats = t1.mats;
  const int U = t1.U, B = t1.B, W = t1.W;
  const double rb = 0.006, ru = 0.01, x = 2 * rb, v_hit = 0.5;
  dem::BreakageParams bp;
  bp.criterion = dem::BreakageCriterion::impact_energy;
  bp.xw_min = 0.01 * x;  // W_m,min = 0.01 J/kg: 0.14 m/s
  bp.f_mat = 50.0 / (x * (0.5 * 0.5 * v_hit * v_hit - 0.01));
  for (const double v0 : {0.0, v_hit}) {
    dem::Parameters prm;
    prm.young_scale = 1e-3;
    prm.breakage = bp;
    prm.time_step.expected_impact_speed = 1.0;
    dem::System s(mats, {dem::make_plane("bed", {0, 0, 0}, {0, 0, 1}, W)}, prm);
    s.add_particle({{0, 0, rb}, rb, B, true});
    s.add_particle({{0, 0, 2 * rb + ru + (v0 > 0 ? 1e-4 : 0.0)}, ru, U, false, {0, 0, -v0}});
    s.advance(20000, 5e-6);  // 0.1 s: the pair settles onto the bed and rings down
    EXPECT_EQ(s.broken_volume() > 0.0, v0 > 0.0) << "dropped at " << v0 << " m/s";
    if (v0 == 0.0) {  // the load is there: the coarse sphere rests on the grain, pressing into it
      const auto& P = s.particles();
      for (std::size_t i = 0; i < P.size(); ++i)
        if (!P.breakable[i]) {
          EXPECT_LT(P.x[i].z, 2 * rb + ru - 1e-6);
          EXPECT_GT(P.x[i].z, 2 * rb + ru - 2e-3);
          std::printf("[breakage] resting sphere: z - (2 rb + ru) = %.3g m, v = (%.3g, %.3g, %.3g) m/s\n", P.x[i].z - (2 * rb + ru), P.v[i].x, P.v[i].y, P.v[i].z);
        }
    }
  }
}
