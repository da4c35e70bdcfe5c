// Hostile scene files: the loader never crashes and never hangs. A property test over thousands
// of mutated scenes (byte flips, deletions, duplications, type swaps, extreme numbers) and a
// replayed corpus of hostile cases: every input either loads or is refused with a SceneError.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "coupling/scene.hpp"

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Parses as the apps do (load + size check); returns "" if accepted, the message if refused.
// Anything other than a SceneError escaping is a test failure.
std::string load(const std::string& text, const std::string& name) {
  try {
    const auto s = scene::parse_scene(scene::SceneReader::from_string(text, name));
    scene::check_size(s, 16e9);
  } catch (const scene::SceneError& e) {
    return e.what();
  }
  return "";
}

std::string mutate(std::string s, std::mt19937_64& rng) {
  static const char* tokens[] = {"=", "[", "]", "\"", "\n", "{", "}", ",", ".", "-", "1e308", "-1e308", "nan", "inf",
                                 "true", "\"str\"", "[[x]]", "0", "-0", "99999999999999999999", "'", "#", "\\u0000",
                                 "[domain]", "[effects]\nparticles = true", "fluid = false", "dx = 0"};
  std::uniform_int_distribution<int> op(0, 5);
  const int n = 1 + int(rng() % 4);
  for (int k = 0; k < n && !s.empty(); ++k) {
    const std::size_t at = rng() % s.size();
    switch (op(rng)) {
      case 0: s[at] = char(rng() % 256); break;                                     // byte flip
      case 1: s.erase(at, 1 + rng() % 16); break;                                    // deletion
      case 2: s.insert(at, tokens[rng() % (sizeof tokens / sizeof *tokens)]); break;  // token insertion
      case 3: s.insert(at, s.substr(rng() % s.size(), 1 + rng() % 64)); break;      // duplication
      case 4: {                                                                     // replace a number
        const auto p = s.find_first_of("0123456789", at);
        if (p != std::string::npos) s.replace(p, 1, tokens[10 + rng() % 10]);
        break;
      }
      default: s = s.substr(0, at); break;                                          // truncation
    }
  }
  return s;
}

}  // namespace

TEST(SceneFuzz, MutatedScenesLoadOrAreRefusedCleanly) {
  std::vector<std::string> seeds;
  for (const auto& e : fs::directory_iterator(fs::path(DEBRIS_SOURCE_DIR) / "data/scenes"))
    if (e.path().extension() == ".toml") seeds.push_back(slurp(e.path()));
  ASSERT_FALSE(seeds.empty());
  std::mt19937_64 rng(12345);
  int accepted = 0, refused = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int it = 0; it < 20000; ++it) {
    const std::string text = mutate(seeds[it % seeds.size()], rng);
    const std::string m = load(text, "fuzz.toml");
    if (m.empty()) {
      ++accepted;
    } else {
      ++refused;
      ASSERT_EQ(m.rfind("fuzz.toml", 0), 0u) << "a refusal must start with the file name: " << m;
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(refused, 5000);
  EXPECT_GT(accepted, 10);  // mutations that keep a valid scene (comments, whitespace) still load
  EXPECT_LT(secs, 60.0) << "20000 parses took " << secs << " s: something hangs or explodes";
}

TEST(SceneFuzz, HostileCorpusReplays) {
  const fs::path dir = fs::path(DEBRIS_SOURCE_DIR) / "tests/coupling/fuzz_corpus";
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string m = load(slurp(e.path()), e.path().filename().string());
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0) << e.path();
    EXPECT_FALSE(m.empty()) << e.path() << " was accepted";
    ++n;
  }
  EXPECT_GE(n, 15);
}

TEST(SceneFuzz, AbsurdSizesNameTheMemoryNeeded) {
  const fs::path dir = fs::path(DEBRIS_SOURCE_DIR) / "tests/coupling/fuzz_corpus";
  const std::string cells = load(slurp(dir / "terracell.toml"), "terracell.toml");
  EXPECT_NE(cells.find("GB"), std::string::npos) << cells;
  const std::string parts = load(slurp(dir / "billion_particles.toml"), "billion_particles.toml");
  EXPECT_NE(parts.find("GB"), std::string::npos) << parts;
  EXPECT_NE(parts.find("particles"), std::string::npos) << parts;
}
