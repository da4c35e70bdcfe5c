#pragma once
// Checkpoint state of the DEM (issue 9): save_state/restore_state of dem::System and its neighbour
// lists over any archive with put(name, ptr, n) / get(name, vector&) / value<T>(name) (e.g.
// io::StateWriter / io::StateReader; dem/ does not depend on io/). Everything a step reads that
// an earlier step wrote is saved, so a system restored into one built from the same scene
// continues bit for bit (same thread count). Scratch buffers and per-thread partials are not.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "dem/dem_system.hpp"

namespace dem {

namespace state_detail {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are stored as flat doubles");

template <class A>
void put_vec3(A& a, const std::string& name, const std::vector<Vec3>& v) {
  a.put(name, reinterpret_cast<const double*>(v.data()), 3 * v.size());
}
template <class A>
void get_vec3(const A& a, const std::string& name, std::vector<Vec3>& v) {
  v.resize(a.size(name) / 3);
  a.get(name, reinterpret_cast<double*>(v.data()), 3 * v.size());
}
template <class A, class T>
void put_any(A& a, const std::string& name, const std::vector<T>& v) {
  if constexpr (std::is_same_v<T, Vec3>) put_vec3(a, name, v);
  else a.put(name, v);
}
template <class A, class T>
void get_any(const A& a, const std::string& name, std::vector<T>& v) {
  if constexpr (std::is_same_v<T, Vec3>) get_vec3(a, name, v);
  else a.get(name, v);
}
// Every particle array by name, one list for saving and restoring (P: Particles or const Particles).
template <class P, class F>
void particle_arrays(P& p, F&& f) {
  f("id", p.id); f("material", p.material); f("breakable", p.breakable); f("radius", p.radius); f("mass", p.mass);
  f("inv_mass", p.inv_mass); f("inertia", p.inertia); f("inv_inertia", p.inv_inertia); f("crush_force", p.crush_force);
  f("fn_max", p.fn_max); f("x", p.x); f("v", p.v); f("omega", p.omega); f("force", p.force); f("torque", p.torque);
  f("ext_force", p.ext_force); f("ext_torque", p.ext_torque);
}

// Breakage events not yet taken by the owner, as arrays.
struct EventArrays {
  std::vector<std::uint64_t> id;
  std::vector<double> volume, time, force;
  std::vector<std::int32_t> material;
  std::vector<Vec3> position, velocity;
  template <class F>
  void visit(F&& f) {
    f("id", id); f("volume", volume); f("time", time); f("force", force); f("material", material);
    f("position", position); f("velocity", velocity);
  }
  void add(const BreakageEvent& e) {
    id.push_back(e.id), volume.push_back(e.volume), time.push_back(e.time), force.push_back(e.force);
    material.push_back(e.material), position.push_back(e.position), velocity.push_back(e.velocity);
  }
  std::vector<BreakageEvent> events() const {
    std::vector<BreakageEvent> out;
    for (std::size_t k = 0; k < id.size(); ++k)
      out.push_back({id[k], volume.at(k), position.at(k), velocity.at(k), material.at(k), time.at(k), force.at(k)});
    return out;
  }
};

template <class A>
void put_list(A& a, const std::string& p, const ContactList& c) {
  a.put(p + "/offset", c.offset);
  a.put(p + "/other", c.other);
  put_vec3(a, p + "/shear", c.shear);
  put_vec3(a, p + "/roll", c.roll);
}
template <class A>
void get_list(const A& a, const std::string& p, ContactList& c) {
  a.get(p + "/offset", c.offset);
  a.get(p + "/other", c.other);
  get_vec3(a, p + "/shear", c.shear);
  get_vec3(a, p + "/roll", c.roll);
}

}  // namespace state_detail

template <class Archive>
void NeighborLists::save_state(Archive& a, const std::string& prefix) const {
  state_detail::put_list(a, prefix + "/pairs", pairs);
  state_detail::put_list(a, prefix + "/wall_contacts", wall_contacts);
  a.put_value(prefix + "/builds", std::int64_t(builds));
  state_detail::put_vec3(a, prefix + "/x_at_build", x_at_build_);
}

template <class Archive>
void NeighborLists::restore_state(const Archive& a, const std::string& prefix) {
  state_detail::get_list(a, prefix + "/pairs", pairs);
  state_detail::get_list(a, prefix + "/wall_contacts", wall_contacts);
  builds = int(a.template value<std::int64_t>(prefix + "/builds"));
  state_detail::get_vec3(a, prefix + "/x_at_build", x_at_build_);
}

template <class Archive>
void System::save_state(Archive& a) const {
  using state_detail::put_vec3;
  state_detail::particle_arrays(p_, [&](const char* name, const auto& v) {
    state_detail::put_any(a, std::string("dem/particles/") + name, v);
  });
  nl_.save_state(a, "dem/lists");
  std::vector<Vec3> wf, wi;
  std::vector<std::int32_t> wc;
  for (const Wall& w : walls_) {
    wf.push_back(w.force);
    wi.push_back(w.impulse);
    wc.push_back(w.contacts);
  }
  put_vec3(a, "dem/walls/force", wf);
  put_vec3(a, "dem/walls/impulse", wi);
  a.put("dem/walls/contacts", wc);
  // breakage events not yet taken by the owner
  state_detail::EventArrays ev;
  for (const BreakageEvent& e : events_) ev.add(e);
  ev.visit([&](const char* name, const auto& v) { state_detail::put_any(a, std::string("dem/events/") + name, v); });
  const std::string s = "dem/system/";
  a.put_value(s + "time", t_);
  a.put_value(s + "skin", skin_);
  a.put_value(s + "forces_valid", std::uint8_t(forces_valid_));
  a.put_value(s + "need_rebuild", std::uint8_t(need_rebuild_));
  a.put_value(s + "checked_dt", checked_dt_);
  a.put_value(s + "next_id", next_id_);
  a.put_value(s + "broken_volume", broken_volume_);
  const std::vector<std::uint64_t> st{stats_.steps, std::uint64_t(stats_.neighbor_builds), stats_.pair_entries, stats_.contacts};
  a.put(s + "stats", st);
}

template <class Archive>
void System::restore_state(const Archive& a) {
  using state_detail::get_vec3;
  const std::size_t n = a.size("dem/particles/id");
  state_detail::particle_arrays(p_, [&](const char* name, auto& v) {
    state_detail::get_any(a, std::string("dem/particles/") + name, v);
    if (v.size() != n) throw std::runtime_error("dem checkpoint: particle arrays of different lengths (damaged checkpoint)");
  });
  nl_.restore_state(a, "dem/lists");
  if (a.size("dem/walls/contacts") != walls_.size())
    throw std::runtime_error("dem checkpoint: " + std::to_string(a.size("dem/walls/contacts")) + " walls stored, the scene has " +
                             std::to_string(walls_.size()) + " (checkpoint of another scene?)");
  std::vector<Vec3> wf, wi;
  std::vector<std::int32_t> wc;
  get_vec3(a, "dem/walls/force", wf);
  get_vec3(a, "dem/walls/impulse", wi);
  a.get("dem/walls/contacts", wc);
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    walls_[k].force = wf.at(k);
    walls_[k].impulse = wi.at(k);
    walls_[k].contacts = wc[k];
  }
  state_detail::EventArrays ev;
  ev.visit([&](const char* name, auto& v) { state_detail::get_any(a, std::string("dem/events/") + name, v); });
  events_ = ev.events();
  const std::string s = "dem/system/";
  t_ = a.template value<double>(s + "time");
  skin_ = a.template value<double>(s + "skin");
  forces_valid_ = a.template value<std::uint8_t>(s + "forces_valid") != 0;
  need_rebuild_ = a.template value<std::uint8_t>(s + "need_rebuild") != 0;
  checked_dt_ = a.template value<double>(s + "checked_dt");
  next_id_ = a.template value<std::uint64_t>(s + "next_id");
  broken_volume_ = a.template value<double>(s + "broken_volume");
  std::vector<std::uint64_t> st;
  a.get(s + "stats", st);
  if (st.size() == 4) stats_ = {st[0], int(st[1]), std::size_t(st[2]), std::size_t(st[3])};
}

}  // namespace dem
