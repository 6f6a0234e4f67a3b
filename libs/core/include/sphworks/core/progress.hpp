#pragma once
// A progress line for long work: "what: 45.0% (4500/10000), 1.2e+05 items/s, ETA 3.1 s".
// Printed through the Log at most once per `interval` seconds, and only once the work has run
// longer than `delay` seconds, so short jobs stay silent.
#include "sphworks/core/log.hpp"

#include <chrono>
#include <cstdint>
#include <string>

namespace sphworks {

class Progress {
 public:
  Progress(Log& log, std::string what, std::uint64_t total, std::string unit = "items",
           double delay = 2.0, double interval = 2.0);
  /// Reports that `done` of `total` items are complete.
  void update(std::uint64_t done);
  /// Elapsed seconds since construction.
  double elapsed() const;
  /// Prints the final line if any line was printed before.
  void finish();

 private:
  Log& log_;
  std::string what_, unit_;
  std::uint64_t total_;
  double delay_, interval_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

/// The rate of long work from its recent progress, for an ETA: an exponential moving average
/// of the rate between reports, with a time constant of `memory` wall seconds. A solver's mean
/// rate since the start misleads on long runs: the time step shrinks as the flow speeds up, and
/// a machine shared for a while leaves its slow hours in the mean (a 6 s dam break showed 4.5 h
/// where 1.7 h were left).
class RecentRate {
 public:
  explicit RecentRate(double memory = 120.0) : memory_(memory) {}
  /// `done` (work units so far, non-decreasing) at `wall` seconds since the start.
  void add(double done, double wall);
  /// Work units per wall second: the mean since the start after the first report, then the
  /// moving average; 0 before any report.
  double rate() const { return rate_; }
  /// Wall seconds for `remaining` more units at the recent rate; -1 when unknown.
  double eta(double remaining) const { return rate_ > 0 ? remaining / rate_ : -1.0; }

 private:
  double memory_, rate_ = 0, last_done_ = 0, last_wall_ = 0;
  bool started_ = false;
};

}  // namespace sphworks
