#pragma once
// Materials (per particle type or wall) and the effective properties of a material pair
// (DESIGN section 6; LIGGGHTS hertz/history conventions).
#include <string>
#include <vector>

namespace dem {

// One solid material, SI units. `diameter` is the nominal particle diameter of this type
// (0 for a wall material); Table 1 of the seed paper is the default data
// (data/materials/table1.toml).
struct Material {
  std::string name;
  double density = 0.0;           // kg/m^3
  double young = 0.0;             // Young's modulus Y [Pa]
  double poisson = 0.0;           // Poisson's ratio nu [-]
  double restitution = 0.0;       // normal coefficient of restitution e in (0, 1]
  double friction = 0.0;          // Coulomb friction mu [-]
  double rolling_friction = 0.0;  // rolling friction mu_r [-]
  double diameter = 0.0;          // nominal diameter [m] (0: not a particle type)
};

// Reads materials from a TOML file with one [[material]] table per material, keys as the
// Material fields. Throws std::runtime_error naming file, entry, key and offending value.
std::vector<Material> load_materials(const std::string& path);

// Checks ranges of one material (positive density/Young, -1 < nu < 0.5, 0 < e <= 1, mu >= 0 ...);
// throws std::invalid_argument naming `where`, the key and the value.
void validate_material(const Material& m, const std::string& where);

// Looks a material up by name; throws std::out_of_range listing the known names.
std::size_t material_index(const std::vector<Material>& mats, const std::string& name);

// Effective properties of a material pair, everything a contact needs that does not depend on
// the particle sizes or the overlap.
struct PairProperties {
  double y_eff = 0.0;        // 1/Y* = (1-nu1^2)/Y1 + (1-nu2^2)/Y2
  double g_eff = 0.0;        // 1/G* = 2(2-nu1)(1+nu1)/Y1 + 2(2-nu2)(1+nu2)/Y2
  double restitution = 0.0;  // e of the pair
  double beta = 0.0;         // ln e / sqrt(ln^2 e + pi^2)  (<= 0)
  double friction = 0.0;
  double rolling_friction = 0.0;
  // Damping prefactors: gamma_n = gn_coef * sqrt(m* sqrt(R* dn)), gamma_t = gt_coef * (same),
  // i.e. gn_coef = -2 sqrt(5/6) beta sqrt(2 Y*), gt_coef = -2 sqrt(5/6) beta sqrt(8 G*).
  double gn_coef = 0.0;
  double gt_coef = 0.0;
  // The share of a collision's energy stored in the first body (a) of the pair at the peak:
  // (1-nu_a^2)/Y_a Y*, the elastic compliances in series (Hertz: each body's approach is its
  // compliance's share of the total; the energy follows the same split). 1/2 for like materials,
  // -> 1 against a much stiffer wall (impact_energy breakage, dem/breakage.hpp)
  double energy_share = 0.5;
};

// Combines two materials; `young_scale` multiplies both Young's moduli (the scene's documented
// accuracy-for-time trade; 1 keeps Table 1's values). Pair e, mu, mu_r default to the arithmetic
// mean of the two materials' values (identical materials: that value); override per pair with
// PairTable::set.
PairProperties combine(const Material& a, const Material& b, double young_scale = 1.0);

// Dense symmetric table of pair properties over material ids 0..n-1.
class PairTable {
 public:
  PairTable() = default;
  PairTable(const std::vector<Material>& mats, double young_scale = 1.0);
  const PairProperties& operator()(int a, int b) const { return table_[a * n_ + b]; }
  // Overrides e, mu, mu_r of one pair (both orders); recomputes beta and the damping prefactors.
  void set(int a, int b, double restitution, double friction, double rolling_friction);
  int size() const { return n_; }
  const PairProperties* data() const { return table_.data(); }

 private:
  int n_ = 0;
  std::vector<PairProperties> table_;
};

// beta(e) of LIGGGHTS hertz/history (Tsuji et al. 1992 damping): ln e / sqrt(ln^2 e + pi^2).
double restitution_beta(double e);

}  // namespace dem
