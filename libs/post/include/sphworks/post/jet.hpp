#pragma once
// The jet leaving a lip (a ski-jump spillway's flip bucket) and where it lands (docs/post.md
// "jet"), per snapshot.
//
// Frame. up = -g/|g|; the jet's axis a = the launch direction's part normal to up (unit); the
// lateral axis l = up x a. For a fluid particle x, s = (x - lip)·a is its distance downstream
// of the lip; only s > 0 counts. Its height above the terrain is the distance to the nearest
// terrain point q, signed by the terrain triangle's normal there (terrain normals point up, into
// the fluid).
//
// Centreline. The AIRBORNE particles, more than `band` above the terrain (or with no terrain
// below) and moving downstream (u·a > 0: splash thrown back is not the jet), are binned by s
// into bins of length `bin` (default 2 dr). Per bin with particles:
// the centroid, the mean velocity, and two sizes from the spread about the centroid normal to
// the path (t = the mean velocity's direction): thickness along n = the unit vector normal to t
// in the vertical plane of t, width along t x n, each sqrt(12) times the standard deviation
// (the exact thickness of a uniformly filled slab; 3 particle layers at dr give ~3 dr).
//
// Spent water. Fluid with less energy head z + |u|^2/2g than the lip's elevation has landed (or
// never left): it lies on the terrain as a layer whose depth per column of the (s, l) plane,
// `bin` wide, is its particles' volume over the column's area. The jet meets that layer's top
// before the terrain (a plunge pool, the runoff of earlier seconds): heights below count from
// the terrain plus the column's depth, and the centreline leaves spent particles out.
//
// Landing zone. The particles within `band` (default 3 dr) above the terrain (plus the spent
// water) that move into it (u·n_terrain < -sin 10° |u|: water that has landed and flows along
// the terrain is left out), fall, and are not spent.
// Each is carried along its velocity in a straight line to the terrain plane under it, raised
// by the spent water's depth: its impact point x + u d/(-u·n), d its height above that (a
// falling particle at most `band` above the surface hits within a fraction of dr of that point;
// the particles' own positions would bias the zone upstream by band/(2 tan of the descent
// angle)). Footprint = the 2-D convex hull (seen from above) of the impact points; landing
// point = their mean; throw distance = the horizontal distance from the lip to the landing
// point; peak wall pressure = the highest pressure of the terrain's wall particles inside the
// footprint (NaN without pressure or wall particles there), peak fluid pressure = that of the
// landing particles.
#include "sphworks/core/log.hpp"
#include "sphworks/core/particle_set.hpp"
#include "sphworks/core/triangle_mesh.hpp"
#include "sphworks/post/pressure_map.hpp"
#include "sphworks/post/run_folder.hpp"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace sphworks::io {
class CaseConfig;
}
namespace sphworks::geometry {
class SurfaceDistance;
}

