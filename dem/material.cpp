#include "dem/material.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace dem {

double restitution_beta(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

void validate_material(const Material& m, const std::string& where) {
  auto fail = [&](const char* key, double v, const char* accepted) {
    std::ostringstream s;
    s << where << ": material '" << m.name << "' key '" << key << "' = " << v << " (accepted: " << accepted
      << ")";
    throw std::invalid_argument(s.str());
  };
  if (!(m.density > 0.0)) fail("density", m.density, "> 0 kg/m^3");
  if (!(m.young > 0.0)) fail("young", m.young, "> 0 Pa");
  if (!(m.poisson > -1.0 && m.poisson < 0.5)) fail("poisson", m.poisson, "-1 < nu < 0.5");
  if (!(m.restitution > 0.0 && m.restitution <= 1.0)) fail("restitution", m.restitution, "0 < e <= 1");
  if (!(m.friction >= 0.0)) fail("friction", m.friction, ">= 0");
  if (!(m.rolling_friction >= 0.0)) fail("rolling_friction", m.rolling_friction, ">= 0");
  if (!(m.diameter >= 0.0)) fail("diameter", m.diameter, ">= 0 m (0 for a wall material)");
}

std::vector<Material> load_materials(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << path << ": TOML parse error: " << e.description() << " at line " << e.source().begin.line;
    throw std::runtime_error(s.str());
  }
  const toml::array* arr = root["material"].as_array();
  if (!arr || arr->empty()) throw std::runtime_error(path + ": expected one or more [[material]] tables");
  std::vector<Material> out;
  const char* numeric_keys[] = {"density", "young", "poisson", "restitution", "friction", "rolling_friction", "diameter"};
  for (std::size_t k = 0; k < arr->size(); ++k) {
    const std::string where = path + ": [[material]] #" + std::to_string(k + 1);
    const toml::table* t = (*arr)[k].as_table();
    if (!t) throw std::runtime_error(where + ": not a table");
    for (auto&& [key, val] : *t) {
      bool known = key.str() == "name";
      for (const char* nk : numeric_keys) known = known || key.str() == nk;
      if (!known)
        throw std::runtime_error(where + ": unknown key '" + std::string(key.str()) +
                                 "' (accepted: name, density, young, poisson, restitution, friction, "
                                 "rolling_friction, diameter)");
    }
    Material m;
    auto name = (*t)["name"].value<std::string>();
    if (!name) throw std::runtime_error(where + ": key 'name' missing or not a string");
    m.name = *name;
    double* fields[] = {&m.density, &m.young, &m.poisson, &m.restitution, &m.friction, &m.rolling_friction, &m.diameter};
    for (int f = 0; f < 7; ++f) {
      const toml::node* node = t->get(numeric_keys[f]);
      if (!node) {
        if (f == 6) continue;  // diameter optional (walls)
        throw std::runtime_error(where + " ('" + m.name + "'): key '" + numeric_keys[f] + "' missing");
      }
      auto v = node->value<double>();  // accepts integers too
      if (!v) {
        std::ostringstream s;
        s << where << " ('" << m.name << "'): key '" << numeric_keys[f] << "' = ";
        if (auto str = node->value<std::string>()) s << '"' << *str << '"';
        else s << "(a " << node->type() << ")";
        s << " is not a number";
        throw std::runtime_error(s.str());
      }
      *fields[f] = *v;
    }
    validate_material(m, path);
    out.push_back(m);
  }
  return out;
}

std::size_t material_index(const std::vector<Material>& mats, const std::string& name) {
  for (std::size_t i = 0; i < mats.size(); ++i)
    if (mats[i].name == name) return i;
  std::string known;
  for (auto& m : mats) known += (known.empty() ? "" : ", ") + m.name;
  throw std::out_of_range("unknown material '" + name + "' (known: " + known + ")");
}

static void set_damping(PairProperties& p) {
  p.beta = restitution_beta(p.restitution);
  const double c = -2.0 * std::sqrt(5.0 / 6.0) * p.beta;
  p.gn_coef = c * std::sqrt(2.0 * p.y_eff);
  p.gt_coef = c * std::sqrt(8.0 * p.g_eff);
}

PairProperties combine(const Material& a, const Material& b, double young_scale) {
  const double ya = a.young * young_scale, yb = b.young * young_scale;
  PairProperties p;
  p.y_eff = 1.0 / ((1.0 - a.poisson * a.poisson) / ya + (1.0 - b.poisson * b.poisson) / yb);
  p.energy_share = (1.0 - a.poisson * a.poisson) / ya * p.y_eff;
  p.g_eff = 1.0 / (2.0 * (2.0 - a.poisson) * (1.0 + a.poisson) / ya + 2.0 * (2.0 - b.poisson) * (1.0 + b.poisson) / yb);
  p.restitution = 0.5 * (a.restitution + b.restitution);
  p.friction = 0.5 * (a.friction + b.friction);
  p.rolling_friction = 0.5 * (a.rolling_friction + b.rolling_friction);
  set_damping(p);
  return p;
}

PairTable::PairTable(const std::vector<Material>& mats, double young_scale) : n_(static_cast<int>(mats.size())) {
  if (!(young_scale > 0.0)) throw std::invalid_argument("young_scale must be > 0, got " + std::to_string(young_scale));
  table_.resize(static_cast<std::size_t>(n_) * n_);
  for (int a = 0; a < n_; ++a)
    for (int b = 0; b < n_; ++b) table_[a * n_ + b] = combine(mats[a], mats[b], young_scale);
}

void PairTable::set(int a, int b, double restitution, double friction, double rolling_friction) {
  if (a < 0 || b < 0 || a >= n_ || b >= n_) throw std::out_of_range("PairTable::set: material id out of range");
  if (!(restitution > 0.0 && restitution <= 1.0))
    throw std::invalid_argument("pair restitution = " + std::to_string(restitution) + " (accepted: 0 < e <= 1)");
  if (!(friction >= 0.0 && rolling_friction >= 0.0)) throw std::invalid_argument("pair friction must be >= 0");
  for (auto [p, q] : {std::pair{a, b}, std::pair{b, a}}) {
    PairProperties& pp = table_[p * n_ + q];
    pp.restitution = restitution;
    pp.friction = friction;
    pp.rolling_friction = rolling_friction;
    set_damping(pp);
  }
}

}  // namespace dem
