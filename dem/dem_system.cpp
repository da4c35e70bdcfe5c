#include "dem/dem_system.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dem/contact_laws.hpp"

namespace dem {

System::System(std::vector<Material> materials, std::vector<Wall> walls, Parameters params)
    : mats_(std::move(materials)), walls_(std::move(walls)), prm_(params), pairs_(mats_, params.young_scale) {
  for (std::size_t m = 0; m < mats_.size(); ++m) validate_material(mats_[m], "dem::System");
  for (const Wall& w : walls_)
    if (w.material < 0 || w.material >= static_cast<int>(mats_.size()))
      throw std::invalid_argument("wall '" + w.name + "': material id " + std::to_string(w.material) +
                                  " out of range (0.." + std::to_string(mats_.size() - 1) + ")");
  const auto crit = prm_.breakage.criterion;
  if (crit == BreakageCriterion::impact_energy) {
    if (!(prm_.breakage.f_mat > 0.0) || !(prm_.breakage.xw_min >= 0.0))
      throw std::invalid_argument("breakage: impact_energy needs f_mat > 0 kg/(J m) and xw_min >= 0 J m/kg (got " +
                                  std::to_string(prm_.breakage.f_mat) + ", " + std::to_string(prm_.breakage.xw_min) + ")");
  } else if (crit != BreakageCriterion::none && !(prm_.breakage.crushing_strength > 0.0)) {
    throw std::invalid_argument("breakage: crushing_strength = " + std::to_string(prm_.breakage.crushing_strength) +
                                " (accepted: > 0 Pa when a breakage criterion is on)");
  }
}

std::uint64_t System::add_particle(const ParticleInit& in) {
  if (in.material < 0 || in.material >= static_cast<int>(mats_.size()))
    throw std::invalid_argument("add_particle: material id " + std::to_string(in.material) + " out of range");
  if (!(in.radius > 0.0)) throw std::invalid_argument("add_particle: radius must be > 0");
  const std::uint64_t id = next_id_++;
  const std::size_t k = p_.add(in, mats_[in.material].density, id);
  if (in.breakable) p_.crush_force[k] = crushing_force(prm_.breakage, 2.0 * in.radius, id);
  invalidate();
  return id;
}

void System::invalidate() {
  need_rebuild_ = true;
  forces_valid_ = false;
  checked_dt_ = -1.0;
}

std::int64_t System::slot_of(std::uint64_t id) const {
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (p_.id[i] == id) return static_cast<std::int64_t>(i);
  return -1;
}

TimeStepLimits System::time_step_limits() const {
  std::vector<double> rmin(mats_.size(), 0.0);
  for (std::size_t i = 0; i < p_.size(); ++i) {
    double& r = rmin[p_.material[i]];
    r = (r > 0.0) ? std::min(r, p_.radius[i]) : p_.radius[i];
  }
  std::vector<int> wm;
  for (const Wall& w : walls_) wm.push_back(w.material);
  return dem::time_step_limits(mats_, rmin, wm, prm_.young_scale, prm_.time_step);
}

double System::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    e += 0.5 * (p_.mass[i] * norm2(p_.v[i]) + p_.inertia[i] * norm2(p_.omega[i]));
  return e;
}

double System::solid_volume() const {
  double s = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) s += p_.volume(i);
  return s;
}

std::vector<BreakageEvent> System::take_breakage_events() {
  std::vector<BreakageEvent> out;
  out.swap(events_);
  return out;
}

void System::rebuild() {
  if (prm_.skin > 0.0) {
    skin_ = prm_.skin;
  } else {
    double rmax = 0.0;
    for (double r : p_.radius) rmax = std::max(rmax, r);
    skin_ = 0.2 * rmax;
  }
  const bool sort = prm_.sort_every > 0 && nl_.builds > 0 && nl_.builds % prm_.sort_every == 0;
  nl_.build(p_, walls_, skin_, sort, perm_, threads_for(p_.size()));
  need_rebuild_ = false;
  stats_.neighbor_builds = nl_.builds;
  stats_.pair_entries = nl_.pairs.entries();
}

