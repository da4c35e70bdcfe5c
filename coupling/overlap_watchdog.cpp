#include "coupling/overlap_watchdog.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace coupling {

DeepestOverlap deepest_overlap(const dem::System& sys) {
  DeepestOverlap d;
  const dem::Particles& P = sys.particles();
  const dem::ContactList& L = sys.pair_list();
  for (std::size_t i = 0; i + 1 < L.offset.size() && i < P.size(); ++i)
    for (std::uint32_t e = L.offset[i]; e < L.offset[i + 1]; ++e) {
      const std::size_t j = std::size_t(L.other[e]);
      if (j >= P.size()) continue;
      const double dn = P.radius[i] + P.radius[j] - dem::norm(P.x[i] - P.x[j]);
      const double ratio = dn / std::min(P.radius[i], P.radius[j]);
      if (ratio > d.ratio) d = {ratio, dn, P.id[i], std::int64_t(P.id[j]), ""};
    }
  for (const dem::Wall& w : sys.walls()) {
    if (!w.active_at(sys.time())) continue;
    for (std::size_t i = 0; i < P.size(); ++i) {
      dem::WallPoint wp;
      if (!dem::wall_closest(w, P.x[i], P.radius[i], wp) || wp.dist >= P.radius[i]) continue;
      const double dn = P.radius[i] - wp.dist;
      if (dn / P.radius[i] > d.ratio) d = {dn / P.radius[i], dn, P.id[i], -1, w.name};
    }
  }
  return d;
}

std::string overlap_message(const DeepestOverlap& o, double limit, long step, double time) {
  if (!(o.ratio > limit) && std::isfinite(o.ratio)) return "";
  std::ostringstream m;
  m << "watchdog: step " << step << ", t = " << time << " s: particle id " << o.id << " overlaps ";
  if (o.other_id >= 0) m << "particle id " << o.other_id;
  else m << "wall '" << o.wall << "'";
  m << " by " << o.overlap << " m = " << o.ratio << " of the radius, beyond watchdog.max_overlap = " << limit
    << ". Likely cause: contacts too soft for the load (raise particles.young_scale) or a DEM step too large for the "
       "impact speed (lower particles.dt or raise particles.expected_impact_speed)";
  return m.str();
}

}  // namespace coupling
