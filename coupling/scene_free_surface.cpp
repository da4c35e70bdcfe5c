#include "coupling/scene_free_surface.hpp"

#include <algorithm>
#include <cctype>

#include <filesystem>

namespace scene {

FreeSurfaceOptions parse_free_surface(const Table& t) {
  FreeSurfaceOptions o;
  const std::string rule = t.choice_or("reconstruction", "gas_links", {"gas_links", "gas_and_normal"});
  o.reconstruction = rule == "gas_links" ? lbm::fs::Reconstruction::gas_links : lbm::fs::Reconstruction::gas_and_normal;
  o.hysteresis = t.number_or("hysteresis", 1e-3, {.min = 0.0, .max = 0.1});
  o.isolated_fill = t.number_or("isolated_fill", 1.0, {.min = 0.0, .max = 1.0});
  o.isolated_liquid_neighbours = int(t.integer_or("isolated_liquid_neighbours", 0, 0, 4));
  o.interface_max_speed = t.number_or("interface_max_speed", 0.0, {.min = 0.0, .max = 1e3}, "m/s");
  o.surface_at_fill = t.choice_or("pressure_datum", "surface", {"surface", "cell_face"}) == "surface";
  o.stress_at_surface = t.choice_or("stress_condition", "link_midpoint", {"link_midpoint", "surface"}) == "surface";
  o.free_slip_bed = t.choice_or("bed", "no_slip", {"no_slip", "free_slip"}) == "free_slip";
  t.finish();
  return o;
}

DamBreakScene load_dam_break_scene(const std::string& path, const std::string& base_dir) {
  return parse_dam_break_scene(SceneReader::from_file(path), base_dir);
}

DamBreakScene parse_dam_break_scene(const SceneReader& reader, const std::string& base_dir) {
  DamBreakScene d;
  d.file = reader.file();
  const Table root = reader.root();
  auto& s = d.setup;
  const Range positive{.min = 0.0, .min_inclusive = false};
  if (auto sc = root.optional_table("scene")) {
    d.name = sc->string_or("name", "dam_break");
    d.description = sc->string_or("description", "");
    sc->finish();
  }
  {
    const Table t = root.table("dam_break");
    s.a = t.number("column_width", {.min = 0.0, .max = 100.0, .min_inclusive = false}, "m");
    s.n2 = t.number_or("height_ratio", 2.0, {.min = 0.1, .max = 20.0});
    s.length = t.number_or("tank_length", 5.0 * s.a, positive, "m");
    s.height = t.number_or("tank_height", (s.n2 + 0.5) * s.a, positive, "m");
    if (s.length < 1.5 * s.a) t.fail("tank_length", "must be at least 1.5 column widths (" + std::to_string(1.5 * s.a) + " m)");
    if (s.height < 1.1 * s.n2 * s.a) t.fail("tank_height", "must exceed the column height n^2 a by 10% (" + std::to_string(1.1 * s.n2 * s.a) + " m)");
    s.cells_per_a = double(t.integer_or("cells_per_width", 32, 4, 512));
    s.span_cells = int(t.integer_or("span_cells", 2, 1, 64));
    t.finish();
  }
  {
    const Table t = root.table("fluid");
    s.density = t.number_or("density", 1000.0, positive, "kg/m^3");
    s.viscosity = t.number_or("viscosity", 1.0e-3, positive, "Pa s");
    s.gravity = t.number_or("gravity", 9.81, positive, "m/s^2");
    t.finish();
  }
  {
    const Table t = root.table("time");
    s.end_T = t.number_or("end_T", 3.2, {.min = 0.0, .max = 100.0, .min_inclusive = false});
    s.sample_dT = t.number_or("sample_dT", 0.02, {.min = 0.0, .max = 10.0, .min_inclusive = false});
    s.frame_dT = t.number_or("frame_dT", 0.0, {.min = 0.0, .max = 100.0});
    s.max_velocity = t.number_or("max_velocity", 2.0, positive, "m/s");
    s.lattice_velocity = t.number_or("lattice_velocity", 0.1, {.min = 0.0, .max = 0.3, .min_inclusive = false});
    t.finish();
  }
  if (auto t = root.optional_table("collision")) {
    s.model = t->choice_or("model", "trt", {"bgk", "trt"}) == "bgk" ? lbm::CollisionModel::bgk : lbm::CollisionModel::trt;
    s.magic = t->number_or("magic", 3.0 / 16.0, positive);
    s.single_precision = t->choice_or("precision", "double", {"double", "float"}) == "float";
    t->finish();
  }
  if (auto t = root.optional_table("turbulence")) {
    s.smagorinsky = t->choice_or("model", "smagorinsky", {"none", "smagorinsky"}) == "smagorinsky";
    s.smagorinsky_constant = t->number_or("constant", 0.17, {.min = 0.0, .max = 0.5, .min_inclusive = false});
    t->finish();
  }
  if (auto t = root.optional_table("rheology")) {  // only the clamp of tau (as in simulate's scenes)
    s.tau_min = t->number_or("tau_min", s.tau_min, {.min = 0.5, .max = 2.0, .min_inclusive = false});
    s.tau_max = t->number_or("tau_max", s.tau_max, {.min = 0.5, .max = 1e6, .min_inclusive = false});
    if (!(s.tau_max > s.tau_min)) t->fail("tau_max", "= " + std::to_string(s.tau_max) + " must exceed tau_min = " + std::to_string(s.tau_min));
    t->finish();
  }
  if (auto t = root.optional_table("free_surface")) {
    const FreeSurfaceOptions o = parse_free_surface(*t);
    s.reconstruction = o.reconstruction;
    s.hysteresis = o.hysteresis;
    s.isolated_fill = o.isolated_fill;
    s.isolated_liquid_neighbours = o.isolated_liquid_neighbours;
    s.interface_max_speed = o.interface_max_speed;
    s.surface_at_fill = o.surface_at_fill;
    s.stress_at_surface = o.stress_at_surface;
    s.free_slip_bed = o.free_slip_bed;
  }
  auto resolve = [&](const std::string& p) {
    const std::filesystem::path q(p);
    return q.is_absolute() ? p : (std::filesystem::path(base_dir) / q).string();
  };
  {
    const Table t = root.table("reference");
    d.front_csv = resolve(t.string_or("front", "data/reference/martin_moyce_1952_front.csv"));
    d.front_dataset = t.string_or("front_dataset", "MM_table2");
    d.height_csv = resolve(t.string_or("height", "data/reference/martin_moyce_1952_height.csv"));
    d.height_dataset = t.string_or("height_dataset", "MM_table6");
    d.gate_delay_T = t.number_or("gate_delay_T", 0.175, {.min = 0.0, .max = 2.0});
    d.compare_T_max = t.number_or("compare_T_max", 3.0, positive);
    if (!std::filesystem::exists(d.front_csv)) t.fail("front", "file not found: " + d.front_csv);
    if (!std::filesystem::exists(d.height_csv)) t.fail("height", "file not found: " + d.height_csv);
    t.finish();
  }
  // [[probe]] gauges: name, kind level | pressure | velocity, position [m] (x from the back wall,
  // y unused: the mean over the span, z up from the bed; level: z unused)
  std::vector<std::string> names;
  for (const Table& t : root.array_of_tables("probe")) {
    const std::string name = t.string("name");
    const std::string which = " (probe \"" + name + "\")";
    const bool ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) { return std::isalnum((unsigned char)c) || c == '_'; });
    if (!ok) t.fail("name", "value \"" + name + "\": accepted: letters, digits and _");
    for (const auto& n : names)
      if (n == name) t.fail("name", "value \"" + name + "\" is used by another probe");
    const std::string kind = t.choice("kind", {"level", "pressure", "velocity"});
    const auto p = t.vec3("position", {}, "m");
    if (!(p[0] >= 0.0 && p[0] < d.setup.length))
      t.fail("position", "x = " + std::to_string(p[0]) + " m" + which + " lies outside the tank; accepted: [0, " +
                             std::to_string(d.setup.length) + ")");
    if (kind != "level" && !(p[2] >= 0.0 && p[2] < d.setup.height))
      t.fail("position", "z = " + std::to_string(p[2]) + " m" + which + " lies outside the tank; accepted: [0, " +
                             std::to_string(d.setup.height) + ")");
    t.finish();
    names.push_back(name);
    using K = lbm::fs::DamBreakGauge::Kind;
    d.setup.gauges.push_back({kind == "level" ? K::level : kind == "pressure" ? K::pressure : K::velocity, p[0], p[2]});
    const std::string c = "probe_" + name;
    if (kind == "level") d.gauge_columns.push_back(c + "_level"), d.gauge_units.push_back("m");
    else if (kind == "pressure") d.gauge_columns.push_back(c + "_p"), d.gauge_units.push_back("Pa");
    else
      for (const char* ax : {"x", "y", "z"}) d.gauge_columns.push_back(c + "_u" + ax), d.gauge_units.push_back("m/s");
  }
  root.finish();
  return d;
}

}  // namespace scene
