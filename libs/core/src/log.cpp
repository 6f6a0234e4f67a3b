#include "sphworks/core/log.hpp"

#include <cmath>
#include <cstdio>
#include <ostream>

namespace sphworks {

Log::Log(std::ostream& out, LogLevel level, std::string prefix)
    : out_(out), level_(level), prefix_(std::move(prefix)) {}

void Log::write(LogLevel l, std::string_view line) {
  if (!enabled(l)) return;
  static constexpr std::string_view kTag[] = {"debug: ", "", "warning: ", "error: "};
  out_ << prefix_ << kTag[static_cast<int>(l)] << line << '\n';
  out_.flush();
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  char buf[64];
  if (seconds < 10) {
    std::snprintf(buf, sizeof buf, "%.1f s", seconds);
  } else if (seconds < 60) {
    std::snprintf(buf, sizeof buf, "%.0f s", seconds);
  } else if (seconds < 3600) {
    const int m = static_cast<int>(seconds / 60);
    std::snprintf(buf, sizeof buf, "%d min %02d s", m, static_cast<int>(seconds - 60 * m));
  } else {
    const int h = static_cast<int>(seconds / 3600);
    std::snprintf(buf, sizeof buf, "%d h %02d min", h,
                  static_cast<int>((seconds - 3600 * h) / 60));
  }
  return buf;
}

}  // namespace sphworks
