#pragma once
// Internals of wall generation (wall_*.cpp), not installed: surface analysis into planar
// patches and curved regions, the two samplers, a point grid with minimum-image queries, and
// the nearest-feature query of a body's surface (CGAL behind a pimpl).
#include "sphworks/core/particle_set.hpp"
#include "sphworks/core/triangle_mesh.hpp"

#include <Eigen/Geometry>  // cross products

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <unordered_map>
#include <vector>

namespace sphworks::geometry::wall {

/// A mesh with vertices welded by exact position, degenerate triangles dropped, and edge
/// adjacency: what patch grouping and the pseudo-normals need.
struct WeldedMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<Vec3> normals;    ///< unit, per triangle (into the fluid)
  std::vector<double> areas;
  /// For each triangle and local edge e (vertices e, e+1): the neighbouring triangle, or -1 on a
  /// border (or -2 at a non-manifold edge shared by more than two triangles).
  std::vector<std::array<std::int64_t, 3>> neighbours;
};
WeldedMesh weld(const TriangleMesh& mesh);

/// One sample of the wall layer.
struct Sample {
  Vec3 position, normal;
  double area = 0;
  double border_distance = std::numeric_limits<double>::infinity();
  double cell_u = 0, cell_v = 0;  ///< lattice spacings of its patch (0 for curved samples)
};

/// A 2-D lattice in a patch's plane: node (i, j) at o + (ou + (i+1/2) su) u + (ov + (j+1/2) sv) v.
struct PatchFrame {
  Vec3 o, u, v, n;
  double ou = 0, ov = 0, su = 0, sv = 0;
  Vec3 node(std::int64_t i, std::int64_t j) const {
    return o + (ou + (i + 0.5) * su) * u + (ov + (j + 0.5) * sv) * v;
  }
};

struct PlanarPatch {
  std::vector<std::uint32_t> triangles;
  PatchFrame frame;
  std::vector<Sample> samples;
  /// Extension nodes: lattice nodes outside the patch within `reach` of it (fill candidates),
  /// and the in-plane area each stands for: the part of its cell outside the patch plus the
  /// outside parts of the cells of the nearest inside nodes, so that patch and extension
  /// areas tile the plane near the patch (what keeps wedge fill volumes exact off-lattice).
  std::vector<Vec3> extension;
  std::vector<double> extension_area;
};

struct SurfaceAnalysis {
  std::vector<PlanarPatch> planar;
  std::vector<std::vector<std::uint32_t>> curved_regions;
  std::size_t periodic_skipped = 0;
};

struct AnalysisOptions {
  double dr = 0;
  Vec3 lattice_origin = Vec3::Zero();
  std::vector<int> periodic_axes;
  Vec3 domain_min = Vec3::Zero(), domain_max = Vec3::Zero();
  double extension_reach = 0;  ///< in-plane reach of extension nodes (m)
};

/// Groups triangles into planar patches, samples those big enough for a lattice, and returns
/// the rest as connected curved regions. Patches on a periodic domain face are skipped.
SurfaceAnalysis analyse_and_sample_planar(const WeldedMesh& m, const AnalysisOptions& o);

/// Seeded Poisson-disk sampling of a curved region with radius r; candidates within r of the
/// points in `existing` are refused (the planar samples of the same body).
std::vector<Sample> sample_curved(const WeldedMesh& m, const std::vector<std::uint32_t>& region,
                                  double r, std::uint64_t seed, const std::vector<Vec3>& existing);

/// Uniform hash grid of points with minimum-image queries along periodic axes.
class PointGrid {
 public:
  PointGrid(double cell, const std::vector<int>& periodic_axes, const Vec3& lo, const Vec3& hi);
  void insert(const Vec3& p, std::size_t id);
  /// Index of the nearest stored point within r of p and its distance; false when none.
  bool nearest(const Vec3& p, double r, std::size_t& id, double& dist) const;
  bool any_within(const Vec3& p, double r) const {
    std::size_t id;
    double d;
    return nearest(p, r, id, d);
  }
  /// Minimum-image difference a - b.
  Vec3 diff(const Vec3& a, const Vec3& b) const;
  Vec3 wrap(const Vec3& p) const;

 private:
  std::int64_t key(const Vec3& p) const;
  double cell_;
  std::vector<int> axes_;
  Vec3 lo_, len_;
  std::unordered_map<std::int64_t, std::vector<std::pair<Vec3, std::size_t>>> cells_;
};

/// Nearest-feature queries on one body's surface (CGAL AABB tree). The side of a point comes
/// from the angle-weighted pseudo-normal of the nearest feature (face, edge or vertex), which
/// is exact for closed manifold surfaces (Baerentzen & Aanaes 2005).
struct SurfacePoint {
  Vec3 point = Vec3::Zero();  ///< the nearest point of the surface
  double distance = 0;
  bool behind = false;       ///< on the non-fluid side
  bool on_border = false;    ///< nearest feature lies on an open border of the surface
  /// The nearest feature: the interior of `triangle` (0), its edge from vertex a to vertex b
  /// (1), or vertex a (2). Edge and corner fill use it to find which patches meet there.
  int feature = 0;
  std::size_t triangle = 0;
  std::uint32_t a = 0, b = 0;
};
class SurfaceQuery {
 public:
  explicit SurfaceQuery(const WeldedMesh& m);
  ~SurfaceQuery();
  SurfaceQuery(SurfaceQuery&&) noexcept;
  double distance(const Vec3& p) const;
  SurfacePoint classify(const Vec3& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One node of the lattice layout (WallLayout::Lattice): a fluid-lattice node behind a body.
struct LatticeNode {
  Vec3 position, normal;                ///< raw (not wrapped); unit, towards the fluid side
  double depth = 0;                     ///< distance behind the surface (<= 0 in front)
  std::array<std::int64_t, 3> index{};  ///< node origin + (index + 1/2) dr
};

/// The fluid lattice's nodes (o.lattice_origin + (i + 1/2) o.dr) behind the surface of `q`
/// (built on `m`), at a depth in (0, reach), and those in front of it or on it no farther than
/// `front` (the nodes the fluid's clearance removes; depth <= 0 there, normal the way to the
/// fluid), whose nearest feature is not on an open border; on periodic axes only nodes in
/// [domain_min, domain_max) (each node once). In index order.
std::vector<LatticeNode> lattice_nodes(const WeldedMesh& m, const SurfaceQuery& q,
                                       const AnalysisOptions& o, double reach, double front);

}  // namespace sphworks::geometry::wall
