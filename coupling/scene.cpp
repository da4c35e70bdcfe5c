#include "coupling/scene.hpp"
#include "coupling/fines/yield_correlation.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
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

std::array<double, 9> Domain::world_rotation() const {
  const double th = slope_deg * M_PI / 180.0, c = std::cos(th), s = std::sin(th);
  return {c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c};  // about y: R g_channel = (0, 0, -g)
}

std::array<double, 3> Domain::to_world(const std::array<double, 3>& v) const {
  const auto R = world_rotation();
  return {R[0] * v[0] + R[1] * v[1] + R[2] * v[2], R[3] * v[0] + R[4] * v[1] + R[5] * v[2],
          R[6] * v[0] + R[7] * v[1] + R[8] * v[2]};
}

std::array<int, 3> Scene::cells() const {
  std::array<int, 3> n{};
  for (int d = 0; d < 3; ++d) n[d] = int(std::lround(domain.size[d] / domain.dx));
  return n;
}

// Placed spheres: [[particles.sphere]] entries (position, radius, material, velocity and angular
// velocity default 0, breakable default material = "breakable") and the rows of
// particles.spheres_file, a CSV with a header naming its columns: x, y, z, r, material required
// (SI), vx, vy, vz, wx, wy, wz, breakable (0/1) optional. Each sphere must lie inside the domain by
// its radius and overlap no other; the material is checked when the DEM is built.
struct Placed {
  Sphere s;
  std::string where;  // "sphere 3" or "FILE line 7"
};

static void check_inside(const Sphere& sp, const Domain& dom, const std::function<void(const std::string&)>& fail,
                         const std::string& where) {
  for (int a = 0; a < 3; ++a)
    if (sp.position[a] - sp.radius < 0.0 || sp.position[a] + sp.radius > dom.size[a])
      fail(where + " (centre " + std::to_string(sp.position[a]) + " m, radius " + std::to_string(sp.radius) + " m along axis " +
           "xyz"[a] + ") reaches outside the domain [0, " + std::to_string(dom.size[a]) + "] m");
}

static std::vector<Placed> read_spheres_file(const Table& pt, const std::string& path, const Domain& dom) {
  std::ifstream in(path);
  if (!in) pt.fail("spheres_file", "cannot open '" + path + "'");
  std::vector<Placed> out;
  std::string line;
  std::vector<std::string> head;
  auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream ss(l);
    for (std::string c; std::getline(ss, c, ',');) {
      const auto b = c.find_first_not_of(" \t\r"), e = c.find_last_not_of(" \t\r");
      f.push_back(b == std::string::npos ? "" : c.substr(b, e - b + 1));
    }
    return f;
  };
  for (long n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    const auto f = split(line);
    const std::string at = path + " line " + std::to_string(n);
    if (head.empty()) {
      head = f;
      for (const char* need : {"x", "y", "z", "r", "material"})
        if (std::find(head.begin(), head.end(), need) == head.end())
          pt.fail("spheres_file", at + ": the header has no column '" + need + "' (required: x, y, z, r, material; optional: vx, vy, vz, wx, wy, wz, breakable)");
      for (const auto& h : head)
        if (!std::set<std::string>{"x", "y", "z", "r", "material", "vx", "vy", "vz", "wx", "wy", "wz", "breakable"}.count(h))
          pt.fail("spheres_file", at + ": unknown column '" + h + "' (accepted: x, y, z, r, material, vx, vy, vz, wx, wy, wz, breakable)");
      continue;
    }
    if (f.size() != head.size())
      pt.fail("spheres_file", at + ": " + std::to_string(f.size()) + " values for " + std::to_string(head.size()) + " columns");
    Placed p;
    p.where = at;
    bool breakable_given = false;
    for (std::size_t c = 0; c < head.size(); ++c) {
      if (head[c] == "material") { p.s.material = f[c]; continue; }
      char* end = nullptr;
      const double v = std::strtod(f[c].c_str(), &end);
      if (f[c].empty() || *end != '\0' || !std::isfinite(v))
        pt.fail("spheres_file", at + ", column '" + head[c] + "': value '" + f[c] + "' is not a finite number");
      const std::string& h = head[c];
      if (h == "x") p.s.position[0] = v;
      else if (h == "y") p.s.position[1] = v;
      else if (h == "z") p.s.position[2] = v;
      else if (h == "r") p.s.radius = v;
      else if (h == "vx") p.s.velocity[0] = v;
      else if (h == "vy") p.s.velocity[1] = v;
      else if (h == "vz") p.s.velocity[2] = v;
      else if (h == "wx") p.s.angular_velocity[0] = v;
      else if (h == "wy") p.s.angular_velocity[1] = v;
      else if (h == "wz") p.s.angular_velocity[2] = v;
      else if (h == "breakable") {
        if (v != 0.0 && v != 1.0) pt.fail("spheres_file", at + ", column 'breakable': value '" + f[c] + "' (accepted: 0, 1)");
        p.s.breakable = v == 1.0;
        breakable_given = true;
      }
    }
    if (!(p.s.radius > 0.0)) pt.fail("spheres_file", at + ", column 'r': radius " + std::to_string(p.s.radius) + " m (accepted: > 0)");
    if (p.s.material.empty()) pt.fail("spheres_file", at + ", column 'material': empty");
    if (!breakable_given) p.s.breakable = p.s.material == "breakable";
    check_inside(p.s, dom, [&](const std::string& m) { pt.fail("spheres_file", m); }, at);
    out.push_back(p);
  }
  if (head.empty()) pt.fail("spheres_file", path + ": no header line (x, y, z, r, material, ...)");
  return out;
}