void System::begin_step(double dt) {
  if (prm_.check_time_step && dt != checked_dt_) {
    check_time_step(dt, time_step_limits(), prm_.time_step);
    checked_dt_ = dt;
  }
  if (need_rebuild_) rebuild();
  if (!forces_valid_) compute_forces(0.0);  // forces at t without advancing contact histories
}

// After the drift: forces at t + dt, then breakage.
void System::finish_step(double dt) {
  t_ += dt;
  compute_forces(dt);
  apply_breakage();
  ++stats_.steps;
}

double System::kick_drift(double kick, double drift) {
  const std::int64_t n = static_cast<std::int64_t>(p_.size());
  Vec3* __restrict x = p_.x.data();
  Vec3* __restrict v = p_.v.data();
  Vec3* __restrict w = p_.omega.data();
  const Vec3* __restrict f = p_.force.data();
  const Vec3* __restrict tq = p_.torque.data();
  const Vec3* __restrict fe = p_.ext_force.data();
  const Vec3* __restrict te = p_.ext_torque.data();
  const double* __restrict im = p_.inv_mass.data();
  const double* __restrict ii = p_.inv_inertia.data();
  const std::vector<Vec3>& xb = nl_.positions_at_build();
  if (static_cast<std::int64_t>(xb.size()) != n) need_rebuild_ = true;
  const Vec3* __restrict x0 = xb.data();
  const bool track = !need_rebuild_;
  double dmax = 0.0;
  // velocity Verlet for spheres (isotropic inertia: no orientation needed); the external force
  // (e.g. fluid) is added here, so a value set between steps acts from the next kick on
  const int nt = threads_for(p_.size());
#pragma omp parallel for schedule(static) reduction(max : dmax) num_threads(nt)
  for (std::int64_t i = 0; i < n; ++i) {
    v[i] += (kick * im[i]) * (f[i] + fe[i]);
    w[i] += (kick * ii[i]) * (tq[i] + te[i]);
    if (drift != 0.0) {
      x[i] += drift * v[i];
      if (track) dmax = std::max(dmax, norm2(x[i] - x0[i]));
    }
  }
  return track ? dmax : 1e300;
}

void System::step(double dt) { advance(1, dt); }

int System::threads_for(std::size_t n) const {
  const std::size_t per = static_cast<std::size_t>(std::max(1, prm_.min_particles_per_thread));
  return static_cast<int>(std::clamp<std::size_t>(n / per, 1, static_cast<std::size_t>(omp_get_max_threads())));
}

// Velocity Verlet. Inside one call the closing half kick of a step and the opening half kick of
// the next are fused into one pass (same forces, same external force): one loop over the
// particles per step besides the force evaluation.
void System::advance(int n_steps, double dt) {
  if (n_steps <= 0) return;
  begin_step(dt);
  const double h = 0.5 * dt;
  for (int s = 0; s < n_steps; ++s) {
    const double d2 = kick_drift(s == 0 ? h : dt, dt);
    if (d2 > 0.25 * skin_ * skin_) rebuild();
    finish_step(dt);
  }
  kick_drift(h, 0.0);
}

void System::compute_forces(double dt) {
  const auto crit = prm_.breakage.criterion;
  const int k = crit == BreakageCriterion::impact_force ? 1 : crit == BreakageCriterion::impact_energy ? 2 : 0;
  auto run = [&]<RollingModel R>() {
    if (k == 1) compute_forces_impl<R, 1>(dt);
    else if (k == 2) compute_forces_impl<R, 2>(dt);
    else compute_forces_impl<R, 0>(dt);
  };
  switch (prm_.rolling) {
    case RollingModel::none: run.template operator()<RollingModel::none>(); break;
    case RollingModel::epsd2: run.template operator()<RollingModel::epsd2>(); break;
    case RollingModel::cdt: run.template operator()<RollingModel::cdt>(); break;
  }
  forces_valid_ = true;
}

