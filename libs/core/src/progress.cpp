#include "sphworks/core/progress.hpp"

#include <cmath>
#include <cstdio>

namespace sphworks {

Progress::Progress(Log& log, std::string what, std::uint64_t total, std::string unit,
                   double delay, double interval)
    : log_(log), what_(std::move(what)), unit_(std::move(unit)), total_(total), delay_(delay),
      interval_(interval), start_(std::chrono::steady_clock::now()), last_(start_) {}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(std::uint64_t done) {
  const auto now = std::chrono::steady_clock::now();
  const double t = std::chrono::duration<double>(now - start_).count();
  if (t < delay_ || std::chrono::duration<double>(now - last_).count() < interval_) return;
  last_ = now;
  printed_ = true;
  const double rate = t > 0 ? done / t : 0.0;
  const double eta = rate > 0 && total_ >= done ? (total_ - done) / rate : -1.0;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%5.1f%% (%llu/%llu), %.3g %s/s, ETA %s",
                total_ ? 100.0 * done / total_ : 100.0, static_cast<unsigned long long>(done),
                static_cast<unsigned long long>(total_), rate, unit_.c_str(),
                format_duration(eta).c_str());
  log_.info(what_, ": ", buf);
}

void Progress::finish() {
  if (!printed_) return;
  log_.info(what_, ": done in ", format_duration(elapsed()));
}

void RecentRate::add(double done, double wall) {
  if (!started_) {
    started_ = true;
    // The first report: the mean since the start (from 0 work at 0 s).
    if (wall > 0) rate_ = done / wall;
  } else if (wall > last_wall_) {
    const double span = wall - last_wall_;
    const double now = (done - last_done_) / span;
    const double weight = 1.0 - std::exp(-span / memory_);
    rate_ += weight * (now - rate_);
  }
  last_done_ = done;
  last_wall_ = wall;
}

}  // namespace sphworks
