#pragma once
// Partially saturated cells: the collision of Noble & Torczynski (1998), several contributions per
// cell after Owen, Leonardi & Feng (2011, eq. 28-33), over generic per-cell solid moments
// (lbm/psm/solid_coverage.hpp). DESIGN 7.1.
//
// Per covered cell, with the cell's own tau (from the same relaxation provider as the plain core,
// so rheology and LES apply), B = E (default) or B = E x/((1 - E) + x), x = tau - 1/2 (NT), B_s = B eps_s/E:
//   f_i <- f_i + (1 - B) [Omega^fluid_i + S_i] + sum_s B_s Omega^s_i,
//   Omega^s_i = f_ibar - f_ibar^eq(rho, u) + f_i^eq(rho, u_s) - f_i          (NT 1998, eq. 9)
// where Omega^fluid + S is the scene's collision (BGK/TRT with Guo forcing S_i) and u the
// Guo-shifted velocity u = (j + F/2)/rho. Because f^eq is quadratic in u_s,
//   sum_s B_s f_i^eq(rho, u_s) = w_i [B drho + rho (3 c.BU + 4.5 c c : BUU - 1.5 tr BUU)]
// needs only the moments BU = (B/E) EU, BUU = (B/E) EUU.
//
// Body force: every cell, covered or not, receives the full force F of the provider (the fluid that
// fills the particle is in hydrostatic balance like any other: no spurious flux through particles),
// and the force F eps_s on the fluid displaced by contribution s is handed to s (buoyancy: with
// gravity, -rho_f V g). A (1 - E)-weighted force instead leaves the interior fluid's pressure
// gradient unbalanced; the solid term then resets its momentum every step, but the pulled
// populations carry a steady mass flux ~ rho g/2 up through the particle that returns around it
// and drags it down: -5 to -7% on buoyancy at d = 8-12 (measured; docs/psm.md).
// Momentum: sum_i c_i Omega^s_i = rho u_s - rho u + F (with rho u = j + F/2), and the Guo source,
// weighted by (1 - B) like the fluid collision, gives (1 - B) F; so the cell's momentum changes by
//   F + sum_s B_s rho (u_s - u)
// in the collision: exactly F plus what the solid contributions give. The fluid gives contribution
// s the momentum sum_cells B_s rho (u - u_s) = eps_s (m - q u_s), with the kernel's outputs
// q = (B/E) rho, m = (B/E) rho u; the coupling adds -eps_s F (fb per slot). Fluid + particles then
// receive sum_cells (1 - E) F from the body force, as if it acted on the real fluid only.
// Mass: sum_i Omega^s_i = 0, sum_i S_i = 0.
#include <cstddef>

#include <omp.h>

#include "lbm/d3q19.hpp"
#include "lbm/equilibrium.hpp"
#include "lbm/grid.hpp"
#include "lbm/populations.hpp"
#include "lbm/psm/solid_coverage.hpp"

