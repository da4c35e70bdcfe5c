#include "dem/packing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dem/breakage.hpp"
#include "dem/dem_system.hpp"

namespace dem {

const std::array<Table2Case, 8>& table2_cases() {
  // Seed paper, Table 2 "Summary of eight simulated cases for the study".
  static const std::array<Table2Case, 8> t{{{1, 0, 8561, 0.0},
                                            {2, 4967, 7712, 0.1623},
                                            {3, 9784, 6780, 0.2801},
                                            {4, 13950, 5721, 0.3503},
                                            {5, 18990, 4933, 0.4368},
                                            {6, 23230, 4022, 0.4871},
                                            {7, 25264, 3585, 0.5082},
                                            {8, 27346, 3136, 0.5280}}};
  return t;
}

const Table2Case& table2_case(int id) {
  if (id < 1 || id > 8) throw std::out_of_range("Table 2 case " + std::to_string(id) + " (accepted: 1..8)");
  return table2_cases()[id - 1];
}

double fines_fraction_table2(const Table2Case& c, double d_b, double d_u, double box_volume) {
  const double vb = c.n_breakable * std::numbers::pi / 6.0 * d_b * d_b * d_b;
  const double vs = vb + c.n_unbreakable * std::numbers::pi / 6.0 * d_u * d_u * d_u;
  return vb / (vb + (box_volume - vs));
}

namespace {

// Uniform hash grid over a box with linked lists, for overlap and point queries.
struct HashGrid {
  Vec3 lo;
  double cell = 1.0;
  std::int64_t nx = 1, ny = 1, nz = 1;
  std::vector<std::int64_t> head, next;
  HashGrid(Vec3 lo_, Vec3 hi, double c, std::size_t cap) : lo(lo_), cell(c) {
    nx = std::max<std::int64_t>(1, static_cast<std::int64_t>((hi.x - lo.x) / c) + 1);
    ny = std::max<std::int64_t>(1, static_cast<std::int64_t>((hi.y - lo.y) / c) + 1);
    nz = std::max<std::int64_t>(1, static_cast<std::int64_t>((hi.z - lo.z) / c) + 1);
    head.assign(nx * ny * nz, -1);
    next.reserve(cap);
  }
  std::int64_t clampi(double v, double l, std::int64_t n) const {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((v - l) / cell)), 0, n - 1);
  }
  std::int64_t index(Vec3 x) const { return clampi(x.x, lo.x, nx) + nx * (clampi(x.y, lo.y, ny) + ny * clampi(x.z, lo.z, nz)); }
  void insert(std::int64_t k, Vec3 x) {
    const std::int64_t c = index(x);
    if (static_cast<std::int64_t>(next.size()) <= k) next.resize(k + 1, -1);
    next[k] = head[c];
    head[c] = k;
  }
  template <class F>
  bool any_near(Vec3 x, F&& pred) const {
    const std::int64_t cx = clampi(x.x, lo.x, nx), cy = clampi(x.y, lo.y, ny), cz = clampi(x.z, lo.z, nz);
    for (std::int64_t z = std::max<std::int64_t>(0, cz - 1); z <= std::min(nz - 1, cz + 1); ++z)
      for (std::int64_t y = std::max<std::int64_t>(0, cy - 1); y <= std::min(ny - 1, cy + 1); ++y)
        for (std::int64_t xx = std::max<std::int64_t>(0, cx - 1); xx <= std::min(nx - 1, cx + 1); ++xx)
          for (std::int64_t k = head[xx + nx * (y + ny * z)]; k >= 0; k = next[k])
            if (pred(k)) return true;
    return false;
  }
};

double sphere_volume(double d) { return std::numbers::pi / 6.0 * d * d * d; }

}  // namespace