// Force evaluation. Rows (particles) are split into one contiguous block per thread, balanced
// by work. A thread owns the force/torque of its block. The sums follow the serial loop's order
// (rows ascending, each pair's reaction on j > i at row i, a particle's own sum at its row), so
// they have the same bits on any number of threads:
//  - a particle that no row of an earlier block touches takes its reactions and its own sum
//    directly, as the serial loop does;
//  - reactions on a particle of a later block go to the thread's spill list, and the particles
//    they reach ("shared": marked when the lists or the blocks change) have all their terms kept
//    in the thread's replay list, in row order. After a barrier, each thread adds to its shared
//    particles first the spills of the threads before (the rows before its block, in row order),
//    then its replay list.
// Wall loads are summed after the region over the threads' contact lists in row order. No races,
// no atomics. (dem_system.cpp is compiled without floating-point contraction, CMakeLists.txt: a
// reaction spelled in two branches, direct and spilled, then rounds alike.)
template <RollingModel R, int K>
void System::compute_forces_impl(double dt) {
  const std::int64_t n = static_cast<std::int64_t>(p_.size());
  const int nthreads = threads_for(p_.size());
  const int nw = static_cast<int>(walls_.size());
  spill_.resize(nthreads);
  replay_.resize(nthreads);
  wall_hits_.resize(nthreads);
  contacts_thread_.assign(nthreads, 0);
  wall_on_.resize(nw);
  for (int k = 0; k < nw; ++k) wall_on_[k] = walls_[k].active_at(t_) ? 1 : 0;
  const std::uint8_t* wall_on = wall_on_.data();

  // block boundaries: cost(i) = pair entries + wall entries + 2 per particle before row i
  const ContactList& PL = nl_.pairs;
  const ContactList& WL = nl_.wall_contacts;
  block_prev_ = block_;  // (copy into kept capacity: no allocation after warm-up)
  block_.assign(nthreads + 1, n);
  std::int64_t* bnd = block_.data();
  bnd[0] = 0;
  {
    auto cost = [&](std::int64_t i) {
      return static_cast<double>(PL.offset[i]) + WL.offset[i] + 2.0 * static_cast<double>(i);
    };
    const double total = cost(n);
    std::int64_t i = 0;
    for (int t = 1; t < nthreads; ++t) {
      const double target = total * t / nthreads;
      while (i < n && cost(i) < target) ++i;
      bnd[t] = i;
    }
  }

  // shared particles: reached by a pair of a row in an earlier block (fixed while the lists and
  // the blocks are: recomputed after a rebuild, a compaction or a new split)
  if (block_ != block_prev_ || shared_builds_ != nl_.builds || shared_.size() != static_cast<std::size_t>(n)) {
    shared_.assign(static_cast<std::size_t>(n), 0);
    for (int t = 0; t + 1 < nthreads; ++t)
      for (std::int64_t i = bnd[t]; i < bnd[t + 1]; ++i)
        for (std::uint32_t e = PL.offset[i]; e < PL.offset[i + 1]; ++e)
          if (PL.other[e] >= bnd[t + 1]) shared_[PL.other[e]] = 1;
    shared_builds_ = nl_.builds;
  }
  const std::uint8_t* __restrict shared = shared_.data();
  const Vec3* __restrict x = p_.x.data();
  const Vec3* __restrict v = p_.v.data();
  const Vec3* __restrict om = p_.omega.data();
  const double* __restrict rad = p_.radius.data();
  const double* __restrict mass = p_.mass.data();
  const int* __restrict mat = p_.material.data();
  Vec3* __restrict F = p_.force.data();
  Vec3* __restrict TQ = p_.torque.data();
  double* __restrict FNM = p_.fn_max.data();
  const std::uint32_t* __restrict poff = PL.offset.data();
  const std::int32_t* __restrict pj = PL.other.data();
  Vec3* __restrict pshear = nl_.pairs.shear.data();
  Vec3* __restrict proll = nl_.pairs.roll.data();
  const std::uint32_t* __restrict woff = WL.offset.data();
  const std::int32_t* __restrict wk = WL.other.data();
  Vec3* __restrict wshear = nl_.wall_contacts.shear.data();
  Vec3* __restrict wroll = nl_.wall_contacts.roll.data();
  const PairProperties* __restrict pt = pairs_.data();
  const int nm = pairs_.size();
  const Vec3 g = prm_.gravity;
  const Wall* walls = walls_.data();
  const double eta_r2 = 2.0 * prm_.rolling_damping;
  const double stiffness_ratio = prm_.breakage.stiffness_ratio;  // Impact: real / simulated modulus
  const std::uint8_t* __restrict brk = p_.breakable.data();
  // a particle's contacts combine into fn_max: the largest force, or (impact_energy) the sum of
  // the impacts' damage, in the serial loop's order like the forces
  auto join = [](double a, double b) {
    if constexpr (K == 2) return a + b;
    else return std::max(a, b);
  };

#pragma omp parallel num_threads(nthreads)
  {
    const int t = omp_get_thread_num();
    const std::int64_t lo = bnd[t], hi = bnd[t + 1];
    // grown as a local vector and moved back before the barrier (the vectors of spill_ share cache
    // lines: grown in place, both threads would write one line on every push)
    std::vector<Spill> spill = std::move(spill_[t]);
    spill.clear();
    std::vector<WallHit> hits = std::move(wall_hits_[t]);
    hits.clear();
    std::vector<Spill> replay = std::move(replay_[t]);
    replay.clear();
    std::size_t ncontact = 0;
    for (std::int64_t i = lo; i < hi; ++i) {
      F[i] = mass[i] * g;
      TQ[i] = Vec3{};
      FNM[i] = 0.0;
    }
    for (std::int64_t i = lo; i < hi; ++i) {
      const Vec3 xi = x[i], vi = v[i], wi = om[i];
      const double ri = rad[i], mi = mass[i];
      const PairProperties* __restrict row = pt + mat[i] * nm;
      Vec3 fi{}, ti{};
      double fmi = 0.0;
      for (std::uint32_t e = poff[i]; e < poff[i + 1]; ++e) {
        const std::int32_t j = pj[e];
        const Vec3 d = xi - x[j];
        const double r2 = norm2(d);
        const double rj = rad[j];
        const double rs = ri + rj;
        if (r2 >= rs * rs) {
          if (pshear[e].x != 0.0 || pshear[e].y != 0.0 || pshear[e].z != 0.0) pshear[e] = Vec3{};
          if constexpr (R == RollingModel::epsd2) proll[e] = Vec3{};
          continue;
        }
        ++ncontact;
        const double r = std::sqrt(r2);
        const Vec3 nrm = d * (1.0 / r);
        const double dn = rs - r;
        const PairProperties& pp = row[mat[j]];
        const double mj = mass[j];
        const double reff = ri * rj / rs;
        const double meff = mi * mj / (mi + mj);
        const Vec3 vj = v[j], wj = om[j];
        const Vec3 vr = vi - vj;
        const double vn = dot(vr, nrm);
        const NormalContact c = hertz_normal(pp.y_eff, pp.g_eff, pp.gn_coef, pp.gt_coef, reff, meff, dn, vn);
        double fb = c.fn, fbj = c.fn;  // what the breakage check takes from the contact, for i and j (dem/breakage.hpp)
        if constexpr (K == 1) {  // the first step(s) of an impact: the overlap is within two steps of approach
          if (vn < 0.0 && (brk[i] | brk[j]) && dn < -2.0 * vn * dt)
            fbj = fb = std::max(fb, hertz_peak_force(meff, reff, stiffness_ratio * pp.y_eff, -vn));
        } else if constexpr (K == 2) {  // the first step of an impact: no overlap one step before
          fb = fbj = 0.0;
          if (vn < 0.0 && (brk[i] | brk[j]) && dn < -vn * dt) {
            const double e = 0.5 * meff * vn * vn;  // the collision's energy, split by compliance
            if (brk[i]) fb = impact_damage(prm_.breakage, 2.0 * ri, pp.energy_share * e / mi);
            if (brk[j]) fbj = impact_damage(prm_.breakage, 2.0 * rj, (1.0 - pp.energy_share) * e / mj);
          }
        }
        const double cri = ri - 0.5 * dn, crj = rj - 0.5 * dn;
        const Vec3 wr = cri * wi + crj * wj;
        const Vec3 vtr = vr - vn * nrm - cross(wr, nrm);
        const Vec3 ft = tangential_history(pshear[e], vtr, nrm, dt, c.kt, c.gamma_t, pp.friction, c.fn);
        const Vec3 fij = c.fn * nrm + ft;
        const Vec3 tor = cross(nrm, ft);
        Vec3 ti_c = -cri * tor, tj_c = -crj * tor;
        if constexpr (R == RollingModel::epsd2) {
          const double ir = 1.0 / (1.0 / (1.4 * mi * ri * ri) + 1.0 / (1.4 * mj * rj * rj));
          const Vec3 m = rolling_epsd2(proll[e], wi - wj, nrm, dt, c.kt, reff, pp.rolling_friction, c.fn,
                                       eta_r2 * std::sqrt(ir));
          ti_c += m;
          tj_c -= m;
        } else if constexpr (R == RollingModel::cdt) {
          const Vec3 m = rolling_cdt(wi - wj, nrm, reff, pp.rolling_friction, c.fn_elastic);
          ti_c += m;
          tj_c -= m;
        }
        fi += fij;
        ti += ti_c;
        fmi = join(fmi, fb);
        if (j >= hi) {
          spill.push_back({j, fbj, -fij, tj_c});
        } else if (shared[j]) {
          replay.push_back({j, fbj, -fij, tj_c});
        } else {
          F[j] -= fij;
          TQ[j] += tj_c;
          FNM[j] = join(FNM[j], fbj);
        }
      }
      // walls: rigid, immobile; R* = r_i, m* = m_i
      for (std::uint32_t e = woff[i]; e < woff[i + 1]; ++e) {
        const int k = wk[e];
        WallPoint wp;
        if (!wall_on[k] || !wall_closest(walls[k], xi, ri, wp) || wp.dist >= ri) {
          wshear[e] = Vec3{};
          if constexpr (R == RollingModel::epsd2) wroll[e] = Vec3{};
          continue;
        }
        ++ncontact;
        const Vec3 nrm = wp.n;
        const double dn = ri - wp.dist;
        const PairProperties& pp = row[walls[k].material];
        const double vn = dot(vi, nrm);
        const NormalContact c = hertz_normal(pp.y_eff, pp.g_eff, pp.gn_coef, pp.gt_coef, ri, mi, dn, vn);
        double fb = c.fn;
        if constexpr (K == 1) {
          if (vn < 0.0 && brk[i] && dn < -2.0 * vn * dt) fb = std::max(fb, hertz_peak_force(mi, ri, stiffness_ratio * pp.y_eff, -vn));
        } else if constexpr (K == 2) {
          fb = vn < 0.0 && brk[i] && dn < -vn * dt ? impact_damage(prm_.breakage, 2.0 * ri, pp.energy_share * 0.5 * vn * vn) : 0.0;
        }
        const double cri = ri - 0.5 * dn;
        const Vec3 vtr = vi - vn * nrm - cross(cri * wi, nrm);
        const Vec3 ft = tangential_history(wshear[e], vtr, nrm, dt, c.kt, c.gamma_t, pp.friction, c.fn);
        const Vec3 fw = c.fn * nrm + ft;
        ti -= cri * cross(nrm, ft);
        if constexpr (R == RollingModel::epsd2) {
          ti += rolling_epsd2(wroll[e], wi, nrm, dt, c.kt, ri, pp.rolling_friction, c.fn,
                              eta_r2 * std::sqrt(1.4 * mi * ri * ri));
        } else if constexpr (R == RollingModel::cdt) {
          ti += rolling_cdt(wi, nrm, ri, pp.rolling_friction, c.fn_elastic);
        }
        fi += fw;
        fmi = join(fmi, fb);
        hits.push_back({k, fw});
      }
      if (shared[i]) {
        replay.push_back({std::int32_t(i), fmi, fi, ti});
      } else {
        F[i] += fi;
        TQ[i] += ti;
        FNM[i] = join(FNM[i], fmi);
      }
    }
    contacts_thread_[t] = ncontact;
    spill_[t] = std::move(spill);
    wall_hits_[t] = std::move(hits);
    replay_[t] = std::move(replay);
#pragma omp barrier
    // shared particles, in the serial loop's order: the rows before the block (the spills of the
    // threads before, in row order), then the block's own rows
    for (int s = 0; s < t; ++s)
      for (const Spill& sp : spill_[s]) {
        if (sp.j < lo || sp.j >= hi) continue;
        F[sp.j] += sp.f;
        TQ[sp.j] += sp.t;
        FNM[sp.j] = join(FNM[sp.j], sp.fn);
      }
    for (const Spill& sp : replay_[t]) {
      F[sp.j] += sp.f;
      TQ[sp.j] += sp.t;
      FNM[sp.j] = join(FNM[sp.j], sp.fn);
    }
  }

  std::size_t nc = 0;
  for (int t = 0; t < nthreads; ++t) nc += contacts_thread_[t];
  stats_.contacts = nc;
  // wall loads in row order (the threads' lists one after the other)
  wall_sum_.assign(static_cast<std::size_t>(nw), Vec3{});
  wall_contacts_.assign(static_cast<std::size_t>(nw), 0);
  for (int t = 0; t < nthreads; ++t)
    for (const WallHit& h : wall_hits_[t]) {
      wall_sum_[h.wall] -= h.f;
      ++wall_contacts_[h.wall];
    }
  for (int k = 0; k < nw; ++k) {
    const Vec3 s = Vec3{} + wall_sum_[k];
    walls_[k].force = s;
    walls_[k].contacts = wall_contacts_[k];
    walls_[k].impulse += dt * s;
  }
}

