#pragma once
// Register (simd::Vec) update of runs of interface cells of the free surface (lbm/free_surface/
// free_surface_solver.hpp, step 1), double populations: the scalar general path of the solver's
// kernel on simd::Vec<double>::width consecutive interface cells at once, lane by lane the same
// arithmetic in the same order:
//   (1a) mass exchange over every link (Koerner et al. 2005, eq. 7-9): weight 1 from a liquid
//        neighbour, (eps_x + eps_n)/2 from an interface one, nothing over gas and wall links;
//   (1b) gas-side reconstruction (Koerner eq. 10) f_i = f_i^eq(rho_G,i, u) + f_ibar^eq(rho_G,i, u)
//        - f_ibar with the cell's velocity of the previous step, for links from gas and, with the
//        normal rule, links arriving against the normal n = -grad eps; rho_G,i is the gas density at
//        the link midpoint, extrapolated hydrostatically from the surface inside the cell along its
//        normal (datum); with stress_at_surface the links from gas take the condition at the
//        surface instead (interpolated anti-bounce-back, surface_stress.hpp);
//   (1c) the cell update with gravity as the body force (lbm/cell_update.hpp), the relaxation
//        provider in its register form.
// Only for providers with a register form; the solver takes it for runs of a few cells or more (the
// top layer of a sheet), single cells (the ends of rows) stay on the scalar path. Interface cells
// covered by particles (covered = true, n cells with consecutive slots): the cell update with the
// solid term, its outputs q, m weighted by the fluid share phi = clamp(eps, 0, 1), as the scalar
// general path does.
#include <cstddef>
#include <cstdint>

#include "lbm/cell_update.hpp"
#include "lbm/d3q19.hpp"
#include "lbm/free_surface/cell_flags.hpp"
#include "lbm/free_surface/liquid_run_simd.hpp"
#include "lbm/free_surface/surface_stress.hpp"
#include "lbm/simd.hpp"

