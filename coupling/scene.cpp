#include "coupling/scene.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace scene {

namespace {
// A path in a scene is relative to the repository root when it exists there, else to the scene's folder.
std::string resolve_path(const std::string& p, const std::string& scene_file) {
  namespace fs = std::filesystem;
  if (fs::path(p).is_absolute()) return p;
  const fs::path here = fs::path(scene_file).parent_path() / p;
  if (fs::exists(here)) return here.string();
  for (fs::path up = fs::absolute(scene_file).parent_path(); !up.empty() && up != up.root_path(); up = up.parent_path())
    if (fs::exists(up / p)) return (up / p).string();
  return p;
}
const Range positive{0.0, 1e300, false, true};
const Range non_negative{0.0, 1e300, true, true};
}  // namespace

std::array<double, 3> Domain::gravity_vector() const {
  const double th = slope_deg * M_PI / 180.0;
  return {gravity * std::sin(th), 0.0, -gravity * std::cos(th)};
}

std::array<int, 3> Scene::cells() const {
  std::array<int, 3> n{};
  for (int d = 0; d < 3; ++d) n[d] = int(std::lround(domain.size[d] / domain.dx));
  return n;
}

// [[particles.sphere]]: position (inside the domain by its radius), radius, material (a name of
// the materials file; checked when the DEM is built), velocity and angular velocity (default 0),
// breakable (default: material = "breakable"); no two spheres may overlap.
static std::vector<Sphere> read_spheres(const Table& pt, const Domain& dom) {
  std::vector<Sphere> out;
  const auto tables = pt.array_of_tables("sphere");
  for (std::size_t k = 0; k < tables.size(); ++k) {
    const Table& t = tables[k];
    Sphere sp;
    sp.position = t.vec3("position", {}, "m");
    sp.radius = t.number("radius", positive, "m");
    sp.material = t.string("material");
    sp.velocity = t.vec3_or("velocity", {0, 0, 0}, {}, "m/s");
    sp.angular_velocity = t.vec3_or("angular_velocity", {0, 0, 0}, {}, "rad/s");
    sp.breakable = t.boolean_or("breakable", sp.material == "breakable");
    for (int a = 0; a < 3; ++a)
      if (sp.position[a] - sp.radius < 0.0 || sp.position[a] + sp.radius > dom.size[a])
        t.fail("position", "sphere " + std::to_string(k) + " (centre " + std::to_string(sp.position[a]) + " m, radius " +
                               std::to_string(sp.radius) + " m along axis " + "xyz"[a] + ") reaches outside the domain [0, " +
                               std::to_string(dom.size[a]) + "] m");
    for (std::size_t j = 0; j < out.size(); ++j) {
      double d2 = 0;
      for (int a = 0; a < 3; ++a) d2 += (sp.position[a] - out[j].position[a]) * (sp.position[a] - out[j].position[a]);
      const double rs = sp.radius + out[j].radius;
      if (d2 < rs * rs)
        t.fail("position", "sphere " + std::to_string(k) + " overlaps sphere " + std::to_string(j) + " (centres " +
                               std::to_string(std::sqrt(d2)) + " m apart, radii sum " + std::to_string(rs) + " m)");
    }
    t.finish();
    out.push_back(sp);
  }
  return out;
}