void System::apply_breakage() {
  if (prm_.breakage.criterion == BreakageCriterion::none) return;
  const std::size_t n = p_.size();
  // impact_force compares the forces as they are (the impact peaks are already at the real stiffness)
  const double fs = prm_.breakage.criterion == BreakageCriterion::max_normal_force ? prm_.breakage.force_scale : 1.0;
  const bool energy = prm_.breakage.criterion == BreakageCriterion::impact_energy;
  std::vector<std::uint8_t> keep;
  for (std::size_t i = 0; i < n; ++i) {
    if (!p_.breakable[i]) continue;
    if (energy) {  // this step's impacts spend the grain's threshold (dem/breakage.hpp)
      if (!(p_.fn_max[i] > 0.0)) continue;
      p_.crush_force[i] -= p_.fn_max[i];
      if (p_.crush_force[i] > 0.0) continue;
    } else if (!(fs * p_.fn_max[i] > p_.crush_force[i])) {
      continue;
    }
    if (keep.empty()) keep.assign(n, 1);
    keep[i] = 0;
    BreakageEvent e;
    e.id = p_.id[i];
    e.volume = p_.volume(i);
    e.position = p_.x[i];
    e.velocity = p_.v[i];
    e.material = p_.material[i];
    e.time = t_;
    e.force = fs * p_.fn_max[i];
    broken_volume_ += e.volume;
    if (listener_) listener_(e);
    events_.push_back(e);
  }
  if (keep.empty()) return;
  const std::vector<std::int64_t> new_of_old = p_.compact(keep);
  nl_.compact(new_of_old);
}

}  // namespace dem
