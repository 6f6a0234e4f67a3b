#include "sphworks/core/error.hpp"

namespace sphworks {

std::string input_message(const std::string& file, const std::string& place,
                          const std::string& what, const std::string& fix) {
  std::string m = file;
  if (!place.empty()) m += (m.empty() ? "" : ":") + place;
  if (!m.empty()) m += ": ";
  m += what;
  if (!fix.empty()) m += "; " + fix;
  // One line: a message with embedded newlines would break log parsing downstream.
  for (char& c : m)
    if (c == '\n' || c == '\r') c = ' ';
  return m;
}

}  // namespace sphworks
