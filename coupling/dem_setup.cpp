#include "coupling/dem_setup.hpp"

#include <cmath>
#include <random>
#include <sstream>

#include "coupling/simulation.hpp"
#include "dem/packing.hpp"
#include "dem/packing_cache.hpp"

namespace coupling {

namespace {

int material_index(const std::vector<dem::Material>& m, const std::string& name, const scene::Scene& s) {
  for (std::size_t i = 0; i < m.size(); ++i)
    if (m[i].name == name) return int(i);
  throw SimulationError(s.particles.materials_file + ": no material named '" + name +
                        "' (needed: unbreakable, breakable, wall; see data/materials/table1.toml)");
}

// Jittered simple-cubic fill of the release box, coarse spheres first, no overlap: a fast start
// for demos and tests (packing = "lattice"); the column may rise above the box height.
std::vector<dem::ParticleInit> lattice_fill(const scene::Scene& s, int mu, int mb, double du, double db) {
  std::vector<dem::ParticleInit> out;
  std::mt19937_64 rng(s.particles.seed);
  std::uniform_real_distribution<double> jit(-0.05, 0.05);
  const double W = s.domain.size[1], L = s.channel.release_length;
  double z0 = 0.0;
  auto fill = [&](long n, double d, int mat, bool br) {
    const double pitch = 1.02 * d;
    const int nx = std::max(1, int(std::floor(L / pitch))), ny = std::max(1, int(std::floor(W / pitch)));
    long k = 0;
    for (long layer = 0; k < n; ++layer)
      for (int j = 0; j < ny && k < n; ++j)
        for (int i = 0; i < nx && k < n; ++i, ++k) {
          dem::ParticleInit p;
          p.position = {(i + 0.5) * pitch + jit(rng) * d * 0.1, (j + 0.5) * pitch + jit(rng) * d * 0.1,
                        z0 + (layer + 0.5) * pitch};
          p.radius = 0.5 * d;
          p.material = mat;
          p.breakable = br;
          out.push_back(p);
        }
    const long layers = (n + long(nx) * ny - 1) / (long(nx) * ny);
    z0 += layers * pitch;
  };
  fill(s.particles.n_unbreakable, du, mu, false);
  fill(s.particles.n_breakable, db, mb, true);
  return out;
}

}  // namespace

DemSetup build_dem(const scene::Scene& s) {
  DemSetup out;
  std::vector<dem::Material> mats;
  try {
    mats = dem::load_materials(s.particles.materials_file);
  } catch (const std::exception& e) {
    throw SimulationError(s.file + ": key 'particles.materials': " + e.what());
  }
  // the packings fill the release box with the two grain materials; placed spheres name their own
  const bool packs = s.particles.packing != "none";
  const int mu = packs ? material_index(mats, "unbreakable", s) : -1, mb = packs ? material_index(mats, "breakable", s) : -1,
            mw = material_index(mats, "wall", s);
  const double L = s.domain.size[0], W = s.domain.size[1], H = s.domain.size[2];
  std::vector<dem::Wall> walls;
  walls.push_back(dem::make_plane("bed", {0, 0, 0}, {0, 0, 1}, mw));
  walls.push_back(dem::make_plane("side_left", {0, 0, 0}, {0, 1, 0}, mw));
  walls.push_back(dem::make_plane("side_right", {0, W, 0}, {0, -1, 0}, mw));
  walls.push_back(dem::make_plane("back", {0, 0, 0}, {1, 0, 0}, mw));
  walls.push_back(dem::make_plane("end", {L, 0, 0}, {-1, 0, 0}, mw));
  walls.push_back(dem::make_plane("lid", {0, 0, H}, {0, 0, -1}, mw));
  if (s.channel.enabled) {  // the seed's channel: the gate of the release box and the barrier
    if (s.channel.gate) {
      dem::Wall g = dem::make_plane("gate", {s.channel.release_length, 0, 0}, {-1, 0, 0}, mw);
      g.active_until = 0.0;  // opens at t = 0
      walls.push_back(g);
    }
    out.barrier_wall = int(walls.size());
    walls.push_back(dem::make_plane("barrier", {s.channel.barrier_x, 0, 0}, {-1, 0, 0}, mw));
  }  // else a closed box: the six faces only (placed spheres, e.g. a settling tank)

  dem::Parameters prm;
  const auto g = s.domain.gravity_vector();
  prm.gravity = {g[0], g[1], g[2]};
  prm.young_scale = s.particles.young_scale;
  if (s.parallel.dem_particles_per_thread > 0) prm.min_particles_per_thread = int(s.parallel.dem_particles_per_thread);
  if (s.parallel.always) prm.min_particles_per_thread = 1;  // [parallel] threading = "always"
  prm.time_step.expected_impact_speed = s.particles.expected_impact_speed;
  if (s.effects.rolling_friction)
    prm.rolling = s.particles.rolling == "cdt" ? dem::RollingModel::cdt : dem::RollingModel::epsd2;
  if (s.effects.breakage) {
    const std::string& bc = s.particles.breakage_criterion;
    prm.breakage.criterion = bc == "impact_force"    ? dem::BreakageCriterion::impact_force
                             : bc == "impact_energy" ? dem::BreakageCriterion::impact_energy
                                                     : dem::BreakageCriterion::max_normal_force;
    prm.breakage.f_mat = s.particles.impact_f_mat;
    prm.breakage.xw_min = s.particles.impact_xw_min;
    prm.breakage.crushing_strength = s.particles.crushing_strength;
    prm.breakage.weibull_modulus = s.particles.weibull_modulus;
    prm.breakage.seed = s.particles.seed;
    prm.breakage.force_scale = std::pow(s.particles.young_scale, -0.4);  // dem/README.md: impact peaks ~ s^(2/5)
    prm.breakage.stiffness_ratio = 1.0 / s.particles.young_scale;        // impact_force: the real modulus
  }
  // coarse graining (packing = table2): diameters x k, counts / k^3, so every volume ratio (and
  // the Table 2 v_fines) is kept; k = 1 is the paper's grain size
  const double k = s.particles.packing == "table2" ? s.particles.grain_scale : 1.0;
  const double du = packs ? k * mats[mu].diameter : 0.0, db = packs ? k * mats[mb].diameter : 0.0;
  std::vector<dem::ParticleInit> ps;
  std::ostringstream rep;
  if (s.particles.packing == "table2") {
    const auto& c = dem::table2_case(s.particles.table2_case);
    dem::PackingSpec spec;
    spec.box_size = {s.channel.release_length, W, s.channel.release_height};
    spec.n_unbreakable = int(std::lround(c.n_unbreakable / (k * k * k)));
    spec.n_breakable = int(std::lround(c.n_breakable / (k * k * k)));
    spec.d_unbreakable = du;
    spec.d_breakable = db;
    spec.material_unbreakable = mu;
    spec.material_breakable = mb;
    spec.seed = s.particles.seed;
    const double th = s.domain.slope_deg * M_PI / 180.0;
    spec.gravity_direction = {std::sin(th), 0.0, -std::cos(th)};
    dem::CachedPacking cp;
    try {
      cp = dem::pack_release_box_cached(mats, spec, s.particles.packing_cache);
    } catch (const std::runtime_error& e) {
      throw SimulationError(s.file + ": key 'particles.packing_cache': " + e.what() +
                            " (delete the file to settle anew, or set packing_cache = \"\" to bypass the cache)");
    }
    const dem::PackingResult& r = cp.result;
    ps = r.particles;
    rep << "Table 2 case " << c.id << ": " << spec.n_unbreakable << " unbreakable + " << spec.n_breakable << " breakable";
    if (k != 1.0) rep << " (coarse grained x" << k << ": d = " << du << " / " << db << " m)";
    rep << (cp.from_cache ? ", read from " + cp.file : cp.file.empty() ? std::string() : ", settled and saved to " + cp.file)
        << ", packing fraction " << r.fraction_bulk << " (bulk), bed height " << r.bed_height << " m, settled "
        << r.settle_time << " s" << (r.converged ? "" : " (NOT converged)");
  } else if (s.particles.packing == "lattice") {
    ps = lattice_fill(s, mu, mb, du, db);
    rep << "lattice fill: " << s.particles.n_unbreakable << " unbreakable + " << s.particles.n_breakable << " breakable";
  }
  // [[particles.sphere]]: placed as given; neither inside the barrier nor overlapping the packing
  const std::size_t packed = ps.size();
  for (std::size_t k = 0; k < s.particles.spheres.size(); ++k) {
    const scene::Sphere& sp = s.particles.spheres[k];
    const std::string which = s.file + ": key 'particles.sphere' (entry " + std::to_string(k) + ")";
    int m = -1;
    for (std::size_t i = 0; i < mats.size(); ++i)
      if (mats[i].name == sp.material) m = int(i);
    if (m < 0 || m == mw)
      throw SimulationError(which + ": material '" + sp.material + "' is not a grain material of " + s.particles.materials_file +
                            " (accepted: unbreakable, breakable, or another material there but the wall's)");
    if (s.channel.enabled && sp.position[0] + sp.radius > s.channel.barrier_x)
      throw SimulationError(which + ": the sphere reaches x = " + std::to_string(sp.position[0] + sp.radius) +
                            " m, beyond the barrier at x = " + std::to_string(s.channel.barrier_x) + " m");
    dem::ParticleInit p;
    p.position = {sp.position[0], sp.position[1], sp.position[2]};
    p.radius = sp.radius;
    p.material = m;
    p.breakable = sp.breakable;
    p.velocity = {sp.velocity[0], sp.velocity[1], sp.velocity[2]};
    p.angular_velocity = {sp.angular_velocity[0], sp.angular_velocity[1], sp.angular_velocity[2]};
    for (std::size_t j = 0; j < packed; ++j) {
      const double rs = ps[j].radius + p.radius;
      if (norm2(ps[j].position - p.position) < rs * rs)
        throw SimulationError(which + ": the sphere overlaps a particle of the packing at (" + std::to_string(ps[j].position.x) +
                              ", " + std::to_string(ps[j].position.y) + ", " + std::to_string(ps[j].position.z) + ") m");
    }
    ps.push_back(p);
  }
  if (!s.particles.spheres.empty()) rep << (packed ? " + " : "") << s.particles.spheres.size() << " placed sphere(s)";
  for (const auto& p : ps)
    if (p.position.z + p.radius > H)
      throw SimulationError(s.file + ": key 'domain.size': the packed particles reach z = " + std::to_string(p.position.z + p.radius) +
                            " m, above the domain height " + std::to_string(H) + " m; make the domain taller");
  out.system = std::make_unique<dem::System>(mats, walls, prm);
  if (s.particles.wall_friction >= 0.0)  // the bed's, sides' and barrier's friction with every grain material
    for (int m = 0; m < int(mats.size()); ++m) {
      if (m == mw) continue;
      const dem::PairProperties pp = out.system->pairs()(m, mw);
      out.system->pairs().set(m, mw, pp.restitution, s.particles.wall_friction, pp.rolling_friction);
    }
  for (const auto& p : ps) out.system->add_particle(p);
  const auto lim = out.system->time_step_limits();
  out.dt = s.particles.dt > 0 ? s.particles.dt : 0.8 * lim.dt_max;
  if (out.dt > lim.dt_max)
    throw SimulationError(s.file + ": key 'particles.dt': " + std::to_string(out.dt) + " s exceeds the stable DEM step " +
                          std::to_string(lim.dt_max) + " s (Rayleigh time " + std::to_string(lim.rayleigh_time) + " s, " +
                          lim.rayleigh_what + "; Hertz time " + std::to_string(lim.hertz_time) + " s, " + lim.hertz_what +
                          "); lower particles.dt, or lower particles.young_scale (softer contacts allow larger steps)");
  out.packing_report = rep.str();
  return out;
}

}  // namespace coupling