namespace lbm::psm {

// Solid moments of one cell (lattice units), as the kernel needs them.
template <class T>
struct CellSolid {
  T E;       // total solid fraction, <= 1
  T EU[3];   // sum eps_s u_s
  T EUU[6];  // sum eps_s u_s u_s: xx, yy, zz, xy, xz, yz
};

// The PSM collision of one cell, callable from any kernel (the plain core's PSM pass, and the
// free-surface kernel). `s` holds the pulled (pre-collision) shifted populations, `seq` the shifted
// equilibrium at (rho, u), `F` the cell's body-force density, `omega` = 1/tau+ of this cell.
// Writes the post-collision populations to `out` and returns beta = B/E (0 when E = 0).
template <class T, class Col>
inline T collide_cell(const T* s, const T* seq, T drho, T rho, const T* u, const T* F, T omega, const Col& col,
                      const CellSolid<T>& sol, T* out, bool nt_weighting = false) {
  using namespace d3q19;
  T sf[Q];
#pragma GCC unroll 19
  for (int i = 0; i < Q; ++i) sf[i] = s[i];
  col.collide(sf, seq, omega, u, F);  // fluid part: Omega^fluid + S
  const T x = T(1) / omega - T(0.5);
  const T B = nt_weighting ? sol.E * x / ((T(1) - sol.E) + x) : sol.E;  // see Weighting (solid_coverage.hpp)
  const T beta = sol.E > T(0) ? B / sol.E : T(0);
  const T bu[3] = {beta * sol.EU[0], beta * sol.EU[1], beta * sol.EU[2]};
  const T buu[6] = {beta * sol.EUU[0], beta * sol.EUU[1], beta * sol.EUU[2],
                    beta * sol.EUU[3], beta * sol.EUU[4], beta * sol.EUU[5]};
  const T tr = T(1.5) * (buu[0] + buu[1] + buu[2]);
  const T keep = T(1) - B;
  // rest population: c = 0, opposite of itself
  out[0] = s[0] + keep * (sf[0] - s[0]) + (B * (-seq[0]) + T(w[0]) * (B * drho - rho * tr));
#pragma GCC unroll 9
  for (int i = 1; i <= 9; ++i) {
    const int o = i + 9;
    const T cx = T(c[i][0]), cy = T(c[i][1]), cz = T(c[i][2]);
    const T cbu = cx * bu[0] + cy * bu[1] + cz * bu[2];
    const T ccbuu = cx * cx * buu[0] + cy * cy * buu[1] + cz * cz * buu[2] +
                    T(2) * (cx * cy * buu[3] + cx * cz * buu[4] + cy * cz * buu[5]);
    const T even = T(w[i]) * (B * drho + rho * (T(4.5) * ccbuu - tr));
    const T odd = T(w[i]) * rho * T(3) * cbu;
    // sum_s B_s Omega^s_i in shifted form: B (s_ibar - s_i - seq_ibar) + sum_s B_s seq_i(u_s)
    const T osi = B * (s[o] - s[i] - seq[o]) + (even + odd);
    const T oso = B * (s[i] - s[o] - seq[i]) + (even - odd);
    out[i] = s[i] + keep * (sf[i] - s[i]) + osi;
    out[o] = s[o] + keep * (sf[o] - s[o]) + oso;
  }
  return beta;
}

// The pull stream-collide over the covered spans: same streaming, moments, force, relaxation and
// collision policies as lbm::stream_collide, plus the solid term. Writes q, m per slot.
template <class T, class Collision, class Relax, class Force>
void stream_collide_psm(const Grid& g, const Populations<T>& src, Populations<T>& dst, SolidCoverage& cov,
                        const Collision& col, const Relax& relax, const Force& force) {
  using namespace d3q19;
  const std::size_t nspans = cov.covered.size();
  if (nspans == 0) return;
  const CoveredSpan* spans = cov.covered.data();
  const double* E = cov.E.data();
  const double* EU[3] = {cov.EU[0].data(), cov.EU[1].data(), cov.EU[2].data()};
  const double* EUU[6];
  for (int a = 0; a < 6; ++a) EUU[a] = cov.EUU[a].data();
  double* q = cov.q.data();
  double* m[3] = {cov.m[0].data(), cov.m[1].data(), cov.m[2].data()};
  double* fb[3] = {cov.fb[0].data(), cov.fb[1].data(), cov.fb[2].data()};
  const bool nt_weighting = cov.weighting == Weighting::noble_torczynski;
#pragma omp parallel if (cov.slots > 2048)
  {
    const bool nt = nt_weighting;
    // thread-private copies (as in lbm::stream_collide: lets the compiler keep them in registers)
    const Collision col_t = col;
    const Relax relax_t = relax;
    const Force force_t = force;
    std::ptrdiff_t pull[Q];
    const T* in[Q];
    T* out[Q];
    for (int i = 0; i < Q; ++i) {
      pull[i] = -g.offset(c[i][0], c[i][1], c[i][2]);
      in[i] = src[i];
      out[i] = dst[i];
    }
#pragma omp for schedule(static)
    for (std::size_t sp = 0; sp < nspans; ++sp) {
      const std::size_t base = spans[sp].start;
      const std::size_t n = spans[sp].length;
      const std::size_t slot0 = spans[sp].slot;
      const T* row_in[Q];
      T* row_out[Q];
      for (int i = 0; i < Q; ++i) {
        row_in[i] = in[i] + (std::ptrdiff_t(base) + pull[i]);
        row_out[i] = out[i] + base;
      }
      const double* rE = E + slot0;
      const double* rEU[3] = {EU[0] + slot0, EU[1] + slot0, EU[2] + slot0};
      const double* rEUU[6];
      for (int a = 0; a < 6; ++a) rEUU[a] = EUU[a] + slot0;
      double* rq = q + slot0;
      double* rm[3] = {m[0] + slot0, m[1] + slot0, m[2] + slot0};
      double* rfb[3] = {fb[0] + slot0, fb[1] + slot0, fb[2] + slot0};
#pragma GCC ivdep
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t cell = base + k;
        T s[Q], seq[Q], j[3], u[3], F[3], drho, post[Q];
#pragma GCC unroll 19
        for (int i = 0; i < Q; ++i) s[i] = row_in[i][k];
        moments(s, drho, j);
        const T rho = T(1) + drho;
        CellSolid<T> sol;
        sol.E = T(rE[k]);
        for (int a = 0; a < 3; ++a) sol.EU[a] = T(rEU[a][k]);
        for (int a = 0; a < 6; ++a) sol.EUU[a] = T(rEUU[a][k]);
        force_t(cell, rho, F);
        const T inv_rho = T(1) / rho;
        u[0] = (j[0] + T(0.5) * F[0]) * inv_rho;
        u[1] = (j[1] + T(0.5) * F[1]) * inv_rho;
        u[2] = (j[2] + T(0.5) * F[2]) * inv_rho;
        equilibrium_shifted(drho, rho, u, seq);
        const T omega = relax_t(cell, s, seq, rho, u, F);
        const T beta = collide_cell(s, seq, drho, rho, u, F, omega, col_t, sol, post, nt);
#pragma GCC unroll 19
        for (int i = 0; i < Q; ++i) row_out[i][k] = post[i];
        rq[k] = double(beta * rho);
        rm[0][k] = double(beta * rho * u[0]);
        rm[1][k] = double(beta * rho * u[1]);
        rm[2][k] = double(beta * rho * u[2]);
        rfb[0][k] = double(F[0]);
        rfb[1][k] = double(F[1]);
        rfb[2][k] = double(F[2]);
      }
    }
  }
}

}  // namespace lbm::psm
