// The ski-jump spillway, built with gmsh's OpenCASCADE kernel (docs/spillway.md).
#include "sphworks/core/error.hpp"
#include "sphworks/geometry/spillway.hpp"
#include "gmsh_support.hpp"

#include <gmsh.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace sphworks::geometry {

using detail::StdoutCapture;

namespace {
constexpr double kPi = 3.14159265358979323846;
double rad(double deg) { return deg * kPi / 180.0; }
}  // namespace

SpillwayProfile spillway_profile(const SpillwayShape& s, const std::string& place) {
  const auto need = [&](bool ok, const std::string& key, const std::string& what) {
    if (!ok) throw InputError(input_message(place, place + "." + key, what, "see docs/spillway.md"));
  };
  need(s.reservoir_length > 0, "reservoir_length", "must be positive (m)");
  need(s.crest_height > 0, "crest_height", "must be positive (m)");
  need(s.crest_length > 0, "crest_length", "must be positive (m)");
  need(s.chute_slope > 0 && s.chute_slope < 80, "chute_slope", "must lie in (0, 80) degrees");
  need(s.chute_length > 0, "chute_length", "must be positive (m)");
  need(s.bucket_radius > 0, "bucket_radius", "must be positive (m)");
  need(s.lip_angle >= 0 && s.lip_angle <= 60, "lip_angle", "must lie in [0, 60] degrees");
  need(s.width > 0, "width", "must be positive (m)");
  need(s.wall_height > 0, "wall_height", "must be positive (m)");
  need(s.wall_thickness > 0, "wall_thickness", "must be positive (m)");
  SpillwayProfile p;
  p.crest_x0 = 0;
  p.crest_x1 = s.crest_length;
  p.crest_z = s.crest_height;
  const double tc = rad(s.chute_slope), tl = rad(s.lip_angle), R = s.bucket_radius;
  p.bucket_start_x = p.crest_x1 + s.chute_length * std::cos(tc);
  p.bucket_start_z = p.crest_z - s.chute_length * std::sin(tc);
  // The arc is tangent to the chute: its centre lies R along the chute's upward normal.
  p.centre_x = p.bucket_start_x + R * std::sin(tc);
  p.centre_z = p.bucket_start_z + R * std::cos(tc);
  p.lip_x = p.centre_x + R * std::sin(tl);
  p.lip_z = p.centre_z - R * std::cos(tl);
  p.lowest_z = p.centre_z - R;  // the arc passes the bottom: it turns from -slope to +lip
  need(s.base < p.lowest_z, "base",
       "must lie below the bucket's lowest point, z = " + std::to_string(p.lowest_z) + " m");
  return p;
}

TriangleMesh spillway_mesh(const SpillwayShape& s, double mesh_size, const std::string& place,
                           const std::filesystem::path& export_stem) {
  const SpillwayProfile p = spillway_profile(s, place);
  detail::GmshSession session;
  try {
    namespace occ = gmsh::model::occ;
    gmsh::model::add("spillway");
    const double t = s.wall_thickness, y0 = -t, length = s.width + 2 * t;
    // The profile in the plane y = y0, walked with the solid on the left of the flow.
    const std::vector<std::array<double, 2>> xz = {
        {-s.reservoir_length, s.base}, {-s.reservoir_length, 0.0}, {0.0, 0.0},
        {0.0, p.crest_z},              {p.crest_x1, p.crest_z},    {p.bucket_start_x, p.bucket_start_z},
        {p.lip_x, p.lip_z},            {p.lip_x, s.base}};
    std::vector<int> pts;
    for (const auto& q : xz) pts.push_back(occ::addPoint(q[0], y0, q[1]));
    const int centre = occ::addPoint(p.centre_x, y0, p.centre_z);
    std::vector<int> curves;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const int a = pts[i], b = pts[(i + 1) % pts.size()];
      curves.push_back(i == 5 ? occ::addCircleArc(a, centre, b) : occ::addLine(a, b));
    }
    const int face = occ::addPlaneSurface({occ::addCurveLoop(curves)});
    gmsh::vectorpair extruded;
    occ::extrude({{2, face}}, 0, length, 0, extruded);
    int body = -1;
    for (const auto& [dim, tag] : extruded)
      if (dim == 3) body = tag;
    // Side walls: from the base to wall_height above the crest, the reservoir to the lip.
    const double x0 = -s.reservoir_length, dx = p.lip_x - x0;
    const double z_top = p.crest_z + s.wall_height, dz = z_top - s.base;
    const int left = occ::addBox(x0, y0, s.base, dx, t, dz);
    const int right = occ::addBox(x0, s.width, s.base, dx, t, dz);
    gmsh::vectorpair fused;
    std::vector<gmsh::vectorpair> map;
    occ::fuse({{3, body}}, {{3, left}, {3, right}}, fused, map);
    occ::synchronize();
    if (!export_stem.empty()) {
      std::filesystem::create_directories(export_stem.parent_path());
      StdoutCapture quiet;  // OpenCASCADE's STEP writer reports to stdout
      gmsh::write(export_stem.string() + ".step");
    }
    TriangleMesh m = detail::mesh_current_model(place, mesh_size);
    if (!export_stem.empty()) gmsh::write(export_stem.string() + ".stl");
    return m;
  } catch (const Error&) {
    throw;
  } catch (const std::string& e) {
    throw Error(place + ": gmsh could not build the spillway: " + e);
  } catch (const std::exception& e) {
    throw Error(place + ": gmsh could not build the spillway: " + std::string(e.what()));
  }
}

}  // namespace sphworks::geometry
