#include "dem/packing_cache.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dem {

namespace {

constexpr char kMagic[] = "DEBRIS-PACKING 1\n";
// Raise when pack_release_box() changes what it produces for the same spec.
constexpr int kAlgorithm = 1;

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

template <class T>
void put(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
T get(std::istream& in, const std::string& path) {
  T v{};
  if (!in.read(reinterpret_cast<char*>(&v), sizeof(T))) throw std::runtime_error(path + ": packing file truncated");
  return v;
}

}  // namespace

std::string packing_key(const std::vector<Material>& mats, const PackingSpec& s) {
  std::ostringstream k;
  k.precision(17);
  auto v3 = [&](const char* n, Vec3 v) { k << n << " = " << v.x << ' ' << v.y << ' ' << v.z << '\n'; };
  k << "algorithm = " << kAlgorithm << '\n';
  v3("box_lo", s.box_lo);
  v3("box_size", s.box_size);
  k << "n_unbreakable = " << s.n_unbreakable << "\nn_breakable = " << s.n_breakable << "\nd_unbreakable = " << s.d_unbreakable
    << "\nd_breakable = " << s.d_breakable << "\nmaterial_unbreakable = " << s.material_unbreakable
    << "\nmaterial_breakable = " << s.material_breakable << "\nseed = " << s.seed
    << "\ninsertion_fraction = " << s.insertion_fraction << "\ngravity = " << s.gravity << '\n';
  v3("gravity_direction", s.gravity_direction);
  k << "settle_friction = " << s.settle_friction << "\narrest_friction = " << s.arrest_friction
    << "\ncompact_ke = " << s.compact_ke << "\nsettle_young = " << s.settle_young
    << "\nsettle_restitution = " << s.settle_restitution << "\ndt = " << s.dt << "\nke_threshold = " << s.ke_threshold
    << "\nmax_time = " << s.max_time << "\ncheck_every = " << s.check_every << '\n';
  for (std::size_t m = 0; m < mats.size(); ++m)
    k << "material " << m << " = " << mats[m].name << " density " << mats[m].density << " poisson " << mats[m].poisson << '\n';
  return k.str();
}

std::string packing_file_name(const PackingSpec& s, const std::string& key) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(key)));
  return "packing_" + std::to_string(s.n_unbreakable) + "u_" + std::to_string(s.n_breakable) + "b_seed" +
         std::to_string(s.seed) + "_" + hex + ".bin";
}

std::optional<PackingResult> load_packing(const std::string& path, const std::string& key) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string magic(sizeof kMagic - 1, '\0');
  if (!in.read(magic.data(), static_cast<std::streamsize>(magic.size())) || magic != kMagic)
    throw std::runtime_error(path + ": not a packing file (expected the header '" + std::string(kMagic, sizeof kMagic - 2) + "')");
  const auto kl = get<std::uint64_t>(in, path);
  if (kl > (1u << 20)) throw std::runtime_error(path + ": packing file damaged (key length " + std::to_string(kl) + ")");
  std::string k(kl, '\0');
  if (!in.read(k.data(), static_cast<std::streamsize>(kl))) throw std::runtime_error(path + ": packing file truncated");
  if (k != key) return std::nullopt;
  const auto n = get<std::uint64_t>(in, path);
  if (n > (1ull << 32)) throw std::runtime_error(path + ": packing file damaged (count " + std::to_string(n) + ")");
  PackingResult r;
  r.particles.resize(n);
  for (ParticleInit& p : r.particles) {
    p.position.x = get<double>(in, path);
    p.position.y = get<double>(in, path);
    p.position.z = get<double>(in, path);
    p.radius = get<double>(in, path);
    p.material = get<std::int32_t>(in, path);
    p.breakable = get<std::uint8_t>(in, path) != 0;
  }
  for (double* d : {&r.solid_volume, &r.insertion_height, &r.bed_height, &r.surface_height, &r.fraction_nominal,
                    &r.fraction_bed, &r.fraction_surface, &r.fraction_bulk, &r.settle_time, &r.compact_time, &r.ke_ratio})
    *d = get<double>(in, path);
  r.settle_steps = get<std::int32_t>(in, path);
  r.converged = get<std::uint8_t>(in, path) != 0;
  in.peek();
  if (!in.eof()) throw std::runtime_error(path + ": packing file damaged (bytes after the last record)");
  return r;
}

void save_packing(const std::string& path, const std::string& key, const PackingResult& r) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
    if (!o) throw std::runtime_error(tmp + ": cannot write the packing cache file");
    o.write(kMagic, sizeof kMagic - 1);
    put<std::uint64_t>(o, key.size());
    o.write(key.data(), static_cast<std::streamsize>(key.size()));
    put<std::uint64_t>(o, r.particles.size());
    for (const ParticleInit& p : r.particles) {
      put(o, p.position.x);
      put(o, p.position.y);
      put(o, p.position.z);
      put(o, p.radius);
      put<std::int32_t>(o, p.material);
      put<std::uint8_t>(o, p.breakable ? 1 : 0);
    }
    for (double d : {r.solid_volume, r.insertion_height, r.bed_height, r.surface_height, r.fraction_nominal, r.fraction_bed,
                     r.fraction_surface, r.fraction_bulk, r.settle_time, r.compact_time, r.ke_ratio})
      put(o, d);
    put<std::int32_t>(o, r.settle_steps);
    put<std::uint8_t>(o, r.converged ? 1 : 0);
    o.flush();
    if (!o) {
      std::remove(tmp.c_str());
      throw std::runtime_error(tmp + ": write failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the packing cache file into place: " + ec.message());
  }
}

CachedPacking pack_release_box_cached(const std::vector<Material>& mats, const PackingSpec& s, const std::string& cache_dir) {
  CachedPacking out;
  const std::string key = packing_key(mats, s);
  if (!cache_dir.empty()) out.file = (std::filesystem::path(cache_dir) / packing_file_name(s, key)).string();
  if (!out.file.empty()) {
    if (auto r = load_packing(out.file, key)) {
      out.result = std::move(*r);
      out.from_cache = true;
      return out;
    }
  }
  out.result = pack_release_box(mats, s);
  std::error_code ec;
  if (!out.file.empty() && std::filesystem::is_directory(cache_dir, ec)) {
    save_packing(out.file, key, out.result);
  } else {
    out.file.clear();
  }
  return out;
}

}  // namespace dem
