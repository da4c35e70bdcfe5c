#pragma once
// Small builders shared by the PSM tests: a fluid box, a unit converter, a DEM system.
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "coupling/coupled_step.hpp"
#include "dem/dem_system.hpp"
#include "lbm/fluid_solver.hpp"
#include "lbm/units.hpp"

namespace psmtest {

constexpr double pi = 3.14159265358979323846;

inline lbm::Geometry box(int nx, int ny, int nz, std::array<bool, 3> periodic) {
  return lbm::Geometry(lbm::Grid(nx, ny, nz), periodic, {0, 1, 2, 3, 4, 5});
}

inline dem::Material material(double density) {
  dem::Material m;
  m.name = "sphere";
  m.density = density;
  m.young = 1e7;
  m.poisson = 0.3;
  m.restitution = 0.5;
  m.friction = 0.3;
  return m;
}

inline std::unique_ptr<dem::System> dem_system(double density, dem::Vec3 gravity) {
  dem::Parameters prm;
  prm.gravity = gravity;
  prm.check_time_step = false;
  return std::make_unique<dem::System>(std::vector<dem::Material>{material(density)}, std::vector<dem::Wall>{}, prm);
}

// Lattice rest frame helpers: SI centre of a lattice coordinate (cell i has its centre at i).
inline dem::Vec3 at(const lbm::UnitConverter& u, double x, double y, double z) {
  return {u.length_to_si(x - 0.5), u.length_to_si(y - 0.5), u.length_to_si(z - 0.5)};
}

}  // namespace psmtest
