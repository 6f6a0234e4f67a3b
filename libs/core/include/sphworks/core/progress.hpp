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

}  // namespace sphworks
