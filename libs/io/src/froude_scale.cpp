// case.scale (froude_scale.hpp): which keys scale and by how much.
#include "froude_scale.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace sphworks::io::detail {
namespace {

bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }
bool ends_with(const std::string& s, const std::string& p) {
  return s.size() >= p.size() && s.compare(s.size() - p.size(), p.size(), p) == 0;
}

// Every number of a point list scaled; the separators between them kept as they were.
std::string scale_numbers(const std::string& text, double f) {
  std::string out;
  const char* p = text.c_str();
  while (*p) {
    char* end = nullptr;
    const bool starts_number = std::isdigit(static_cast<unsigned char>(*p)) || *p == '-' ||
                               *p == '+' || *p == '.';
    const double x = starts_number ? std::strtod(p, &end) : 0.0;
    if (starts_number && end != p) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", x * f);
      out += buf;
      p = end;
    } else {
      out += *p++;
    }
  }
  return out;
}

}  // namespace

double froude_factor(const std::string& key, const std::string& unit, double lambda) {
  if (key == "case.scale") return 1;
  if (starts_with(key, "geometry.")) {
    // The transform scales the geometry about the origin and moves it: both scale; the sizes in
    // the geometry's own frame (box corners, radii, the spillway's lengths, weld, nodata fill)
    // are scaled by it. fill_level (a world elevation) and layer_spacing (the walls' layers) are
    // world lengths.
    if (ends_with(key, ".scale")) return lambda;
    if (ends_with(key, ".translate") || ends_with(key, ".fill_level") ||
        ends_with(key, ".layer_spacing"))
      return lambda;
    return 1;
  }
  if (key == "output.progress_interval") return 1;  // wall-clock
  if (unit == "m") return lambda;
  if (unit == "s" || unit == "m/s") return std::sqrt(lambda);
  if (unit == "m^2") return lambda * lambda;
  if (unit == "m^3/s") return lambda * lambda * std::sqrt(lambda);
  return 1;  // "", "deg", "dr", "kg/m^3", "m/s^2" (gravity), "m^2/s" (the same fluid's nu)
}

void froude_scale(const std::string& key, const ParamSpec& spec, double lambda, ParamValue& v) {
  const double f = froude_factor(key, spec.unit, lambda);
  if (f == 1) return;
  if (auto* d = std::get_if<double>(&v)) *d *= f;
  else if (auto* x = std::get_if<Vec3>(&v)) *x *= f;
  else if (auto* s = std::get_if<std::string>(&v)) *s = scale_numbers(*s, f);
}

}  // namespace sphworks::io::detail
