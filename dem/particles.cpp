#include "dem/particles.hpp"

#include <limits>
#include <numbers>

namespace dem {

std::size_t Particles::add(const ParticleInit& p, double density, std::uint64_t global_id) {
  const double r = p.radius;
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double I = 0.4 * m * r * r;
  id.push_back(global_id);
  material.push_back(p.material);
  breakable.push_back(p.breakable ? 1 : 0);
  radius.push_back(r);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inertia.push_back(I);
  inv_inertia.push_back(1.0 / I);
  crush_force.push_back(std::numeric_limits<double>::infinity());
  x.push_back(p.position);
  v.push_back(p.velocity);
  omega.push_back(p.angular_velocity);
  force.push_back({});
  torque.push_back({});
  fn_max.push_back(0.0);
  ext_force.push_back({});
  ext_torque.push_back({});
  return id.size() - 1;
}

double Particles::volume(std::size_t i) const {
  const double r = radius[i];
  return 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

template <class F>
static void for_each_field(Particles& p, F&& f) {
  f(p.id); f(p.material); f(p.breakable); f(p.radius); f(p.mass); f(p.inv_mass); f(p.inertia);
  f(p.inv_inertia); f(p.crush_force); f(p.x); f(p.v); f(p.omega); f(p.force); f(p.torque);
  f(p.fn_max); f(p.ext_force); f(p.ext_torque);
}

std::vector<std::int64_t> Particles::compact(const std::vector<std::uint8_t>& keep) {
  const std::size_t n = size();
  std::vector<std::int64_t> new_of_old(n, -1);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) new_of_old[i] = static_cast<std::int64_t>(k++);
  for_each_field(*this, [&](auto& a) {
    std::size_t w = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (keep[i]) a[w++] = a[i];
    a.resize(w);
  });
  return new_of_old;
}

void Particles::permute(const std::vector<std::int64_t>& old_of_new) {
  for_each_field(*this, [&](auto& a) {
    auto tmp = a;
    for (std::size_t k = 0; k < old_of_new.size(); ++k) a[k] = tmp[old_of_new[k]];
  });
}

}  // namespace dem
