// The spillway shape of a case's geometry piece, and its landmarks in the case's frame.
#include "sphworks/core/error.hpp"
#include "sphworks/geometry/spillway.hpp"
#include "sphworks/geometry/transform.hpp"

#include <cmath>

namespace sphworks::geometry {
namespace {

std::string key(const std::string& name, const char* k) { return "geometry." + name + "." + k; }

}  // namespace

SpillwayShape spillway_shape_from_case(const io::CaseConfig& c, const std::string& name) {
  if (c.string(key(name, "type")) != "spillway")
    throw InputError(input_message(c.where(key(name, "type")), key(name, "type"),
                                   "geometry." + name + " is no spillway",
                                   "name a [geometry.NAME] with type = \"spillway\""));
  // Lengths in the piece's own frame, before its scale.
  const double dr = c.real("lattice.dr") / c.real(key(name, "scale"));
  SpillwayShape s;
  s.reservoir_length = c.real(key(name, "reservoir_length"));
  s.crest_height = c.real(key(name, "crest_height"));
  s.crest_length = c.real(key(name, "crest_length"));
  s.chute_slope = c.real(key(name, "chute_slope"));
  s.chute_length = c.real(key(name, "chute_length"));
  s.bucket_radius = c.real(key(name, "bucket_radius"));
  s.lip_angle = c.real(key(name, "lip_angle"));
  s.width = c.real(key(name, "width"));
  s.wall_height = c.real(key(name, "wall_height"));
  // Room for the fictitious layers of both faces of a side wall, so that they never meet.
  const double room = 2.0 * static_cast<double>(c.integer(key(name, "layers")) + 1) * dr;
  s.wall_thickness = c.has(key(name, "wall_thickness")) ? c.real(key(name, "wall_thickness")) : room;
  if (c.has(key(name, "base"))) {
    s.base = c.real(key(name, "base"));
  } else {
    s.base = -1e300;  // the profile first, to find the bucket's lowest point
    s.base = spillway_profile(s, "geometry." + name).lowest_z - s.wall_thickness;
  }
  return s;
}

SpillwayLandmarks spillway_landmarks(const io::CaseConfig& c, const std::string& name) {
  const SpillwayShape s = spillway_shape_from_case(c, name);
  const SpillwayProfile p = spillway_profile(s, "geometry." + name);
  Transform t;
  t.scale = c.real(key(name, "scale"));
  t.rotate_deg = c.vec3(key(name, "rotate"));
  t.translate = c.vec3(key(name, "translate"));
  const double tl = s.lip_angle * 3.14159265358979323846 / 180.0;
  SpillwayLandmarks m;
  m.lip = {apply(t, Vec3(p.lip_x, 0.0, p.lip_z)), apply(t, Vec3(p.lip_x, s.width, p.lip_z))};
  m.launch = (rotation_matrix(t) * Vec3(std::cos(tl), 0.0, std::sin(tl))).normalized();
  m.crest = apply(t, Vec3(0.5 * (p.crest_x0 + p.crest_x1), 0.5 * s.width, p.crest_z));
  m.bucket_bottom = apply(t, Vec3(p.centre_x, 0.5 * s.width, p.lowest_z));
  return m;
}

}  // namespace sphworks::geometry