namespace sphworks::post {

/// A lip as the user gives it; coordinates absolute (m).
struct Lip {
  std::string name = "lip";
  std::vector<Vec3> points;          ///< one point, or a polyline along the lip edge
  Vec3 direction = Vec3::UnitX();    ///< launch direction (downstream)
  std::string terrain;               ///< body name; "" : the one body with fluid side up
  double bin_dr = 2, band_dr = 3;
};
/// [post.jet.NAME] of the case; InputError naming the case when it has none of that name.
Lip lip_from_case(const io::CaseConfig& cfg, const std::string& name);
/// The launch point: the point, or the polyline's mid-length point.
Vec3 launch_point(const std::vector<Vec3>& points);

/// The jet's frame and sizes, in the particles' frame.
struct JetFrame {
  Vec3 lip = Vec3::Zero(), axis = Vec3::UnitX(), up = Vec3::UnitZ();
  double bin = 0, band = 0;  ///< m
  double g = 9.81;           ///< gravity's magnitude, m/s^2 (the particles' energy head)
  /// A particle's volume, m^3 (dr^3): the spent water's depth; 0 leaves the layer out.
  double particle_volume = 0;
};
/// InputError when the direction is (nearly) vertical or zero, or gravity is zero.
JetFrame jet_frame(const Vec3& lip, const Vec3& direction, const Vec3& gravity, double bin,
                   double band);

struct JetBin {
  double s = 0;                 ///< bin centre along the axis, m
  Vec3 centroid = Vec3::Zero(); ///< in the particles' frame
  Vec3 velocity = Vec3::Zero(); ///< mean, m/s
  double thickness = 0, width = 0;  ///< m
  std::size_t count = 0;
};

struct Landing {
  std::size_t count = 0;               ///< landing particles
  std::vector<Vec3> footprint;         ///< hull vertices (impact points), counter-clockwise from above
  Vec3 point = Vec3::Zero();           ///< landing point (mean impact point)
  double throw_distance = 0;           ///< m, horizontal, lip to landing point
  double area = 0;                     ///< footprint area (horizontal projection), m^2
  double peak_wall_pressure = 0;       ///< Pa, NaN when unknown
  double peak_fluid_pressure = 0;      ///< Pa, NaN when unknown
};

struct JetResult {
  std::vector<JetBin> centreline;  ///< by increasing s
  Landing landing;
  std::size_t downstream = 0;      ///< fluid particles with s > 0
};

/// How the jet leaves the lip: its first centreline bin, the one that starts at the lip
/// (0 <= s < bin). A sheet leaves a flip bucket below the lip's angle when the bucket does not
/// turn all of it (docs/spillway.md), so the take-off angle is measured, not assumed.
struct Takeoff {
  double speed = 0;   ///< the bin's mean velocity's magnitude, m/s; NaN without that bin
  double angle = 0;   ///< the mean velocity's elevation above the horizontal, degrees (up > 0)
  double height = 0;  ///< the bin's centroid along up, m (particle frame)
};
Takeoff takeoff(const JetResult& r, const JetFrame& frame);

/// The elevation of v above the horizontal, radians (up: the unit vertical); the take-off's
/// angle and a lip direction's launch angle.
double elevation(const Vec3& v, const Vec3& up);

/// The horizontal distance a point launched at `speed` (m/s) and `angle` (radians above the
/// horizontal) travels before it is `drop` m lower, under gravity g: U cos θ (U sin θ +
/// √(U² sin² θ + 2 g drop)) / g; NaN when it never comes that low (a drop below −U² sin² θ / 2g).
double ballistic_range(double speed, double angle, double drop, double g);

/// The terrain: its mesh (normals up) and the distance queries on it, built once.
class Terrain {
 public:
  explicit Terrain(TriangleMesh mesh);
  ~Terrain();
  Terrain(Terrain&&) noexcept;
  /// Signed height of x above the terrain and the terrain's unit normal under it.
  double height(const Vec3& x, Vec3& normal) const;

 private:
  TriangleMesh mesh_;
  std::unique_ptr<geometry::SurfaceDistance> distance_;
};

/// The analysis above on one particle set (positions in the terrain mesh's frame).
/// `terrain_body`: the body index of the terrain's wall particles (for the peak pressure), -1
/// for none; `has_pressure`: whether the set's pressure field is real.
JetResult analyse_jet(const ParticleSet& particles, const JetFrame& frame, const Terrain& terrain,
                      int terrain_body, bool has_pressure);

struct JetOptions {
  SnapshotSelection selection;
  std::filesystem::path out_dir;  ///< default RUN/post
  Lip lip;
  Vec3 gravity{0, 0, -9.81};
};

struct JetReport {
  std::vector<std::filesystem::path> files;
  std::size_t snapshots = 0;
  JetResult last;
};

/// The command: OUT/jet_<NAME>.csv (one row per snapshot: landing point, throw distance,
/// footprint area, peak pressures, take-off speed, angle and height, the ballistic range from
/// that speed, the lip's launch angle and the drop from the take-off height to the landing),
/// OUT/jet_<NAME>_centreline.csv (one row per bin and snapshot), and per snapshot
/// OUT/jet_<NAME>_<NNNNNN>.vtp (the centreline as a polyline with thickness, width, velocity,
/// count; the footprint as a polygon; the landing point as a vertex) with jet_<NAME>.pvd. CSV coordinates are absolute (local_origin added).
JetReport jet(const std::filesystem::path& run_dir, const JetOptions& options, Log& log);

// ---- VTK (jet_vtk.cpp) -------------------------------------------------------------------------
void write_jet_vtp(const std::filesystem::path& path, const JetResult& r, const Vec3& local_origin,
                   double time);

}  // namespace sphworks::post
