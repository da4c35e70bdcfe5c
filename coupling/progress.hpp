#pragma once
// A one-line terminal progress report for long runs: simulated time, percent, ETA, throughput
// and whatever figures the caller adds. Rewrites its line on a terminal, prints lines otherwise.
#include <chrono>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace coupling {

class Progress {
 public:
  // `rate_unit` names what `updates` counts, e.g. "MLUPS" (cells) or "M particle-steps/s".
  // `start_time`: the simulated time this process starts from (a resumed run's checkpoint time);
  // the ETA extrapolates the rate since then, not since t = 0.
  Progress(double start_time, double end_time, std::string rate_unit = "MLUPS", double min_interval_s = 0.5)
      : unit_(std::move(rate_unit)), start_(start_time), end_(end_time), min_dt_(min_interval_s), tty_(isatty(fileno(stderr))),
        t0_(clock::now()), last_(t0_) {}

  // `t` simulated seconds done; `updates` cell (or particle) updates since the start.
  void update(double t, double updates, const std::string& extra, bool force = false) {
    const auto now = clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (!force && since < (tty_ ? min_dt_ : 10 * min_dt_)) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - t0_).count();
    const double frac = end_ > 0 ? std::min(1.0, t / end_) : 1.0;
    const double done = t - start_, left = std::max(0.0, end_ - t);  // simulated seconds since this process started, and to go
    const double eta = done > 0 ? wall * left / done : 0.0;
    std::fprintf(stderr, "%st = %.4g / %.4g s (%5.1f%%) | elapsed %s | ETA %s | %.2f %s%s%s", tty_ ? "\r\033[K" : "", t, end_,
                 100.0 * frac, hms(wall).c_str(), hms(eta).c_str(), wall > 0 ? updates / wall / 1e6 : 0.0,
                 unit_.c_str(), extra.empty() ? "" : " | ", extra.c_str());
    if (!tty_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }
  void finish() {
    if (tty_) std::fprintf(stderr, "\n");
  }
  double elapsed() const { return std::chrono::duration<double>(clock::now() - t0_).count(); }

 private:
  using clock = std::chrono::steady_clock;
  static std::string hms(double s) {
    char b[32];
    const long v = long(s + 0.5);
    std::snprintf(b, sizeof b, "%02ld:%02ld:%02ld", v / 3600, (v / 60) % 60, v % 60);
    return b;
  }
  std::string unit_;
  double start_, end_, min_dt_;
  bool tty_;
  clock::time_point t0_, last_;
};

}  // namespace coupling
