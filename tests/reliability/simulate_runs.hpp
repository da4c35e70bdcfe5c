#pragma once
// Helpers of the resume tests (tests/reliability): run `simulate` as a child process, and compare
// HDF5 outputs dataset by dataset, bit for bit.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/time_series.hpp"
#include "scene_files.hpp"

namespace resume_test {

namespace fs = std::filesystem;

inline pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    std::vector<char*> argv{const_cast<char*>(SIMULATE_EXE)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(SIMULATE_EXE, argv.data());
    ::_exit(127);
  }
  return pid;
}

inline int wait_exit(pid_t pid) {  // exit code, or -signal
  int st = 0;
  ::waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
}

inline int run(const std::vector<std::string>& args, const fs::path& log) { return wait_exit(spawn(args, log)); }

inline std::vector<std::string> datasets(const std::string& path) {
  std::vector<std::string> names;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return names;
  H5G_info_t info;
  H5Gget_info(f, &info);
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    char name[256];
    H5Lget_name_by_idx(f, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT);
    names.push_back(name);
  }
  H5Fclose(f);
  return names;
}

// "" if every dataset but wall_time holds the same bits in both files, else the first difference.
inline std::string difference(const fs::path& a, const fs::path& b) {
  const auto na = datasets(a.string()), nb = datasets(b.string());
  if (na.empty() || na != nb) return "different dataset lists in " + a.string() + " and " + b.string();
  for (const auto& n : na) {
    if (n == "wall_time") continue;
    const auto x = io::read_column(a.string(), n), y = io::read_column(b.string(), n);
    if (x.size() != y.size()) return n + ": " + std::to_string(x.size()) + " vs " + std::to_string(y.size()) + " rows";
    for (std::size_t k = 0; k < x.size(); ++k)
      if (std::memcmp(&x[k], &y[k], sizeof(double)) != 0)
        return n + "[" + std::to_string(k) + "]: " + std::to_string(x[k]) + " vs " + std::to_string(y[k]);
  }
  return "";
}

// The datasets of a checkpoint file (io/checkpoint.hpp), by full path ("dem/particles/x").
inline std::vector<std::string> checkpoint_datasets(hid_t file) {
  std::vector<std::string> names;
  auto visit = [](hid_t g, const char* name, const H5L_info_t*, void* out) -> herr_t {
    const hid_t o = H5Oopen(g, name, H5P_DEFAULT);
    if (o >= 0 && H5Iget_type(o) == H5I_DATASET) static_cast<std::vector<std::string>*>(out)->push_back(name);
    if (o >= 0) H5Oclose(o);
    return 0;
  };
  H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, visit, &names);
  return names;
}

inline std::vector<unsigned char> dataset_bytes(hid_t file, const std::string& name) {
  const hid_t ds = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  const hid_t type = H5Dget_type(ds), space = H5Dget_space(ds);
  std::vector<unsigned char> b(std::size_t(H5Sget_simple_extent_npoints(space)) * H5Tget_size(type));
  if (!b.empty()) H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, b.data());
  H5Sclose(space);
  H5Tclose(type);
  H5Dclose(ds);
  return b;
}

// "" if both checkpoints hold the same datasets with the same bits, except those in `skip`; else
// the first difference.
inline std::string checkpoint_difference(const fs::path& a, const fs::path& b, const std::vector<std::string>& skip) {
  const hid_t fa = H5Fopen(a.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), fb = H5Fopen(b.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  std::string diff;
  const auto na = checkpoint_datasets(fa), nb = checkpoint_datasets(fb);
  if (fa < 0 || fb < 0 || na.empty() || na != nb) diff = "different dataset lists in " + a.string() + " and " + b.string();
  for (std::size_t k = 0; diff.empty() && k < na.size(); ++k)
    if (std::find(skip.begin(), skip.end(), na[k]) == skip.end() && dataset_bytes(fa, na[k]) != dataset_bytes(fb, na[k]))
      diff = na[k] + " differs";
  if (fa >= 0) H5Fclose(fa);
  if (fb >= 0) H5Fclose(fb);
  return diff;
}

inline std::string out_arg(const fs::path& p) { return p.string(); }

// Runs scene `text` whole into dir/full, and into dir/half stopped at `stop_at` s and resumed.
inline void full_and_resumed(const fs::path& dir, const std::string& text, const std::string& stop_at) {
  std::ofstream(dir / "scene.toml") << text;
  const std::string scene = (dir / "scene.toml").string();
  ASSERT_EQ(run({"--scene", scene, "--out", out_arg(dir / "full"), "--no-plots"}, dir / "full.log"), 0) << slurp(dir / "full.log");
  ASSERT_EQ(run({"--scene", scene, "--out", out_arg(dir / "half"), "--no-plots", "--stop-at", stop_at}, dir / "half.log"), 130)
      << slurp(dir / "half.log");
  EXPECT_NE(slurp(dir / "half.log").find("resume with: simulate --resume " + (dir / "half").string()), std::string::npos);
  EXPECT_NE(difference(dir / "full/series.h5", dir / "half/series.h5"), "") << "the stopped run already has everything";
  ASSERT_EQ(run({"--resume", out_arg(dir / "half"), "--no-plots"}, dir / "resume.log"), 0) << slurp(dir / "resume.log");
}

}  // namespace resume_test
