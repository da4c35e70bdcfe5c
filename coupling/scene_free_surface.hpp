#pragma once
// Scene keys of the free-surface effect and of the dam-break case (docs/free_surface.md), read
// through the validated reader (coupling/scene_reader.hpp): unknown keys, wrong types and values
// out of range are SceneErrors naming file, key, value and what is accepted.
#include <string>

#include "coupling/scene_reader.hpp"
#include "lbm/free_surface/cell_flags.hpp"
#include "lbm/free_surface/dam_break.hpp"

namespace scene {

struct FreeSurfaceOptions {
  lbm::fs::Reconstruction reconstruction = lbm::fs::Reconstruction::gas_links;
  double hysteresis = 1e-3;
  double isolated_fill = 1.0;
  int isolated_liquid_neighbours = 0;
  double interface_max_speed = 0.0;  // m/s; 0: none (lbm::FreeSurfaceParams::interface_speed_limit)
  bool surface_at_fill = true;
  bool stress_at_surface = false;  // stress_condition = "surface" (lbm::FreeSurfaceParams::stress_at_surface)
  bool free_slip_bed = false;  // bed = "free_slip" (lbm::FreeSurfaceParams::free_slip_bed)
};

// The [free_surface] table: reconstruction = "gas_links" | "gas_and_normal", hysteresis in [0, 0.1],
// isolated_fill in [0, 1], isolated_liquid_neighbours in 0..4, interface_max_speed >= 0 m/s (0: none),
// pressure_datum = "surface" | "cell_face" (lbm::FreeSurfaceParams::
// surface_at_fill), stress_condition = "link_midpoint" | "surface" (lbm::FreeSurfaceParams::
// stress_at_surface), bed = "no_slip" | "free_slip" (lbm::FreeSurfaceParams::free_slip_bed). Calls
// finish() on the table.
FreeSurfaceOptions parse_free_surface(const Table& t);

struct DamBreakScene {
  std::string file, name, description;
  lbm::fs::DamBreakSetup setup;
  std::string front_csv, front_dataset, height_csv, height_dataset;  // paths resolved against `base`
  // [[probe]] gauges (setup.gauges): the series columns of their values, in order, and units
  std::vector<std::string> gauge_columns, gauge_units;
  double gate_delay_T = 0.175, compare_T_max = 3.0;
};

// Whole dam-break scene file (tables scene, dam_break, fluid, time, collision, turbulence,
// free_surface, reference). Relative reference paths are resolved against `base_dir`.
DamBreakScene load_dam_break_scene(const std::string& path, const std::string& base_dir);
DamBreakScene parse_dam_break_scene(const SceneReader& reader, const std::string& base_dir);

}  // namespace scene