std::vector<ParticleInit> insert_random(const PackingSpec& s, double& column_height) {
  if (s.n_unbreakable < 0 || s.n_breakable < 0) throw std::invalid_argument("packing: negative particle count");
  const double vs = s.n_unbreakable * sphere_volume(s.d_unbreakable) + s.n_breakable * sphere_volume(s.d_breakable);
  const double area = s.box_size.x * s.box_size.y;
  double h = std::max(vs / (area * s.insertion_fraction), std::max(s.d_unbreakable, s.d_breakable));
  const double dmax = std::max(s.d_unbreakable, s.d_breakable);
  std::uint64_t draw = 0;
  auto uniform = [&]() { return uniform_from_key(s.seed * 0x9E3779B97F4A7C15ull + (draw++)); };
  for (int attempt_round = 0; attempt_round < 20; ++attempt_round, h *= 1.1) {
    std::vector<ParticleInit> out;
    out.reserve(s.n_unbreakable + s.n_breakable);
    const Vec3 hi = s.box_lo + Vec3{s.box_size.x, s.box_size.y, h};
    HashGrid grid(s.box_lo, hi, dmax, s.n_unbreakable + s.n_breakable);
    bool ok = true;
    for (int k = 0; k < s.n_unbreakable + s.n_breakable && ok; ++k) {
      const bool coarse = k < s.n_unbreakable;
      const double r = 0.5 * (coarse ? s.d_unbreakable : s.d_breakable);
      ok = false;
      for (int a = 0; a < 100000; ++a) {
        const Vec3 x{s.box_lo.x + r + (s.box_size.x - 2 * r) * uniform(), s.box_lo.y + r + (s.box_size.y - 2 * r) * uniform(),
                     s.box_lo.z + r + (h - 2 * r) * uniform()};
        const bool overlap = grid.any_near(x, [&](std::int64_t q) {
          const double c = r + out[q].radius;
          return norm2(x - out[q].position) < c * c;
        });
        if (overlap) continue;
        ParticleInit p;
        p.position = x;
        p.radius = r;
        p.material = coarse ? s.material_unbreakable : s.material_breakable;
        p.breakable = !coarse;
        grid.insert(static_cast<std::int64_t>(out.size()), x);
        out.push_back(p);
        ok = true;
        break;
      }
    }
    if (ok) {
      column_height = h;
      return out;
    }
  }
  throw std::runtime_error("packing: random insertion failed even in a column 6x taller than planned");
}

double sampled_fraction(const std::vector<ParticleInit>& ps, Vec3 lo, Vec3 hi, int n_points, std::uint64_t seed) {
  double rmax = 0.0;
  for (auto& p : ps) rmax = std::max(rmax, p.radius);
  if (ps.empty() || n_points <= 0) return 0.0;
  const Vec3 pad{rmax, rmax, rmax};
  HashGrid grid(lo - pad, hi + pad, 2.0 * rmax, ps.size());
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const Vec3 x = ps[k].position;
    if (x.x < lo.x - rmax || x.y < lo.y - rmax || x.z < lo.z - rmax || x.x > hi.x + rmax || x.y > hi.y + rmax ||
        x.z > hi.z + rmax)
      continue;
    grid.insert(static_cast<std::int64_t>(k), x);
  }
  grid.next.resize(ps.size(), -1);
  int inside = 0;
  for (int q = 0; q < n_points; ++q) {
    const std::uint64_t key = seed * 0xD6E8FEB86659FD93ull + 3ull * q;
    const Vec3 x{lo.x + (hi.x - lo.x) * uniform_from_key(key), lo.y + (hi.y - lo.y) * uniform_from_key(key + 1),
                 lo.z + (hi.z - lo.z) * uniform_from_key(key + 2)};
    if (grid.any_near(x, [&](std::int64_t k) { return norm2(x - ps[k].position) < ps[k].radius * ps[k].radius; }))
      ++inside;
  }
  return static_cast<double>(inside) / n_points;
}

