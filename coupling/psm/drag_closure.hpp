#pragma once
// Drag of spheres the lattice does not resolve (docs/psm.md, "unresolved spheres").
//
// Why: with B = E the partially saturated cells relax the fluid of a covered cell to the solid's
// velocity at a rate of about E per time step. Where the spheres are resolved (d >= 8 cells) the
// pore flow between them is too and the drag converges (Zick & Homsy within 2-9%). Where they are a
// few cells across and packed, the pores are a cell or less: the drag is then that relaxation, a
// grey-cell resistance rho E / dt, which grows as the time step shrinks and has nothing to do with
// the viscosity or the grain size. Measured (tests/psm/test_packed_bed.cpp): a bed of d = 2.4-cell
// spheres at the slope case's lattice lets water through at 1-3% of Ergun's seepage velocity, in
// proportion to dt.
//
// The closure: each such sphere's weight in the solid term becomes B_s = k eps_s with
//   k = min(1, beta dt / (rho_f V_p)),   F = beta (u - v_p)   (the force the sphere takes),
// so the fluid and the sphere exchange the momentum a drag law gives, whatever dt. u is the lattice
// velocity over the sphere's cells. The lattice liquid fills the grains' volume (the water's
// volume plus the solids': coupling/water_volume.hpp), so u is the mixture's volume flux there, and
// u - v_p = eps (u_f - v_p) is the superficial slip of the two-fluid equations. The drag is Di
// Felice's (1994) as Zhou et al. (2010, their Table 3, model A) write it,
//   F_d = (pi/8) C_d rho_f d^2 |s| s eps^(-chi),  s = eps (u_f - v_p) = u - v_p,
//   C_d = (0.63 + 4.8 / sqrt(Re))^2,  Re = rho_f d |s| / mu_f,
//   chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2),
// divided by eps: in model A the fluid's pressure gradient adds phi/eps of the drag to the solid
// load (in a bed at rest, the drag per volume n F_d = eps G and the grains carry n F_d / eps = G),
// and the lattice liquid, filling the whole volume, carries G per unit volume with the drag alone.
// The buoyancy -rho_f V g stays the grain's in full (the solid term's -eps_s F, handed back with
// the weight 1 - k: psm_coupler.hpp), and the liquid in the grains' volume keeps its weight, so
// the mixture weighs what water and grains weigh.
#include <algorithm>
#include <cmath>

namespace coupling::psm {

enum class DragModel {
  resolved,   // B = E for every sphere (the partially saturated cells' own drag)
  di_felice,  // Di Felice's drag for the spheres below resolved_diameter cells
};

struct DragClosure {
  DragModel model = DragModel::resolved;
  double resolved_diameter = 8.0;  // cells: spheres at least this large keep B = E (d = 8: Zick & Homsy
                                   // within -2 / -9% at phi 0.064 / 0.216, tests/psm/test_drag.cpp)
  double min_porosity = 0.3;       // the voidage the law is evaluated at, at least (eps^-chi: 86 at 0.3)
  double voidage_width = 3.0;      // the box the voidage is taken over, in diameters (voidage_field.hpp)
  double kernel_width = 1.0;       // side of the cube a sphere's volume is spread over, in diameters (at least 2 cells)
  bool active() const { return model != DragModel::resolved; }
};

// Di Felice's drag coefficient beta [kg/s] of one sphere, F_d = beta s, for a superficial slip |s|
// [m/s], voidage eps, fluid density rho [kg/m^3] and viscosity mu [Pa s]. Finite as |s| -> 0
// (C_d |s| -> 23.04 mu / (rho d): beta -> 2.88 pi mu d eps^-3.7, Stokes within 4%).
inline double di_felice_beta(double d, double slip, double eps, double rho, double mu) {
  const double Re = std::max(rho * d * slip / mu, 1e-9);
  const double sr = std::sqrt(Re);
  // (pi/8) C_d rho d^2 |s| with C_d |s| = (0.63 + 4.8/sqrt(Re))^2 |s| expanded so |s| -> 0 stays finite
  const double cds = 0.3969 * slip + 6.048 * slip / sr + 23.04 * mu / (rho * d);
  const double lr = 1.5 - std::log10(Re);
  const double chi = 3.7 - 0.65 * std::exp(-0.5 * lr * lr);
  return 0.125 * 3.14159265358979323846 * rho * d * d * cds * std::pow(eps, -chi);
}

// The sphere's weight k in the solid term: the exchange rate beta / eps of the lattice (see above)
// over one time step dt against the mass rho V of the liquid it covers, at most 1 (B = E).
inline double closure_weight(double beta, double eps, double dt, double rho, double volume) {
  return std::min(1.0, beta / eps * dt / (rho * volume));
}

}  // namespace coupling::psm
