#pragma once
// Scene-text helpers of the reliability tests: read a file, a fresh temporary directory, and one
// textual replacement in a scene (a test failure if the text is not there).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace resume_test {

namespace fs = std::filesystem;

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

inline fs::path fresh_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("debris_resume_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

inline void replace(std::string& text, const std::string& a, const std::string& b) {
  const auto at = text.find(a);
  ASSERT_NE(at, std::string::npos) << a;
  text.replace(at, a.size(), b);
}

}  // namespace resume_test
