// The packing cache (dem/packing_cache.hpp): a cached packing is the packing it was made from,
// bit for bit; a spec or material change misses the cache; a damaged file is an error naming it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "dem/packing_cache.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<dem::Material> mats() {
  return dem::load_materials(std::string(DEBRIS_SOURCE_DIR) + "/data/materials/table1.toml");
}

dem::PackingSpec small_spec() {
  dem::PackingSpec s;
  s.box_size = {0.1, 0.1, 0.3};
  s.n_unbreakable = 40;
  s.n_breakable = 60;
  s.material_unbreakable = 0;
  s.material_breakable = 1;
  s.seed = 4;
  s.max_time = 0.01;
  s.check_every = 100;
  return s;
}

struct TempDir {
  fs::path p = fs::temp_directory_path() / ("debris_packing_cache_" + std::to_string(::getpid()));
  TempDir() { fs::remove_all(p), fs::create_directories(p); }
  ~TempDir() { fs::remove_all(p); }
};

void expect_same(const dem::PackingResult& a, const dem::PackingResult& b) {
  ASSERT_EQ(a.particles.size(), b.particles.size());
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    const auto &p = a.particles[i], &q = b.particles[i];
    ASSERT_TRUE(p.position.x == q.position.x && p.position.y == q.position.y && p.position.z == q.position.z) << i;
    ASSERT_EQ(p.radius, q.radius);
    ASSERT_EQ(p.material, q.material);
    ASSERT_EQ(p.breakable, q.breakable);
  }
  EXPECT_EQ(a.bed_height, b.bed_height);
  EXPECT_EQ(a.fraction_bulk, b.fraction_bulk);
  EXPECT_EQ(a.settle_steps, b.settle_steps);
  EXPECT_EQ(a.converged, b.converged);
}

}  // namespace

TEST(PackingCache, SecondCallReadsTheSamePackingBack) {
  TempDir d;
  const auto m = mats();
  const dem::PackingSpec s = small_spec();
  const dem::PackingResult fresh = dem::pack_release_box(m, s);
  const dem::CachedPacking first = dem::pack_release_box_cached(m, s, d.p.string());
  EXPECT_FALSE(first.from_cache);
  ASSERT_TRUE(fs::exists(first.file)) << first.file;
  EXPECT_TRUE(fs::path(first.file).filename().string().starts_with("packing_40u_60b_seed4_"));
  expect_same(fresh, first.result);
  const dem::CachedPacking second = dem::pack_release_box_cached(m, s, d.p.string());
  EXPECT_TRUE(second.from_cache);
  EXPECT_EQ(second.file, first.file);
  expect_same(fresh, second.result);
  for (const auto& e : fs::directory_iterator(d.p)) EXPECT_NE(e.path().extension(), ".tmp");
}

TEST(PackingCache, AnyInputChangeMissesTheCache) {
  TempDir d;
  const auto m = mats();
  const dem::PackingSpec s = small_spec();
  const std::string key = dem::packing_key(m, s);
  dem::PackingSpec other = s;
  other.settle_young *= 2;
  EXPECT_NE(dem::packing_key(m, other), key);
  std::vector<dem::Material> m2 = m;
  m2[1].density += 1.0;
  EXPECT_NE(dem::packing_key(m2, s), key);
  // a file of another key under this name is not used
  const dem::CachedPacking a = dem::pack_release_box_cached(m, s, d.p.string());
  EXPECT_FALSE(dem::load_packing(a.file, dem::packing_key(m, other)).has_value());
  EXPECT_TRUE(dem::load_packing(a.file, key).has_value());
  EXPECT_FALSE(dem::load_packing((d.p / "absent.bin").string(), key).has_value());
  // no cache directory: packs, writes nothing
  const dem::CachedPacking off = dem::pack_release_box_cached(m, s, "");
  EXPECT_TRUE(off.file.empty());
  EXPECT_FALSE(off.from_cache);
}

TEST(PackingCache, DamagedFileIsAnErrorNamingIt) {
  TempDir d;
  const auto m = mats();
  const dem::PackingSpec s = small_spec();
  const dem::CachedPacking a = dem::pack_release_box_cached(m, s, d.p.string());
  const auto size = fs::file_size(a.file);
  fs::resize_file(a.file, size - 7);
  try {
    dem::load_packing(a.file, dem::packing_key(m, s));
    FAIL() << "a truncated file was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(a.file), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  std::ofstream(a.file, std::ios::trunc) << "not a packing";
  EXPECT_THROW(dem::load_packing(a.file, dem::packing_key(m, s)), std::runtime_error);
}
