// The [inflow.*] and [outflow.*] tables of a case (docs/open-boundaries.md), checked as a
// user would be told: one line naming the key and the fix.
#include "sphworks/solver/settings.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/io/point_list.hpp"

#include <algorithm>
#include <string>

namespace sphworks::solver {

double InflowSpec::value_at(double t) const {
  if (series.empty()) return value;
  if (t <= series.front()[0]) return series.front()[1];
  if (t >= series.back()[0]) return series.back()[1];
  const auto hi = std::upper_bound(series.begin(), series.end(), t,
                                   [](double x, const std::array<double, 2>& r) { return x < r[0]; });
  const auto lo = hi - 1;
  const double w = ((*hi)[0] - (*lo)[0]) > 0 ? (t - (*lo)[0]) / ((*hi)[0] - (*lo)[0]) : 1.0;
  return (*lo)[1] + w * ((*hi)[1] - (*lo)[1]);
}

void resolve_open_boundaries(const io::CaseConfig& cfg, Settings& s, const Vec3& frame) {
  // A level is an elevation along -gravity: the frame moves it by its component along it.
  const Vec3 gravity = s.physics.gravity;
  const double frame_up = gravity.norm() > 0 ? -frame.dot(gravity.normalized()) : frame.z();
  const std::string file = cfg.file().empty() ? "the command line" : cfg.file().string();
  const auto set = [&](const std::string& key) { return !cfg.where(key).empty(); };
  for (const std::string& name : cfg.instances("inflow")) {
    const std::string k = "inflow." + name + ".";
    InflowSpec z;
    z.name = name;
    z.where = cfg.where(k + "polygon");
    z.type = cfg.string(k + "type") == "head" ? InflowType::Head : InflowType::Velocity;
    z.polygon = io::parse_points(cfg.string(k + "polygon"), z.where + " " + k + "polygon");
    for (Vec3& v : z.polygon) v -= frame;
    std::vector<std::string> given;
    for (const char* v : {"velocity", "discharge", "velocity_series", "discharge_series"})
      if (set(k + v)) given.push_back(k + v);
    if (given.size() > 1)
      throw InputError(input_message(file, given[0], "and " + given[1] + " are both given",
                                     "give one of velocity, discharge, velocity_series, "
                                     "discharge_series"));
    if (given.empty() && z.type == InflowType::Velocity)
      throw InputError(input_message(file, "inflow." + name, "a velocity inlet without a rate",
                                     "give velocity (m/s), discharge (m^3/s), velocity_series "
                                     "or discharge_series"));
    if (!given.empty()) {
      const std::string& g = given[0];
      z.by_discharge = g.find("discharge") != std::string::npos;
      if (g.find("series") != std::string::npos) {
        for (const auto& row : io::read_number_table(cfg.path(g), 2)) {
          if (!z.series.empty() && !(row[0] > z.series.back()[0]))
            throw InputError(input_message(cfg.path(g).string(), "t = " + std::to_string(row[0]),
                                           "the times do not increase",
                                           "sort the rows by time, without repeats"));
          if (row[1] < 0)
            throw InputError(input_message(cfg.path(g).string(), "t = " + std::to_string(row[0]),
                                           "a negative rate", "an inlet only lets water in"));
          z.series.push_back({row[0], row[1]});
        }
      } else {
        z.value = cfg.real(g);
      }
    }
    z.layers = static_cast<int>(cfg.integer(k + "layers"));
    if (set(k + "level")) {
      z.has_level = true;
      z.level = cfg.real(k + "level") - frame_up;
    }
    if (z.type == InflowType::Head) {
      if (!z.has_level)
        throw InputError(input_message(file, k + "level", "a head inlet without its level",
                                       "give level = the water level to keep, m"));
      if (!set(k + "level_probe"))
        throw InputError(input_message(file, k + "level_probe",
                                       "a head inlet without the point that measures the level",
                                       "give level_probe = [x, y, z_min] inside the reservoir"));
      if (!z.series.empty())
        throw InputError(input_message(file, given[0], "a series on a head inlet",
                                       "a head inlet controls its rate; give the level instead"));
      z.level_probe = cfg.vec3(k + "level_probe") - frame;
      if (set(k + "surface_area")) z.surface_area = cfg.real(k + "surface_area");
      z.response_time = cfg.real(k + "response_time");
    }
    // Water that flows back through the inlet (a head zone whose rate fell to 0, a slow inlet
    // under a rising tailwater) leaves there and is counted: the buffer is no wall.
    OutflowSpec back;
    back.name = "inflow." + name + " (back through the inlet)";
    back.inlet = PlanePolygon::from(z.polygon);
    s.domain.outflows.push_back(back);
    s.inflows.push_back(std::move(z));
  }
  for (const std::string& name : cfg.instances("outflow")) {
    const std::string k = "outflow." + name + ".";
    OutflowSpec o;
    o.name = name;
    const bool plane = set(k + "point") || set(k + "normal");
    o.box = set(k + "min") || set(k + "max");
    if (plane == o.box)
      throw InputError(input_message(file, "outflow." + name,
                                     plane ? "both a plane and a box" : "neither a plane nor a box",
                                     "give point and normal, or min and max"));
    if (o.box) {
      if (!set(k + "min") || !set(k + "max"))
        throw InputError(input_message(file, k + (set(k + "min") ? "max" : "min"), "missing",
                                       "an outflow box needs min and max"));
      o.min = cfg.vec3(k + "min") - frame;
      o.max = cfg.vec3(k + "max") - frame;
      if (!((o.max - o.min).array() > 0).all())
        throw InputError(input_message(file, k + "max", "not above min on every axis",
                                       "give the box's lower corner in min, the upper in max"));
    } else {
      if (!set(k + "point") || !set(k + "normal"))
        throw InputError(input_message(file, k + (set(k + "point") ? "normal" : "point"),
                                       "missing", "an outflow plane needs point and normal"));
      o.point = cfg.vec3(k + "point") - frame;
      o.normal = cfg.vec3(k + "normal");
      if (!(o.normal.norm() > 0))
        throw InputError(input_message(file, k + "normal", "the normal is zero",
                                       "give the direction out of the flow"));
      o.normal.normalize();
    }
    s.domain.outflows.push_back(o);
  }
}

}  // namespace sphworks::solver