Scene parse_scene(const SceneReader& reader) {
  Scene s;
  s.file = reader.file();
  const Table root = reader.root();

  const Table meta = root.table("scene");
  s.name = meta.string("name");
  if (s.name.empty() || s.name.find('/') != std::string::npos) meta.fail("name", "must be a non-empty name without '/'");
  s.description = meta.string_or("description", "");
  meta.finish();

  if (auto e = root.optional_table("effects")) {
    s.effects.fluid = e->boolean_or("fluid", true);
    s.effects.free_surface = e->boolean_or("free_surface", false);
    s.effects.rheology = e->choice_or("rheology", "newtonian", {"newtonian", "bingham", "power_law", "herschel_bulkley"});
    s.effects.turbulence = e->choice_or("turbulence", "none", {"none", "smagorinsky"});
    s.effects.particles = e->boolean_or("particles", false);
    s.effects.rolling_friction = e->boolean_or("rolling_friction", false);
    s.effects.breakage = e->boolean_or("breakage", false);
    s.effects.fines = e->choice_or("fines", "off", {"off", "seed", "transport"});
    if (s.effects.rolling_friction && !s.effects.particles) e->fail("rolling_friction", "needs particles = true");
    if (s.effects.breakage && !s.effects.particles) e->fail("breakage", "needs particles = true");
    if (s.effects.fines != "off" && !(s.effects.breakage && s.effects.fluid))
      e->fail("fines", "value \"" + s.effects.fines + "\" needs breakage = true and fluid = true");
    if (s.effects.free_surface && !s.effects.fluid) e->fail("free_surface", "needs fluid = true");
    if (!s.effects.fluid && !s.effects.particles) e->fail("fluid", "a scene with neither fluid nor particles simulates nothing");
    e->finish();
  }

  const Table dom = root.table("domain");
  s.domain.size = dom.vec3("size", positive, "m");
  // dx is the lattice spacing: required with the fluid; DEM-only scenes may omit it.
  s.domain.dx = s.effects.fluid ? dom.number("dx", positive, "m") : dom.number_or("dx", s.domain.size[2], positive, "m");
  for (int d = 0; d < 3 && s.effects.fluid; ++d) {
    const double n = s.domain.size[d] / s.domain.dx;
    if (n < 1.0 - 1e-9)
      dom.fail("size", "extent " + std::to_string(s.domain.size[d]) + " m is smaller than dx; accepted: at least one cell");
    if (std::fabs(n - std::round(n)) > 1e-6 * std::max(1.0, n))
      dom.fail("size", "extent " + std::to_string(s.domain.size[d]) + " m is not a whole number of cells of dx = " +
                           std::to_string(s.domain.dx) + " m");
  }
  s.domain.periodic = [&] {
    std::array<bool, 3> p{false, false, false};
    if (!dom.has("periodic")) return p;
    const Table axes = dom.table("periodic");
    p[0] = axes.boolean_or("x", false);
    p[1] = axes.boolean_or("y", false);
    p[2] = axes.boolean_or("z", false);
    axes.finish();
    return p;
  }();
  s.domain.slope_deg = dom.number_or("slope_deg", 0.0, {-90.0, 90.0}, "degrees");
  s.domain.gravity = dom.number_or("gravity", 9.81, {0.0, 1000.0}, "m/s^2");
  for (const Table& o : dom.array_of_tables("obstacle")) {
    Obstacle ob;
    ob.name = o.string("name");
    ob.min = o.vec3("min", {}, "m");
    ob.max = o.vec3("max", {}, "m");
    for (int d = 0; d < 3; ++d)
      if (!(ob.max[d] > ob.min[d])) o.fail("max", "must exceed min along every axis");
    o.finish();
    s.domain.obstacles.push_back(ob);
  }
  dom.finish();

  if (s.effects.fluid) {
    const Table fl = root.table("fluid");
    s.fluid.density = fl.number_or("density", 1000.0, {1e-3, 1e5, false, true}, "kg/m^3");
    s.fluid.viscosity = fl.number("viscosity", positive, "Pa s");
    s.fluid.initial_velocity = fl.vec3_or("initial_velocity", {0, 0, 0}, {-1e3, 1e3}, "m/s");
    s.fluid.lid_velocity = fl.vec3_or("lid_velocity", {0, 0, 0}, {-1e3, 1e3}, "m/s");
    for (const Table& b : fl.array_of_tables("liquid")) {
      if (!s.effects.free_surface) fl.fail("liquid", "liquid boxes need effects.free_surface = true");
      const auto lo = b.vec3("min", {}, "m"), hi = b.vec3("max", {}, "m");
      for (int d = 0; d < 3; ++d)
        if (!(hi[d] > lo[d])) b.fail("max", "must exceed min along every axis");
      b.finish();
      s.fluid.liquid.push_back({lo, hi});
    }
    if (s.effects.free_surface && s.fluid.liquid.empty())
      fl.fail("liquid", "missing: a free-surface scene needs at least one [[fluid.liquid]] box (min, max in m)");
    fl.finish();
    if (auto t = root.optional_table("free_surface")) {
      if (!s.effects.free_surface) root.fail("free_surface", "given, but effects.free_surface = false");
      s.free_surface = parse_free_surface(*t);
    }
    s.rheology = read_rheology(root.optional_table("rheology"), root.optional_table("turbulence"), s.effects.rheology,
                               s.effects.turbulence);
  } else if (root.has("fluid")) {
    root.fail("fluid", "given, but effects.fluid = false; remove the table or enable the fluid");
  }

  if (auto ch = root.optional_table("channel")) {
    s.channel.enabled = true;
    s.channel.release_length = ch->number_or("release_length", 0.5, positive, "m");
    s.channel.release_height = ch->number_or("release_height", 0.3, positive, "m");
    s.channel.gate = ch->boolean_or("gate", true);
    s.channel.barrier_x = ch->number_or("barrier_x", 2.0, positive, "m");
    if (s.channel.barrier_x <= s.channel.release_length)
      ch->fail("barrier_x", "value " + std::to_string(s.channel.barrier_x) + " m must lie downstream of the release box (> " +
                                std::to_string(s.channel.release_length) + " m)");
    if (s.channel.barrier_x >= s.domain.size[0])
      ch->fail("barrier_x", "value " + std::to_string(s.channel.barrier_x) + " m must lie inside the domain (< " +
                                std::to_string(s.domain.size[0]) + " m)");
    if (s.channel.release_height >= s.domain.size[2]) ch->fail("release_height", "must be below the domain height");
    ch->finish();
  }

  if (s.effects.particles) {
    const Table pt = root.table("particles");
    const std::string mat = pt.string_or("materials", "data/materials/table1.toml");
    s.particles.materials_file = resolve_path(mat, s.file);
    s.particles.packing = pt.choice_or("packing", "lattice", {"lattice", "table2", "none"});
    if (s.particles.packing == "table2") {
      s.particles.table2_case = int(pt.integer("case", 1, 8));
      s.particles.grain_scale = pt.number_or("grain_scale", 1.0, {1.0, 4.0}, "");
      const std::string cache = pt.string_or("packing_cache", "data/packings");
      s.particles.packing_cache = cache.empty() ? cache : resolve_path(cache, s.file);
    } else if (s.particles.packing == "lattice") {
      s.particles.n_unbreakable = pt.integer_or("n_unbreakable", 0, 0, 1L << 40);
      s.particles.n_breakable = pt.integer_or("n_breakable", 0, 0, 1L << 40);
      if (s.particles.n_unbreakable + s.particles.n_breakable == 0)
        pt.fail("n_unbreakable", "with packing = \"lattice\" give n_unbreakable and/or n_breakable (> 0 in total)");
    }
    s.particles.spheres = read_spheres(pt, s.domain);
    if (s.particles.packing == "none" && s.particles.spheres.empty())
      pt.fail("packing", "\"none\" places no particle: give [[particles.sphere]] entries, or packing = \"lattice\" / \"table2\"");
    s.particles.seed = std::uint64_t(pt.integer_or("seed", 1, 0, 1L << 62));
    s.particles.young_scale = pt.number_or("young_scale", 1.0, {1e-8, 1.0}, "");
    s.particles.dt = pt.number_or("dt", 0.0, non_negative, "s");
    s.particles.expected_impact_speed = pt.number_or("expected_impact_speed", 3.0, positive, "m/s");
    if (s.effects.rolling_friction) s.particles.rolling = pt.choice_or("rolling", "epsd2", {"epsd2", "cdt"});
    if (pt.has("wall_friction")) s.particles.wall_friction = pt.number("wall_friction", Range{0.0, 2.0, true, true}, "");
    if (s.effects.breakage) {
      s.particles.crushing_strength = pt.number("crushing_strength", positive, "Pa");
      s.particles.weibull_modulus = pt.number_or("weibull_modulus", 0.0, non_negative, "");
      s.particles.breakage_criterion = pt.choice_or("breakage_criterion", "max_normal_force", {"max_normal_force", "impact_force"});
    }
    s.particles.frame_interval = pt.number_or("frame_interval", 0.0, non_negative, "s");
    pt.finish();
    if (!s.channel.enabled) root.fail("channel", "particles need the [channel] geometry (release box, gate, barrier)");
  } else if (root.has("particles")) {
    root.fail("particles", "given, but effects.particles = false; remove the table or enable the particles");
  }
  if (s.effects.particles && s.effects.fluid) {
    s.coupling = read_coupling(root.optional_table("coupling"), root.optional_table("fines"), s.effects.fines);
  } else {
    if (root.has("coupling")) root.fail("coupling", "given, but the scene does not couple a fluid with particles");
    if (root.has("fines")) root.fail("fines", "given, but the scene does not couple a fluid with particles");
  }

  const Table tm = root.table("time");
  s.time.end = tm.number("end", positive, "s");
  s.time.dt = tm.number_or("dt", 0.0, non_negative, "s");
  s.time.max_velocity = tm.number_or("max_velocity", 1.0, positive, "m/s");
  s.time.lattice_velocity = tm.number_or("lattice_velocity", 0.05, {0.0, 0.3, false, true});
  if (tm.has("dt") && tm.has("lattice_velocity"))
    tm.fail("dt", "given together with lattice_velocity; give one of them (dt fixes the step, lattice_velocity derives it)");
  tm.finish();

  if (auto c = root.optional_table("collision")) {
    s.collision.model = c->choice_or("model", "trt", {"bgk", "trt"});
    s.collision.magic = c->number_or("magic", 3.0 / 16.0, {0.0, 10.0, false, true});
    s.collision.precision = c->choice_or("precision", "double", {"double", "float"});
    c->finish();
  }

  if (auto o = root.optional_table("output")) {
    s.output.interval = o->number_or("interval", 0.0, non_negative, "s");
    s.output.profile = o->boolean_or("profile", true);
    s.output.frames = o->boolean_or("frames", true);
    s.output.frame_interval = o->number_or("frame_interval", 0.0, non_negative, "s");
    o->finish();
  }
  if (auto w = root.optional_table("watchdog")) {
    s.watchdog.max_mass_drift = w->number_or("max_mass_drift", 1e-8, {0.0, 1.0}, "");
    s.watchdog.max_clamped_share = w->number_or("max_clamped_share", 0.1, {0.0, 1.0}, "");
    s.watchdog.max_overlap = w->number_or("max_overlap", 0.25, {0.0, 1.0}, "");
    w->finish();
  }
  if (auto c = root.optional_table("checkpoint")) s.checkpoint = parse_checkpoint(*c);
  if (auto par = root.optional_table("parallel")) {
    s.parallel.always = par->choice_or("threading", "by_size", {"by_size", "always"}) == "always";
    par->finish();
  }
  if (s.output.interval == 0.0) s.output.interval = s.time.end / 100.0;
  if (s.output.frame_interval == 0.0) s.output.frame_interval = s.time.end / 10.0;
  root.finish();
  return s;
}

Scene load_scene(const std::string& path) { return parse_scene(SceneReader::from_file(path)); }

}  // namespace scene
