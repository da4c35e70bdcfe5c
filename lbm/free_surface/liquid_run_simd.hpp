#pragma once
// Register (simd::Vec) update of bulk liquid cells of the free surface (lbm/free_surface/
// free_surface_solver.hpp, step 1 for liquid cells none of whose links can end in a wall).
// The same update as the solver's scalar liquid run, on simd::Vec<T>::width consecutive cells at
// once: pull streaming, the mass exchange dm = sum_i f_i(x - c_i) - f_ibar(x) (Koerner eq. 7-9, a
// liquid cell exchanges in full with every non-gas neighbour; no liquid cell touches gas) summed
// link by link in double, then moments, Guo-forced equilibrium with gravity, the relaxation
// provider's rate and the BGK/TRT collision (lbm/collision.hpp), and the stores of the populations,
// rho and u. Only for providers with a register form (lbm/relaxation.hpp, has_register_form).
// Liquid cells next to walls take the same update with the walls' links bounced back, lane by lane.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "lbm/d3q19.hpp"
#include "lbm/equilibrium.hpp"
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
// discarded; flags must be readable a register's width past the last cell); mass, population and
// field stores touch the n cells only. walls: links from wall
// cells (flags & wall_bit) are bounced back (half-way) and carry no mass. stream: the populations
// of a whole register go out with non-temporal stores (out[i] + cell aligned to simd::bytes).
template <bool walls, bool stream, class T, class Col, class Relax>
[[gnu::flatten]] inline void liquid_register(const T* const* in, T* const* out, const std::ptrdiff_t* off, std::size_t cell,
                                             int n, const std::uint8_t* flags, std::uint8_t wall_bit, double* mass,
                                             T* rho_out, T* const* u_out, const T* grav, const Col& col, const Relax& relax) {
  using namespace d3q19;
  using V = simd::Vec<T>;
  constexpr int W = V::width;
  V s[Q], seq[Q], j[3], u[3], F[3], drho;
  simd::WideSum<T> dm;
  s[0] = V::load(in[0] + cell);
  for_q<Q>([&](auto i) __attribute__((always_inline)) {
    if constexpr (i > 0) {
      const V fin = V::load(in[i] + (cell - off[i]));
      const V fo = V::load(in[opp[i]] + cell);
      if constexpr (walls) {
        const V open = simd::lanes_without<T>(flags + (cell - off[i]), wall_bit);  // 1: non-wall source, 0: wall
        s[i] = select(open, fin, fo);
        dm.add_difference(if_positive(open, fin), if_positive(open, fo));
      } else {
        s[i] = fin;
        dm.add_difference(fin, fo);
      }
    }
  });
  dm.add_to(mass + cell, n);
  moments(s, drho, j);
  const V rho = V(1) + drho;
  for (int d = 0; d < 3; ++d) F[d] = rho * V(grav[d]);
  const V inv_rho = V(1) / rho;
  for (int d = 0; d < 3; ++d) u[d] = (j[d] + V(0.5) * F[d]) * inv_rho;
  equilibrium_shifted(drho, rho, u, seq);
  const V omega = relax(cell, s, seq, rho, u, F);
  col.collide(s, seq, omega, u, F);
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
