#pragma once
// Checkpoint files (DESIGN section 9, issue 9): an HDF5 file of named typed datasets (the state
// archive of io/state_archive.hpp), written atomically: everything goes to `<path>.tmp`, which is
// flushed, closed, fsync'ed and only then renamed to `<path>` (and the directory fsync'ed). A file
// under its final name is therefore complete; a crash, SIGKILL or full disk leaves at most a
// `.tmp` that readers ignore. A checkpoint directory keeps the newest `keep` checkpoints.
#include <memory>
#include <string>
#include <vector>

#include "io/state_archive.hpp"
#include "io/time_series.hpp"  // IoError

namespace io {

class CheckpointWriter final : public StateWriter {
 public:
  explicit CheckpointWriter(const std::string& path);  // IoError if the temporary cannot be created
  ~CheckpointWriter() override;                         // uncommitted: the temporary is removed
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;

  void write_raw(const std::string& name, ElementType type, const void* data, std::size_t n) override;
  void write_text(const std::string& name, const std::string& text) override;
  // Marks the file complete, flushes, fsyncs and renames it into place. IoError (temporary
  // removed, `path` untouched) when anything fails, e.g. a full disk or a file-size limit.
  void commit();
  const std::string& path() const { return path_; }
  std::size_t bytes() const { return bytes_; }  // payload bytes written so far

 private:
  void fail(const std::string& what);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_, tmp_;
  std::size_t bytes_ = 0;
};

class CheckpointReader final : public StateReader {
 public:
  // IoError unless `path` is a complete checkpoint (HDF5, with the completion mark).
  explicit CheckpointReader(const std::string& path);
  ~CheckpointReader() override;
  CheckpointReader(const CheckpointReader&) = delete;
  CheckpointReader& operator=(const CheckpointReader&) = delete;

  bool has(const std::string& name) const override;
  std::size_t size(const std::string& name) const override;
  void read_raw(const std::string& name, ElementType type, void* data, std::size_t n) const override;
  std::string read_text(const std::string& name) const override;
  const std::string& path() const { return path_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
};

// Rotating checkpoints of a run: <dir>/checkpoint_<step, 12 digits>.h5.
std::string checkpoint_file(const std::string& dir, long step);
// Complete checkpoints in `dir`, newest (largest step) first; temporaries are not listed.
std::vector<std::string> list_checkpoints(const std::string& dir);
// Removes all but the newest `keep` checkpoints and any leftover temporaries.
void prune_checkpoints(const std::string& dir, int keep);
// The newest checkpoint in `dir` that opens as complete (an unreadable newest one, e.g. damaged
// on disk, falls back to the one before). IoError naming the directory if there is none.
std::string latest_checkpoint(const std::string& dir);

}  // namespace io