namespace lbm::fs {

// What the interface update reads besides the populations (lattice units).
struct InterfaceInputs {
  const std::uint8_t* flags;  // readable a register's width past the last cell
  const double* fill;
  double* mass;
  double* rho;
  double* const* u;            // read: the velocity of the previous step; written: the new one
  const std::ptrdiff_t* axis;  // offsets of +x, +y, +z (normal by central differences)
  double rho_gas;
  const double* gravity;       // lattice units
  bool normal_rule, datum;
  bool stress_at_surface;      // gas links by interpolated anti-bounce-back (surface_stress.hpp)
};

template <bool covered = false, class Col, class Rates, class Force>
[[gnu::flatten]] inline void interface_register(const double* const* in, double* const* out, const std::ptrdiff_t* off,
                                                std::size_t cell, int n, const InterfaceInputs& a, const Col& col,
                                                const Rates& rates, const Force& force,
                                                const CoveredSlots<double>* cs = nullptr) {
  using namespace d3q19;
  using V = simd::Vec<double>;
  const V one(1.0), zero(0.0);
  const V uo[3] = {V::load(a.u[0] + cell), V::load(a.u[1] + cell), V::load(a.u[2] + cell)};
  const V usq = V(1.5) * (uo[0] * uo[0] + uo[1] * uo[1] + uo[2] * uo[2]);
  const V ex = V::load(a.fill + cell);
  // n = -grad eps, walls taking the cell's own fill
  V nrm[3];
  for (int d = 0; d < 3; ++d) {
    const std::size_t lo = cell - a.axis[d], hi = cell + a.axis[d];
    const V el = select(simd::lanes_without<double>(a.flags + lo, kWall), V::load(a.fill + lo), ex);
    const V eh = select(simd::lanes_without<double>(a.flags + hi, kWall), V::load(a.fill + hi), ex);
    nrm[d] = V(0.5) * (el - eh);
  }
  V gs = zero;  // rho_G 3 g.(x - x_s), x_s = x + n/|n| (eps - 1/2)
  V gl[3] = {V(a.gravity[0]), V(a.gravity[1]), V(a.gravity[2])};  // g_n = (g.n) n, or g without a normal
  const V nn = simd::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
  const V e = simd::clamp(ex, zero, one) - V(0.5);
  if (a.datum) {
    const V has = nn - V(1e-9), den = select(has, nn, one);
    V t = zero, gn = zero;
    for (int d = 0; d < 3; ++d) t -= V(3.0 * a.rho_gas * a.gravity[d]) * nrm[d] / den * e;
    for (int d = 0; d < 3; ++d) gn += V(a.gravity[d]) * (nrm[d] / den);
    for (int d = 0; d < 3; ++d) gl[d] = select(has, gn * (nrm[d] / den), gl[d]);
    gs = if_positive(has, t);
  }
  V s[Q];
  V dm = zero;
  s[0] = V::load(in[0] + cell);
  for_q<Q>([&](auto i) __attribute__((always_inline)) {
    if constexpr (i > 0) {
      const std::uint8_t* fn = a.flags + (cell - off[i]);
      const V not_wall = simd::lanes_without<double>(fn, kWall), not_gas = simd::lanes_without<double>(fn, kGas);
      const V from_liquid = one - simd::lanes_without<double>(fn, kLiquid);
      const V fo = V::load(in[opp[i]] + cell), fin = V::load(in[i] + (cell - off[i]));
      const V cu = V(double(c[i][0])) * uo[0] + V(double(c[i][1])) * uo[1] + V(double(c[i][2])) * uo[2];
      const V rg = a.datum ? gs + V(a.rho_gas) * (one - V(1.5) * (V(double(c[i][0])) * gl[0] + V(double(c[i][1])) * gl[1] + V(double(c[i][2])) * gl[2]))
                           : V(a.rho_gas);
      const V rec = V(2 * w[i]) * (rg * (one + V(4.5) * cu * cu - usq) - one) - fo;
      V rec_gas = rec;  // links from gas: at the surface, q link lengths along -c_i (surface_stress.hpp)
      if (a.stress_at_surface) {
        const std::size_t behind = cell + off[i];
        const V cn = V(double(c[i][0])) * nrm[0] + V(double(c[i][1])) * nrm[1] + V(double(c[i][2])) * nrm[2];
        const V q = surface_link_distance(e, cn, nn, one - simd::lanes_without<double>(a.flags + behind, kLiquid));
        const V rq = a.datum ? gs + V(a.rho_gas) * (one - V(3.0) * q * (V(double(c[i][0])) * gl[0] + V(double(c[i][1])) * gl[1] + V(double(c[i][2])) * gl[2]))
                             : V(a.rho_gas);
        const V D = V(w[i]) * (rq * (one + V(4.5) * cu * cu - usq) - one);
        rec_gas = surface_link_population(q, fo, V::load(in[opp[i]] + behind), V::load(in[i] + cell), D);
      }
      const V wgt = select(from_liquid, one, V(0.5) * (ex + V::load(a.fill + (cell - off[i]))));
      dm += wgt * if_positive(not_wall * not_gas, fin - fo);
      V against = zero;  // c_i.n < 0 under the normal rule
      if (a.normal_rule)
        against = if_positive(-(V(double(c[i][0])) * nrm[0] + V(double(c[i][1])) * nrm[1] + V(double(c[i][2])) * nrm[2]), one);
      s[i] = select(not_wall, select(not_gas, select(against, rec, fin), rec_gas), fo);
    }
  });
  (V::load(a.mass + cell) + dm).store_first(a.mass + cell, n);
  const CellMoments<V> cm = [&]() __attribute__((always_inline)) {  // (1c), lbm/cell_update.hpp
    if constexpr (covered) {
      psm::SolidTerm<V> solid = cs->arrays->template load<V>(cs->slot);
      const CellMoments<V> m = update_cell(s, cell, col, rates, force, solid);
      cs->arrays->store_lanes(cs->slot, n, solid.beta, m.rho, m.u, m.F, simd::clamp(ex, zero, one));
      return m;
    } else {
      return update_cell(s, cell, col, rates, force);
    }
  }();
  for_q<Q>([&](auto i) __attribute__((always_inline)) { s[i].store_first(out[i] + cell, n); });
  cm.rho.store_first(a.rho + cell, n);
  for (int d = 0; d < 3; ++d) cm.u[d].store_first(a.u[d] + cell, n);
}

}  // namespace lbm::fs
