// Checkpoint files (io/checkpoint.hpp): typed round trip, refusal of mismatches, atomic commit,
// rotation to the newest two, a writer killed with SIGKILL mid-write, a file-size limit (a full
// disk) and an unwritable directory: the previous checkpoint stays usable in every case.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <thread>

#include "io/checkpoint.hpp"

namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("debris_ckpt_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// A committed checkpoint whose "payload" is n doubles of value `tag`.
void write_tagged(const std::string& path, double tag, std::size_t n = 1000) {
  io::CheckpointWriter w(path);
  w.put("payload", std::vector<double>(n, tag));
  w.commit();
}

double read_tag(const std::string& path) {
  io::CheckpointReader r(path);
  std::vector<double> v;
  r.get("payload", v);
  return v.empty() ? -1.0 : v.front();
}

}  // namespace

TEST(CheckpointFile, RoundTripsTypedArraysAndRefusesMismatches) {
  const auto dir = fresh_dir("roundtrip");
  const std::string path = (dir / "c.h5").string();
  const std::vector<float> f{1.5f, -2.25f, 3e-7f};
  const std::vector<std::uint8_t> flags{0, 1, 255};
  const std::vector<std::int64_t> ids{-1, 0, std::int64_t(1) << 62};
  {
    io::CheckpointWriter w(path);
    w.put("fluid/f/00", f);
    w.put("dem/particles/breakable", flags);
    w.put("dem/particles/id", ids);
    w.put("empty", std::vector<double>{});
    w.put_value("run/time", 0.125);
    w.write_text("run/scene_text", "[scene]\nname = \"x\"\n");
    EXPECT_FALSE(fs::exists(path)) << "visible before commit";
    w.commit();
  }
  io::CheckpointReader r(path);
  std::vector<float> f2;
  std::vector<std::uint8_t> flags2;
  std::vector<std::int64_t> ids2;
  std::vector<double> e;
  r.get("fluid/f/00", f2);
  r.get("dem/particles/breakable", flags2);
  r.get("dem/particles/id", ids2);
  r.get("empty", e);
  EXPECT_EQ(f2, f);
  EXPECT_EQ(flags2, flags);
  EXPECT_EQ(ids2, ids);
  EXPECT_TRUE(e.empty());
  EXPECT_EQ(r.value<double>("run/time"), 0.125);
  EXPECT_EQ(r.read_text("run/scene_text"), "[scene]\nname = \"x\"\n");
  EXPECT_FALSE(r.has("fluid/mass"));
  EXPECT_FALSE(r.has("nowhere/deep/name"));
  std::vector<double> wrong_type;
  EXPECT_THROW(r.get("fluid/f/00", wrong_type), io::StateError);
  float two[2];
  EXPECT_THROW(r.get("fluid/f/00", two, 2), io::StateError);  // stored 3
  EXPECT_THROW(r.value<double>("missing"), io::StateError);
  fs::remove_all(dir);
}

TEST(CheckpointFile, UncommittedWriterLeavesNothingAndTemporariesAreIgnored) {
  const auto dir = fresh_dir("atomic");
  write_tagged(io::checkpoint_file(dir.string(), 10), 10.0);
  {
    io::CheckpointWriter w(io::checkpoint_file(dir.string(), 20));
    w.put("payload", std::vector<double>(100, 20.0));
  }  // destroyed without commit (an exception on the way)
  EXPECT_FALSE(fs::exists(io::checkpoint_file(dir.string(), 20)));
  EXPECT_FALSE(fs::exists(io::checkpoint_file(dir.string(), 20) + ".tmp"));
  std::ofstream(io::checkpoint_file(dir.string(), 30) + ".tmp") << "half a file";  // a crash mid-write
  ASSERT_EQ(io::list_checkpoints(dir.string()).size(), 1u);
  EXPECT_EQ(read_tag(io::latest_checkpoint(dir.string())), 10.0);
  io::prune_checkpoints(dir.string(), 2);
  EXPECT_FALSE(fs::exists(io::checkpoint_file(dir.string(), 30) + ".tmp"));
  fs::remove_all(dir);
}

