#include "coupling/scene_checkpoint.hpp"

namespace scene {

CheckpointOptions parse_checkpoint(const Table& t) {
  CheckpointOptions c;
  c.interval = t.number_or("interval", 0.0, {.min = 0.0}, "s");
  c.wall_interval = t.number_or("wall_interval", 0.0, {.min = 0.0}, "s");
  c.keep = int(t.integer_or("keep", 2, 1, 100));
  if (!c.enabled())
    t.fail("interval", "neither interval (simulated s) nor wall_interval (wall-clock s) is > 0; give one of them, "
                       "or remove the [checkpoint] table");
  t.finish();
  return c;
}

}  // namespace scene