static std::vector<Sphere> read_spheres(const Table& pt, const Domain& dom, const std::string& scene_file) {
  std::vector<Placed> all;
  const auto tables = pt.array_of_tables("sphere");
  for (std::size_t k = 0; k < tables.size(); ++k) {
    const Table& t = tables[k];
    Placed p;
    p.where = "sphere " + std::to_string(k);
    p.s.position = t.vec3("position", {}, "m");
    p.s.radius = t.number("radius", positive, "m");
    p.s.material = t.string("material");
    p.s.velocity = t.vec3_or("velocity", {0, 0, 0}, {}, "m/s");
    p.s.angular_velocity = t.vec3_or("angular_velocity", {0, 0, 0}, {}, "rad/s");
    p.s.breakable = t.boolean_or("breakable", p.s.material == "breakable");
    check_inside(p.s, dom, [&](const std::string& m) { t.fail("position", m); }, p.where);
    t.finish();
    all.push_back(p);
  }
  if (pt.has("spheres_file")) {
    const auto from_file = read_spheres_file(pt, resolve_path(pt.string("spheres_file"), scene_file), dom);
    all.insert(all.end(), from_file.begin(), from_file.end());
  }
  // no two overlap: sweep along x (sorted), comparing each with those within r_i + r_max
  std::vector<std::size_t> order(all.size());
  double rmax = 0.0;
  for (std::size_t k = 0; k < all.size(); ++k) { order[k] = k; rmax = std::max(rmax, all[k].s.radius); }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return all[a].s.position[0] < all[b].s.position[0]; });
  for (std::size_t u = 0; u < order.size(); ++u)
    for (std::size_t w = u + 1; w < order.size(); ++w) {
      const Sphere &a = all[order[u]].s, &b = all[order[w]].s;
      if (b.position[0] - a.position[0] >= a.radius + rmax) break;
      double d2 = 0;
      for (int c = 0; c < 3; ++c) d2 += (a.position[c] - b.position[c]) * (a.position[c] - b.position[c]);
      const double rs = a.radius + b.radius;
      if (d2 < rs * rs) {
        const std::size_t i = std::max(order[u], order[w]), j = std::min(order[u], order[w]);  // later names the earlier
        pt.fail(all[i].where.rfind("sphere ", 0) == 0 ? "sphere" : "spheres_file",
                all[i].where + " overlaps " + all[j].where + " (centres " + std::to_string(std::sqrt(d2)) + " m apart, radii sum " +
                    std::to_string(rs) + " m)");
      }
    }
  std::vector<Sphere> out;
  for (const auto& p : all) out.push_back(p.s);
  return out;
}

