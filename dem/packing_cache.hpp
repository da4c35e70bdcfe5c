#pragma once
// A file cache of settled release-box packings (dem/packing.hpp). Settling a Table 2 case takes
// minutes (case 6: 27 252 spheres, ~50k DEM steps) and is deterministic for a given spec, so a
// run reads the packing back when a file made from the same inputs exists. The file names the
// inputs it was made from (a text key of every PackingSpec field and the materials' density and
// Poisson ratio, the only material data the settling uses); a file whose key differs is ignored.
//
// Format (little-endian, documented in docs/slope_impact.md): "DEBRIS-PACKING 1\n", uint64 key
// length, key text, uint64 n, then n records of {x, y, z, radius: float64; material: int32;
// breakable: uint8} and the PackingResult scalars (float64 x 11, int32 steps, uint8 converged).
#include <optional>
#include <string>
#include <vector>

#include "dem/packing.hpp"

namespace dem {

// Every input of pack_release_box() as "name = value" lines (values printed to round trip).
std::string packing_key(const std::vector<Material>& mats, const PackingSpec& s);
// File name in a cache directory for that key: packing_<nu>u_<nb>b_seed<S>_<16 hex of a hash>.bin
std::string packing_file_name(const PackingSpec& s, const std::string& key);

// nullopt when the file is absent or was made from another key; throws std::runtime_error
// naming the file when it is present but damaged.
std::optional<PackingResult> load_packing(const std::string& path, const std::string& key);
// Written to a temporary beside `path`, then renamed: the file is complete or absent.
// Throws std::runtime_error naming the file on an I/O error.
void save_packing(const std::string& path, const std::string& key, const PackingResult& r);

struct CachedPacking {
  PackingResult result;
  std::string file;   // the cache file read or written ("" when no cache directory)
  bool from_cache = false;
};
// Reads the packing from cache_dir when it holds one of the same key; otherwise packs and, when
// cache_dir is a directory, saves the result there. cache_dir "" disables the cache.
CachedPacking pack_release_box_cached(const std::vector<Material>& mats, const PackingSpec& s,
                                      const std::string& cache_dir);

}  // namespace dem
