#pragma once
// A small logger passed by reference to whoever needs it (no global logger). Lines go to one
// stream (stderr by default) with a level tag; `quiet` keeps warnings and errors only.
#include <iosfwd>
#include <sstream>
#include <string>
#include <string_view>

namespace sphworks {

enum class LogLevel { Debug = 0, Info = 1, Warn = 2, Error = 3 };

class Log {
 public:
  explicit Log(std::ostream& out, LogLevel level = LogLevel::Info, std::string prefix = {});

  void set_level(LogLevel l) { level_ = l; }
  LogLevel level() const { return level_; }
  bool enabled(LogLevel l) const { return l >= level_; }

  void write(LogLevel l, std::string_view line);

  template <class... A>
  void info(const A&... a) { emit(LogLevel::Info, a...); }
  template <class... A>
  void warn(const A&... a) { emit(LogLevel::Warn, a...); }
  template <class... A>
  void debug(const A&... a) { emit(LogLevel::Debug, a...); }
  template <class... A>
  void error(const A&... a) { emit(LogLevel::Error, a...); }

  std::ostream& stream() { return out_; }

 private:
  template <class... A>
  void emit(LogLevel l, const A&... a) {
    if (!enabled(l)) return;
    std::ostringstream s;
    (s << ... << a);
    write(l, s.str());
  }
  std::ostream& out_;
  LogLevel level_;
  std::string prefix_;
};

/// Formats a duration in seconds as "12 s", "3 min 05 s" or "2 h 14 min".
std::string format_duration(double seconds);

}  // namespace sphworks