namespace {

// [[probe]] entries: a name (letters, digits, _; unique), a kind the scene's effects can sample,
// and a position inside the domain; each error names the entry.
std::vector<Probe> read_probes(const Table& root, const Scene& s) {
  std::vector<Probe> out;
  const auto tables = root.array_of_tables("probe");
  for (std::size_t k = 0; k < tables.size(); ++k) {
    const Table& t = tables[k];
    Probe p;
    p.name = t.string("name");
    const bool ok_name = !p.name.empty() && std::all_of(p.name.begin(), p.name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    });
    if (!ok_name) t.fail("name", "value \"" + p.name + "\" (entry " + std::to_string(k) + "): accepted: letters, digits and _");
    for (const auto& q : out)
      if (q.name == p.name) t.fail("name", "value \"" + p.name + "\" (entry " + std::to_string(k) + ") is used by another probe");
    p.kind = t.choice("kind", {"level", "pressure", "velocity", "fines"});
    const std::string which = " (probe \"" + p.name + "\")";
    if (!s.effects.fluid) t.fail("kind", "\"" + p.kind + "\"" + which + " samples the fluid, and effects.fluid = false");
    if (p.kind == "level" && !s.effects.free_surface)
      t.fail("kind", "\"level\"" + which + " needs effects.free_surface = true (a column of liquid under a surface)");
    if (p.kind == "fines" && s.effects.fines == "off") t.fail("kind", "\"fines\"" + which + " needs effects.fines");
    p.position = t.vec3("position", {}, "m");
    for (int d = 0; d < (p.kind == "level" ? 2 : 3); ++d)
      if (!(p.position[d] >= 0.0 && p.position[d] < s.domain.size[d]))
        t.fail("position", "value " + std::to_string(p.position[d]) + " m along " + "xyz"[d] + which +
                               " lies outside the domain; accepted: [0, " + std::to_string(s.domain.size[d]) + ")");
    if (t.has("patch") && p.kind != "pressure")
      t.fail("patch", "is a key of kind = \"pressure\" only (here \"" + p.kind + "\")" + which);
    p.patch = t.vec3_or("patch", {0, 0, 0}, {0.0, 1e3}, "m");
    t.finish();
    out.push_back(p);
  }
  return out;
}

}  // namespace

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
    if (s.effects.free_surface && fl.has("hydrostatic"))
      fl.fail("hydrostatic", "is a key of the plain fluid (effects.free_surface = false): the free surface needs gravity "
                             "as a body force");
    if (!s.effects.free_surface) s.fluid.hydrostatic = fl.choice_or("hydrostatic", "in_pressure", {"in_pressure", "body_force"});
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
    s.particles.spheres = read_spheres(pt, s.domain, s.file);
    if (s.particles.packing == "none" && s.particles.spheres.empty())
      pt.fail("packing", "\"none\" places no particle: give [[particles.sphere]] entries, or packing = \"lattice\" / \"table2\"");
    s.particles.seed = std::uint64_t(pt.integer_or("seed", 1, 0, 1L << 62));
    s.particles.young_scale = pt.number_or("young_scale", 1.0, {1e-8, 1.0}, "");
    s.particles.dt = pt.number_or("dt", 0.0, non_negative, "s");
    s.particles.expected_impact_speed = pt.number_or("expected_impact_speed", 3.0, positive, "m/s");
    if (s.effects.rolling_friction) s.particles.rolling = pt.choice_or("rolling", "epsd2", {"epsd2", "cdt"});
    if (pt.has("wall_friction")) s.particles.wall_friction = pt.number("wall_friction", Range{0.0, 2.0, true, true}, "");
    if (s.effects.breakage) {
      s.particles.breakage_criterion =
          pt.choice_or("breakage_criterion", "max_normal_force", {"max_normal_force", "impact_force", "impact_energy"});
      if (s.particles.breakage_criterion == "impact_energy") {  // Vogel & Peukert 2003 (dem/breakage.hpp)
        s.particles.impact_f_mat = pt.number("impact_f_mat", positive, "kg/(J m)");
        s.particles.impact_xw_min = pt.number_or("impact_xw_min", 0.0, non_negative, "J m/kg");
        s.particles.crushing_strength = pt.number_or("crushing_strength", 0.0, non_negative, "Pa");  // not read by this criterion
        s.particles.weibull_modulus = pt.number_or("weibull_modulus", 0.0, non_negative, "");
      } else {
        s.particles.crushing_strength = pt.number("crushing_strength", positive, "Pa");
        s.particles.weibull_modulus = pt.number_or("weibull_modulus", 0.0, non_negative, "");
      }
    }
    s.particles.frame_interval = pt.number_or("frame_interval", 0.0, non_negative, "s");
    pt.finish();
    if (!s.channel.enabled && s.particles.packing != "none")
      root.fail("channel", "particles need the [channel] geometry (release box, gate, barrier) for packing = \"" +
                               s.particles.packing + "\"; without it only placed spheres (packing = \"none\") in a closed box");
  } else if (root.has("particles")) {
    root.fail("particles", "given, but effects.particles = false; remove the table or enable the particles");
  }
  if (s.effects.particles && s.effects.fluid) {
    s.coupling = read_coupling(root.optional_table("coupling"), root.optional_table("fines"), s.effects.fines,
                               s.effects.free_surface);
    if (s.coupling.fines_rheology == "viscosity_and_yield") {
      s.coupling.yield_correlation = resolve_path(s.coupling.yield_correlation, s.file);
      const auto c = coupling::fines::load_yield_correlation(s.coupling.yield_correlation, s.coupling.yield_sample);
      s.coupling.yield_alpha1 = c.alpha1;
      s.coupling.yield_beta1 = c.beta1;
      s.coupling.yield_v_max = c.cv_max;
      if (!(s.coupling.viscosity_cap > 0.0)) s.coupling.viscosity_cap = 100.0 * s.fluid.viscosity;
    }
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
    s.output.probe_interval = o->number_or("probe_interval", 0.0, non_negative, "s");
    if (s.output.probe_interval > 0.0 && root.array_of_tables("probe").empty())
      o->fail("probe_interval", "value " + std::to_string(s.output.probe_interval) + " s, but the scene has no [[probe]] to sample");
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
    s.parallel.dem_particles_per_thread = par->integer_or("dem_particles_per_thread", 0, 1, 1L << 30);
    par->finish();
  }
  if (s.output.interval == 0.0) s.output.interval = s.time.end / 100.0;
  if (s.output.frame_interval == 0.0) s.output.frame_interval = s.time.end / 10.0;
  if (s.output.probe_interval == 0.0) s.output.probe_interval = s.output.interval;
  s.probes = read_probes(root, s);
  root.finish();
  return s;
}

Scene load_scene(const std::string& path) { return parse_scene(SceneReader::from_file(path)); }

}  // namespace scene