PackingResult pack_release_box(const std::vector<Material>& mats_in, const PackingSpec& s) {
  PackingResult res;
  res.particles = insert_random(s, res.insertion_height);
  const std::size_t n = res.particles.size();
  res.solid_volume = s.n_unbreakable * sphere_volume(s.d_unbreakable) + s.n_breakable * sphere_volume(s.d_breakable);
  const double area = s.box_size.x * s.box_size.y;
  res.fraction_nominal = res.solid_volume / (area * s.box_size.z);

  // settling materials: same densities and Poisson ratios, settle_* contact properties
  std::vector<Material> mats = mats_in;
  for (Material& m : mats) {
    m.young = s.settle_young;
    m.restitution = s.settle_restitution;
    m.friction = s.settle_friction;
    m.rolling_friction = 0.0;
  }
  Material wall_mat = mats[s.material_unbreakable];
  wall_mat.name = "packing_wall";
  mats.push_back(wall_mat);
  const int wm = static_cast<int>(mats.size()) - 1;
  const Vec3 lo = s.box_lo, hi = s.box_lo + s.box_size;
  std::vector<Wall> walls{make_plane("bottom", lo, {0, 0, 1}, wm), make_plane("x_min", lo, {1, 0, 0}, wm),
                          make_plane("x_max", hi, {-1, 0, 0}, wm), make_plane("y_min", lo, {0, 1, 0}, wm),
                          make_plane("y_max", hi, {0, -1, 0}, wm)};
  Parameters prm;
  const double gl = norm(s.gravity_direction);
  prm.gravity = gl > 0.0 ? s.gravity_direction * (s.gravity / gl) : Vec3{0.0, 0.0, -s.gravity};
  prm.time_step.expected_impact_speed = std::sqrt(2.0 * s.gravity * res.insertion_height);
  System sys(mats, walls, prm);
  for (const ParticleInit& p : res.particles) sys.add_particle(p);
  const double dt = s.dt > 0.0 ? s.dt : 0.8 * sys.time_step_limits().dt_max;

  double m_mean = 0.0, d_mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    m_mean += sys.particles().mass[i];
    d_mean += 2.0 * sys.particles().radius[i];
  }
  m_mean /= std::max<std::size_t>(n, 1);
  d_mean /= std::max<std::size_t>(n, 1);
  const double ke_scale = std::max<std::size_t>(n, 1) * m_mean * s.gravity * std::max(d_mean, 1e-300);
  const double t_fall = std::sqrt(2.0 * res.insertion_height / s.gravity);
  bool arrested = false;
  while (sys.time() < s.max_time) {
    sys.advance(s.check_every, dt);
    res.settle_steps += s.check_every;
    res.ke_ratio = sys.kinetic_energy() / ke_scale;
    if (!arrested && sys.time() > t_fall && (res.ke_ratio < s.compact_ke || sys.time() > 0.5 * s.max_time)) {
      arrested = true;  // phase 2: freeze the compacted packing with friction
      res.compact_time = sys.time();
      for (int a = 0; a < static_cast<int>(mats.size()); ++a)
        for (int b = a; b < static_cast<int>(mats.size()); ++b)
          sys.pairs().set(a, b, s.settle_restitution, s.arrest_friction, 0.0);
    }
    if (arrested && res.ke_ratio < s.ke_threshold) {
      res.converged = true;
      break;
    }
  }
  res.settle_time = sys.time();

  // back to insertion order (ids are insertion indices), at rest
  const Particles& P = sys.particles();
  for (std::size_t k = 0; k < P.size(); ++k) {
    ParticleInit& q = res.particles[P.id[k]];
    q.position = P.x[k];
    q.velocity = {};
    q.angular_velocity = {};
  }
  double top = 0.0;
  for (const ParticleInit& q : res.particles) top = std::max(top, q.position.z + q.radius - lo.z);
  res.bed_height = top;
  res.fraction_bed = res.solid_volume / (area * top);
  {  // rough free surface: mean of the column-wise highest tops
    const double cell = std::max(s.d_unbreakable, s.d_breakable);
    const int nx = std::max(1, static_cast<int>(s.box_size.x / cell)), ny = std::max(1, static_cast<int>(s.box_size.y / cell));
    std::vector<double> col(static_cast<std::size_t>(nx) * ny, 0.0);
    for (const ParticleInit& q : res.particles) {
      const int ix = std::clamp(static_cast<int>((q.position.x - lo.x) / s.box_size.x * nx), 0, nx - 1);
      const int iy = std::clamp(static_cast<int>((q.position.y - lo.y) / s.box_size.y * ny), 0, ny - 1);
      double& c = col[static_cast<std::size_t>(iy) * nx + ix];
      c = std::max(c, q.position.z + q.radius - lo.z);
    }
    double sum = 0.0;
    for (double c : col) sum += c;
    res.surface_height = sum / col.size();
    res.fraction_surface = res.solid_volume / (area * res.surface_height);
  }
  const double dm = std::max(s.d_unbreakable, s.d_breakable);
  const Vec3 blo{lo.x + 2 * dm, lo.y + 2 * dm, lo.z + 2 * dm}, bhi{hi.x - 2 * dm, hi.y - 2 * dm, lo.z + top - 3 * dm};
  res.fraction_bulk = (bhi.z > blo.z) ? sampled_fraction(res.particles, blo, bhi, 200000, s.seed) : 0.0;
  return res;
}

}  // namespace dem
