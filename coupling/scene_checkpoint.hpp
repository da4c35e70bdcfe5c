#pragma once
// Scene keys of checkpoints (issue 9; docs/scene_schema.md [checkpoint], docs/reliability.md), read
// through the validated reader: unknown keys, wrong types and values out of range are SceneErrors.
#include "coupling/scene_reader.hpp"

namespace scene {

struct CheckpointOptions {
  double interval = 0;        // s of simulated time between checkpoints; 0: none on that clock
  double wall_interval = 0;   // s of wall-clock time between checkpoints; 0: none on that clock
  int keep = 2;               // newest checkpoints kept in <out>/checkpoints
  bool enabled() const { return interval > 0 || wall_interval > 0; }
};

// The [checkpoint] table: interval >= 0 s, wall_interval >= 0 s (at least one > 0), keep in 1..100.
// Calls finish() on the table.
CheckpointOptions parse_checkpoint(const Table& t);

}  // namespace scene
