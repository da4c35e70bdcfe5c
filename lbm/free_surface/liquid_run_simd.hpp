#pragma once
// Register (simd::Vec) update of bulk liquid cells of the free surface (lbm/free_surface/
// free_surface_solver.hpp, step 1 for liquid cells none of whose links can end in a wall).
// The same update as the solver's scalar liquid run, on simd::Vec<T>::width consecutive cells at
// once: pull streaming, the mass exchange dm = sum_i f_i(x - c_i) - f_ibar(x) (Koerner eq. 7-9, a
// liquid cell exchanges in full with every non-gas neighbour; no liquid cell touches gas), then
// the cell update with gravity as the body force (lbm/cell_update.hpp), and the stores of the
// populations, rho and u. Only for providers with a register form (lbm/relaxation.hpp, has_register_form).
// Liquid cells next to walls take the same update with the walls' links bounced back, lane by lane.
// A liquid cell's mass is its density (Koerner et al. 2005: m = rho for full cells), and its mass
// exchange, the sum over its non-wall links of f_i(x - c_i) - f_ibar(x), is its density change
// drho(t+1) - drho(t): drho(t) = sum_i f_i(x) over its outgoing populations (BGK, TRT, Guo forcing
// and the PSM collision conserve mass; bounced-back links add f_ibar(x) to both sides). So with
// double populations the kernel keeps no separate mass for liquid cells (the solver reads rho
// there), and reads neither the cell's outgoing populations a second time nor a mass array. With
// float populations the stored density is rounded to ~6e-8: liquid cells then hold their mass,
// summed link by link in double (exact in the populations), so that the mass is conserved to double
// precision whatever the storage.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "lbm/cell_update.hpp"
#include "lbm/d3q19.hpp"
#include "lbm/psm/solid_term.hpp"
#include "lbm/simd.hpp"

namespace lbm::fs {

// Whether any of the bytes p[0 .. n) is non-zero, n <= 64 (reads whole 8-byte words).
inline bool any_byte_set(const std::uint8_t* p, int n) {
  std::uint64_t acc = 0;
  for (int k = 0; k < n; k += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + k, 8);
    if (n - k < 8) w &= (std::uint64_t(1) << (8 * (n - k))) - 1;
    acc |= w;
  }
  return acc != 0;
}

// The n <= width cells cell .. cell + n of one liquid run. Loads are whole registers (the lanes past
// n read cells of the same or the next row, or the padding of the population block, and are
// discarded; flags must be readable a register's width past the last cell); population and field
// stores touch the n cells only. walls: links from wall cells (flags & wall_bit) are bounced back
// (half-way). stream: the populations
// of a whole register go out with non-temporal stores (out[i] + cell aligned to simd::bytes).
// Liquid cells covered by particles (covered = true; n cells whose slots are consecutive):
// the cell update with the solid term (lbm/psm/solid_term.hpp), the solid moments read from and
// q = beta rho, m = beta rho u - F written to the coverage's slot arrays from `slot` on, as the
// scalar general path does for a liquid cell (fluid share 1).
template <class T>
inline constexpr bool liquid_holds_mass = !std::is_same_v<T, double>;  // see above

// Covered cells of a register: the coverage's slot arrays and the first lane's slot (consecutive).
template <class T>
struct CoveredSlots {
  const psm::SlotArrays<T>* arrays;
  std::size_t slot;
};

template <bool walls, bool stream, bool covered, class T, class Col, class Rates, class Force>
[[gnu::flatten]] inline void liquid_register(const T* const* in, T* const* out, const std::ptrdiff_t* off, std::size_t cell,
                                             int n, const std::uint8_t* flags, std::uint8_t wall_bit, double* mass,
                                             T* rho_out, T* const* u_out, const Col& col, const Rates& rates,
                                             const Force& force, const CoveredSlots<T>* cs = nullptr) {
  using namespace d3q19;
  using V = simd::Vec<T>;
  constexpr int W = V::width;
  V s[Q];
  simd::WideSum<T> dm;  // float: the link sums of the mass exchange (see above)
  s[0] = V::load(in[0] + cell);
  for_q<Q>([&](auto i) __attribute__((always_inline)) {
    if constexpr (i > 0) {
      const V fin = V::load(in[i] + (cell - off[i]));
      if constexpr (walls) {
        const V fo = V::load(in[opp[i]] + cell);
        const V open = simd::lanes_without<T>(flags + (cell - off[i]), wall_bit);  // 1: non-wall source, 0: wall
        s[i] = select(open, fin, fo);
        if constexpr (liquid_holds_mass<T>) dm.add_difference(if_positive(open, fin), if_positive(open, fo));
      } else {
        s[i] = fin;
        if constexpr (liquid_holds_mass<T>) dm.add_difference(fin, V::load(in[opp[i]] + cell));
      }
    }
  });
  if constexpr (liquid_holds_mass<T>) dm.add_to(mass + cell, n);
  // the cell update (lbm/cell_update.hpp): the PSM collision for covered cells
  const CellMoments<V> cm = [&]() __attribute__((always_inline)) {
    if constexpr (covered) {
      psm::SolidTerm<V> solid = cs->arrays->template load<V>(cs->slot);
      const CellMoments<V> m = update_cell(s, cell, col, rates, force, solid);
      cs->arrays->store_lanes(cs->slot, n, solid.beta, m.rho, m.u, m.F);
      return m;
    } else {
      return update_cell(s, cell, col, rates, force);
    }
  }();
  const V rho = cm.rho;
  const V* u = cm.u;
  if (n == W) {
    for_q<Q>([&](auto i) __attribute__((always_inline)) {
      if constexpr (stream) s[i].stream(out[i] + cell);
      else s[i].store(out[i] + cell);
    });
    rho.store(rho_out + cell);
    for (int d = 0; d < 3; ++d) u[d].store(u_out[d] + cell);
  } else {
    for_q<Q>([&](auto i) __attribute__((always_inline)) { s[i].store_first(out[i] + cell, n); });
    rho.store_first(rho_out + cell, n);
    for (int d = 0; d < 3; ++d) u[d].store_first(u_out[d] + cell, n);
  }
}

}  // namespace lbm::fs
