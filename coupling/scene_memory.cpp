#include "coupling/scene_memory.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "coupling/psm/psm_coupler.hpp"
#include "dem/material.hpp"
#include "dem/packing.hpp"

namespace scene {

namespace {

// Largest particle diameter of the scene's materials [m], 0 if the file cannot be read (the DEM
// setup reports that later; the estimate then counts spheres as smaller than a cell).
double largest_diameter(const Scene& s) {
  double d = 0.0;
  try {
    for (const auto& m : dem::load_materials(s.particles.materials_file)) d = std::max(d, m.diameter);
  } catch (...) {
  }
  return d;
}

double particle_count(const Scene& s) {
  const double placed = double(s.particles.spheres.size());
  if (s.particles.packing == "table2") {
    try {
      const auto& c = dem::table2_case(s.particles.table2_case);
      return double(c.n_breakable) + double(c.n_unbreakable) + placed;
    } catch (...) {
      return placed;
    }
  }
  return double(s.particles.n_unbreakable) + double(s.particles.n_breakable) + placed;
}

}  // namespace

MemoryEstimate estimate_memory(const Scene& s) {
  MemoryEstimate m;
  const auto& e = s.effects;
  if (e.particles) {
    m.particles = particle_count(s);
    m.bytes_per_particle = 600.0;  // SoA state, Verlet pair and wall lists with histories, linked cells
  }
  if (!e.fluid) return m;
  // cells with ghosts; lbm::Grid pads each x row to a multiple of 16 cells
  const double n[3] = {std::round(s.domain.size[0] / s.domain.dx) + 2.0, std::round(s.domain.size[1] / s.domain.dx) + 2.0,
                       std::round(s.domain.size[2] / s.domain.dx) + 2.0};
  m.cells = std::ceil(n[0] / 16.0) * 16.0 * n[1] * n[2];
  const double t = s.collision.precision == "float" ? 4.0 : 8.0, dbl = sizeof(double);
  double b = 2 * 19 * t + sizeof(std::uint16_t);  // two population buffers; geometry wall ids
  if (!e.free_surface) {
    if (e.rheology != "newtonian" || s.rheology.smagorinsky) b += sizeof(std::uint8_t);  // rheology state bits
  } else {
    b += sizeof(std::uint8_t) + 2 * dbl + 4 * t;  // flags; mass, fill; density, velocity
    if (e.particles) {
      b += sizeof(std::uint32_t) + sizeof(std::int32_t);  // solver's covered slot; PSM slot of the cell
      if (e.fines != "off") {
        b += 2 * t + 3 * dbl;  // density and viscosity fields; fines volume, fraction v, E
        if (e.fines == "transport") b += 2 * dbl + sizeof(std::uint8_t);  // new volume, limiter, work-list mark
      }
      // PSM coverage: cells per sphere (8 trilinear ones for spheres within a cell, else its
      // bounding box), each a contribution and a covered slot of 17 moments (E, EU, EUU, q, m, fb)
      const double r = largest_diameter(s) / 2.0 / s.domain.dx;
      const double cells = r <= 0.5 ? 8.0 : std::pow(2.0 * r + 2.0, 3.0);
      m.bytes_per_particle += cells * (sizeof(coupling::psm::Contribution) + sizeof(std::uint32_t) + 17 * dbl);
      // the coverage snap keeps each sampled sphere's overlaps between builds
      if (s.coupling.coverage_snap > 0.0 && r > 0.5) m.bytes_per_particle += cells * sizeof(coupling::psm::CachedOverlap);
    }
  }
  m.bytes_per_cell = b;
  return m;
}

MemoryCap memory_cap() {
  MemoryCap cap;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) cap = {double(pages) * double(page), "physical memory"};
  for (const char* f : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream in(f);
    double limit = 0;
    if (in >> limit && limit > 0 && limit < cap.bytes) cap = {limit, std::string("cgroup limit (") + f + ")"};
  }
  return cap;
}

void check_size(const Scene& s, double max_bytes, const std::string& limit) {
  const MemoryEstimate m = estimate_memory(s);
  if (!(m.total() > max_bytes)) return;
  std::ostringstream o;
  o.precision(3);
  const bool solids = m.solids() > m.fluid();
  o << s.file << ": key '" << (solids ? "particles.n_unbreakable" : "domain.dx") << "': the scene would need about "
    << m.total() / 1e9 << " GB (";
  if (m.cells > 0) o << m.cells << " cells x " << m.bytes_per_cell << " B = " << m.fluid() / 1e9 << " GB for the fluid";
  if (m.cells > 0 && m.particles > 0) o << ", ";
  if (m.particles > 0) o << m.particles << " particles x " << m.bytes_per_particle << " B = " << m.solids() / 1e9 << " GB";
  o << "), more than the " << max_bytes / 1e9 << " GB " << limit << "; "
    << (solids ? "use fewer particles" : "use a coarser dx or a smaller domain");
  throw SceneError(o.str());
}

}  // namespace scene