TEST(CheckpointFile, KeepsTheNewestTwo) {
  const auto dir = fresh_dir("rotate");
  for (long step : {5L, 100L, 1000L, 20000L}) {
    write_tagged(io::checkpoint_file(dir.string(), step), double(step));
    io::prune_checkpoints(dir.string(), 2);
  }
  const auto all = io::list_checkpoints(dir.string());
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(read_tag(all[0]), 20000.0);
  EXPECT_EQ(read_tag(all[1]), 1000.0);
  fs::remove_all(dir);
}

TEST(CheckpointFile, DamagedNewestFallsBackToThePrevious) {
  const auto dir = fresh_dir("damaged");
  write_tagged(io::checkpoint_file(dir.string(), 1), 1.0);
  write_tagged(io::checkpoint_file(dir.string(), 2), 2.0);
  fs::resize_file(io::checkpoint_file(dir.string(), 2), 100);  // bit rot / a truncated copy
  EXPECT_EQ(read_tag(io::latest_checkpoint(dir.string())), 1.0);
  fs::remove(io::checkpoint_file(dir.string(), 1));
  EXPECT_THROW(io::latest_checkpoint(dir.string()), io::IoError);
  fs::remove_all(dir);
}

TEST(CheckpointFile, SigkillDuringTheWriteLeavesThePreviousCheckpointUsable) {
  const auto dir = fresh_dir("sigkill");
  write_tagged(io::checkpoint_file(dir.string(), 1), 1.0, 100000);
  const std::string next = io::checkpoint_file(dir.string(), 2);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // writes the next checkpoint for ever, dataset after dataset
    io::CheckpointWriter w(next);
    const std::vector<double> chunk(1 << 16, 2.0);
    for (long k = 0;; ++k) w.put("fluid/f/" + std::to_string(k), chunk);
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto tmp_size = [&] {
    std::error_code ec;
    const auto n = fs::file_size(next + ".tmp", ec);
    return ec ? 0 : n;
  };
  while (tmp_size() < (4u << 20) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const bool mid_write = fs::exists(next + ".tmp");
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(mid_write) << "the child never started writing";
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  EXPECT_FALSE(fs::exists(next));
  const std::string latest = io::latest_checkpoint(dir.string());
  EXPECT_EQ(latest, io::checkpoint_file(dir.string(), 1));
  io::CheckpointReader r(latest);
  std::vector<double> v;
  r.get("payload", v);
  ASSERT_EQ(v.size(), 100000u);
  EXPECT_EQ(v.back(), 1.0);
  io::prune_checkpoints(dir.string(), 2);  // the next run's first rotation clears the debris
  EXPECT_FALSE(fs::exists(next + ".tmp"));
  fs::remove_all(dir);
}

TEST(CheckpointFile, FileSizeLimitIsAClearErrorAndKeepsThePrevious) {
  const auto dir = fresh_dir("fsize");
  write_tagged(io::checkpoint_file(dir.string(), 1), 1.0);
  const std::string next = io::checkpoint_file(dir.string(), 2);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // a 256 KiB file-size limit stands for a full disk; exit code = what went wrong
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{256 << 10, 256 << 10};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    try {
      io::CheckpointWriter w(next);
      w.put("payload", std::vector<double>(1 << 20, 2.0));  // 8 MB
      w.commit();
    } catch (const io::IoError& e) {
      const std::string m = e.what();
      ::_exit(m.find("disk full") != std::string::npos && m.find(next) != std::string::npos ? 0 : 11);
    }
    ::_exit(12);  // no error: the limit was not noticed
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "the writer crashed";
  EXPECT_EQ(WEXITSTATUS(status), 0) << "11: message without 'disk full' and the path; 12: no error";
  EXPECT_FALSE(fs::exists(next));
  EXPECT_FALSE(fs::exists(next + ".tmp"));
  EXPECT_EQ(read_tag(io::latest_checkpoint(dir.string())), 1.0);
  fs::remove_all(dir);
}

TEST(CheckpointFile, UnwritableDirectoryIsAClearError) {
  const auto dir = fresh_dir("unwritable");
  std::ofstream(dir / "plain_file") << "x";  // a file where a directory should be (root ignores chmod)
  try {
    io::CheckpointWriter w((dir / "plain_file" / "checkpoint_1.h5").string());
    FAIL() << "created a checkpoint under a regular file";
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create the checkpoint"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}
