#include "dem/wall_load.hpp"

#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace dem {

WallLoadRecorder::WallLoadRecorder(const System& s) : last_t_(s.time()), f_(s.walls().size()) {
  for (const Wall& w : s.walls()) last_impulse_.push_back(w.impulse);
}

void WallLoadRecorder::record(const System& s) {
  const double dt = s.time() - last_t_;
  if (!(dt > 0.0)) return;
  for (std::size_t k = 0; k < s.walls().size() && k < f_.size(); ++k) {
    const Vec3 imp = s.walls()[k].impulse;
    f_[k].push_back((imp - last_impulse_[k]) * (1.0 / dt));
    last_impulse_[k] = imp;
  }
  t_.push_back(s.time());
  last_t_ = s.time();
}

void WallLoadRecorder::write_csv(const std::string& path, const std::vector<Wall>& walls) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write wall loads to " + path);
  out << "t";
  for (std::size_t k = 0; k < f_.size(); ++k) {
    const std::string n = k < walls.size() ? walls[k].name : "wall" + std::to_string(k);
    out << ',' << n << "_fx," << n << "_fy," << n << "_fz";
  }
  out << '\n' << std::setprecision(10);
  for (std::size_t i = 0; i < t_.size(); ++i) {
    out << t_[i];
    for (const auto& series : f_) out << ',' << series[i].x << ',' << series[i].y << ',' << series[i].z;
    out << '\n';
  }
  if (!out) throw std::runtime_error("write failed: " + path);
}

}  // namespace dem
