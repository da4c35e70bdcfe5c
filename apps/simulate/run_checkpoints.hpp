#pragma once
// simulate's checkpoint glue (issue 9, docs/reliability.md): writing a run checkpoint atomically
// (io/checkpoint.hpp) and rebuilding a run from the newest one for --resume.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "coupling/checkpoint.hpp"
#include "io/checkpoint.hpp"

namespace simulate_app {

inline std::string checkpoint_dir(const std::string& out) { return out + "/checkpoints"; }

struct CheckpointFigures {
  std::string path;
  double megabytes = 0, seconds = 0;
};

// Writes `path` (complete or absent); IoError on failure with the previous checkpoints untouched.
inline CheckpointFigures write_run_checkpoint(const std::string& path, const coupling::Simulation& sim,
                                              const coupling::RunState& run) {
  const auto t0 = std::chrono::steady_clock::now();
  io::CheckpointWriter w(path);
  coupling::save_run(w, sim, run);
  w.commit();
  return {path, double(w.bytes()) / 1e6, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
}

// A regular checkpoint of step `step` in <out>/checkpoints, keeping the newest `keep`.
inline CheckpointFigures rotate_checkpoint(const std::string& out, long step, int keep, const coupling::Simulation& sim,
                                           const coupling::RunState& run) {
  const auto f = write_run_checkpoint(io::checkpoint_file(checkpoint_dir(out), step), sim, run);
  io::prune_checkpoints(checkpoint_dir(out), keep);
  return f;
}

struct Resumed {
  std::unique_ptr<coupling::Simulation> sim;
  coupling::RunState run;
  std::string from;
};

// The run of output directory `out` at its newest complete checkpoint. Throws (IoError, SceneError,
// SimulationError) with what is wrong: no checkpoint, a damaged one, one of another scene.
inline Resumed resume_run(const std::string& out) {
  Resumed r;
  r.from = io::latest_checkpoint(checkpoint_dir(out));
  io::CheckpointReader in(r.from);
  r.run = coupling::read_run(in);
  const scene::Scene sc = scene::parse_scene(scene::SceneReader::from_string(r.run.scene_text, r.run.scene_file));
  r.sim = std::make_unique<coupling::Simulation>(sc);
  coupling::restore_run(in, *r.sim);
  return r;
}

inline std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace simulate_app
