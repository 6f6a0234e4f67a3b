#pragma once
// The wall-crossing check of sph-post, independent of the solver: is every fluid particle on
// the fluid side of every solid body? It reads only the surface set (surfaces.h5, normals into
// the fluid) and particle files, so it catches a solver bug instead of repeating it.
//
// Per body, by its FluidSide and closedness:
//  - closed obstacle (Outside): crossed when strictly inside the mesh (exact CGAL inside test);
//  - closed container (Inside): crossed when outside the mesh (the same test, inverted);
//  - open container (Inside, e.g. a tank without lid) and terrain (Up): crossed when the signed
//    distance to the nearest triangle is negative. The sign is that of (p - q)·n with q the
//    nearest surface point and n the angle-weighted pseudo-normal there (Bærentzen & Aanæs
//    2005: the face normal inside a face, the sum of the adjacent face normals on an edge, the
//    angle-weighted sum at a vertex), which is correct on edges and at corners. When q lies on
//    the surface's open border (an edge with one triangle, or a vertex on such an edge) the
//    particle is beyond the opening (above a tank's rim, past a DEM's extent): not a crossing.
// A crossing deeper than the tolerance is reported with the nearest surface feature: face, edge
// or corner, by how many distinct planes (triangles grouped by normal) are nearest to the
// particle; its location is the point of that feature nearest to the particle.
#include "sphworks/core/particle_set.hpp"
#include "sphworks/io/particle_file.hpp"
#include "sphworks/io/surface_file.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace sphworks::post {

/// Exit code of a check that ran and found a failure (a crossing, a count mismatch); distinct
/// from kExitInput (2, bad input) and kExitRuntime (1).
inline constexpr int kExitCheckFailed = 3;

enum class FeatureKind { Face, Edge, Corner };
std::string_view feature_name(FeatureKind k);

struct CrossingOptions {
  /// Penetrations no deeper than this (m) are not reported (0: any penetration is).
  double tolerance = 0.0;
  /// Triangles whose distance to a particle is within this of the nearest one (m) count as
  /// equally near when the nearest feature is classified (a particle on the bisector of an edge).
  double feature_tie = 1e-9;
};

struct Crossing {
  std::uint64_t id = 0;        ///< particle id
  std::size_t index = 0;       ///< index in the particle set
  Vec3 position = Vec3::Zero();///< m, in the set's local frame
  std::size_t body = 0;        ///< index into SurfaceSet::bodies
  std::string body_name;
  double depth = 0.0;          ///< signed penetration depth, m: the distance to the surface, > 0
  FeatureKind feature = FeatureKind::Face;
  Vec3 feature_point = Vec3::Zero();  ///< point of the nearest feature nearest to the particle
};

struct CrossingReport {
  std::size_t checked = 0;     ///< fluid particles checked
  std::vector<Crossing> crossings;  ///< ascending by (particle index, body)
  bool clean() const { return crossings.empty(); }
};

/// Checks every owned fluid particle (Kind::Fluid) of `fluid` against every body of `surfaces`
/// (same local frame). Throws InputError when a body has no triangles or a closed body is not a
/// closed polygon mesh.
CrossingReport check_wall_crossings(const io::SurfaceSet& surfaces, const ParticleSet& fluid,
                                    const CrossingOptions& options = {});

/// One line per crossing: "crossing id=ID t=T s body=NAME at (x, y, z) m depth=D m nearest
/// KIND at (x, y, z) m".
std::string crossing_line(const Crossing& c, double time);

/// The count check fluid count(t) = count(0) + inflow - counted outflow.
struct CountCheck {
  std::int64_t initial = 0, inflow = 0, outflow = 0;
  std::int64_t expected = 0, actual = 0;
  bool ok() const { return expected == actual; }
  std::string summary() const;  ///< one line
};

/// Owned fluid particles (Kind::Fluid) of a set.
std::size_t fluid_count(const ParticleSet& p);
CountCheck check_fluid_count(std::size_t initial, std::size_t later, std::uint64_t inflow,
                             std::uint64_t outflow);
/// Reads both particle files (InputError when unreadable) and compares their fluid counts.
CountCheck check_fluid_count(const std::filesystem::path& initial_file,
                             const std::filesystem::path& later_file, std::uint64_t inflow,
                             std::uint64_t outflow);

}  // namespace sphworks::post
