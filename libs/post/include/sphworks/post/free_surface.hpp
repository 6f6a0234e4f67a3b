#pragma once
// The free surface of a snapshot (design §2 sph-post, §5b; docs/post.md "surface"): the
// iso-surface phi_f = level (0.5) of the kernel-interpolated FLUID fraction, the same phi_f as
// the solver's height probes (docs/probes.md):
//
//   phi_f(p) = sum_f V_f W(|p - x_f|),  V_f = m_f / rho_f, over FLUID particles f only
//
// (walls and fictitious particles never count), W the run's kernel at h = alpha dr. phi_f is
// ~1 inside water and ~0.5 on a flat free surface; since walls do not count it is also ~0.5
// where water touches a wall, so the iso-surface is the closed skin of each water body, lying
// about dr/2 beyond the fluid's outermost layer there (read water levels on its horizontal
// parts).
//
// How it is computed (free_surface.cpp explains each step): phi_f is sampled on a regular
// grid of spacing `spacing`, cut into tiles; a coarse pass (step <= dr) classifies the grid,
// phi_f is then evaluated exactly only in a narrow band of coarse cells around the level and
// filled with 0 or 1 elsewhere; each tile is contoured with VTK's vtkFlyingEdges3D
// (free_surface_vtk.cpp, the only VTK translation unit of this feature) and the tiles are
// merged into one watertight triangle mesh. VTK stays out of this header.
#include "sphworks/core/particle_set.hpp"
#include "sphworks/io/particle_file.hpp"
#include "sphworks/post/pressure_map.hpp"
#include "sphworks/post/run_folder.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/sph/kernels.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace sphworks {
class Log;
}

namespace sphworks::post {

/// Candidate particles of a block of grid nodes (scratch, reused between blocks): the first
/// `n` entries of each array are valid (the arrays only grow, so refilling allocates nothing).
struct FractionCandidates {
  std::size_t n = 0;
  std::vector<double> x, y, z, v, ux, uy, uz;
  void clear() { n = 0; }
};

/// phi_f of one particle set's fluid particles, ready for point and grid queries. Keeps a
/// cell-sorted copy of the fluid particles (positions, V = m/rho, velocities). Fluid particles
/// with a non-finite position or a volume that is not finite and positive are left out and
/// counted (a snapshot of a run that blew up still gives the surface of the rest).
class FluidFraction {
 public:
  /// `with_velocity`: also keep velocities for Shepard means (sample()).
  FluidFraction(const ParticleSet& ps, sph::KernelName kernel, double h, bool with_velocity);
  ~FluidFraction();
  FluidFraction(const FluidFraction&) = delete;
  FluidFraction& operator=(const FluidFraction&) = delete;

  sph::KernelName kernel() const { return kernel_; }
  double h() const { return h_; }
  /// Kernel support radius (phi_f is exactly 0 farther than this from every fluid particle).
  double support() const { return support_; }
  bool has_velocity() const { return with_velocity_; }
  /// Fluid particles used, and fluid particles left out (non-finite position or volume).
  std::size_t used() const { return x_.size(); }
  std::size_t skipped() const { return skipped_; }
  bool empty() const { return x_.empty(); }
  /// Bounding box of the used particles (undefined when empty()).
  const Vec3& lo() const { return lo_; }
  const Vec3& hi() const { return hi_; }

  /// phi_f(p). Equal to solver::fluid_fraction on the same set to round-off (tested).
  double at(const Vec3& p) const;
  /// phi_f(p) and the Shepard mean of the fluid velocity sum_f V_f u_f W / phi_f (0 where
  /// phi_f = 0; zero without velocities).
  struct Sample {
    double fraction = 0;
    Vec3 velocity = Vec3::Zero();
  };
  Sample sample(const Vec3& p) const;

  /// The particles that can reach a point of the box [a, b]: every used particle within the
  /// support of it (and a few more), in storage order. A particle's contribution to a point
  /// depends on the point only, and the candidates come in one fixed order, so a node's value
  /// is the same bit for bit whichever block it is evaluated in.
  void collect(const Vec3& a, const Vec3& b, FractionCandidates& out) const;
  /// True when some used particle may lie within the support of the box [a, b] (cheap: cell
  /// counts only; false means phi_f = 0 exactly on the box).
  bool any_near(const Vec3& a, const Vec3& b) const;

 private:
  void cell_range(const Vec3& a, const Vec3& b, int lo[3], int hi[3]) const;

  sph::KernelName kernel_;
  double h_, support_;
  bool with_velocity_;
  std::size_t skipped_ = 0;
  Vec3 lo_ = Vec3::Zero(), hi_ = Vec3::Zero();
  std::vector<double> x_, y_, z_, v_, ux_, uy_, uz_;  // cell-sorted, structure of arrays
  std::unique_ptr<spatial::CellGrid> grid_;
};

/// The fluid particles of `ps` and, along each periodic axis of `d`, the images (shifted by one
/// period) of those within `reach` of a face, placed beyond the opposite face; axis by axis, so
/// that images of images fill the edges and corners. Non-fluid particles are left out (phi_f
/// counts fluid only). Throws sphworks::Error when a periodic axis has no positive period.
ParticleSet with_periodic_images(const ParticleSet& ps, const PeriodicDomain& d, double reach);

/// The sampling grid and its band.
struct GridOptions {
  double spacing = 0;     ///< node spacing, m (> 0)
  double coarse = 0;      ///< target step of the coarse classification, m (the run's dr); the
                          ///< step used is the largest multiple of spacing not above it (at
                          ///< least spacing); 0: the spacing itself
  double level = 0.5;     ///< iso-value of phi_f, in (0, 1)
  bool full = false;      ///< evaluate every node of every tile near the fluid exactly (no
                          ///< band, no fill): the reference the band is tested against
  int tile_cells = 32;    ///< grid cells per tile edge (rounded to a multiple of the coarse step)
  /// Along its periodic axes the grid spans the domain [lo, hi] (rounded up to whole coarse
  /// steps) instead of the padded bounding box: give the field the images of
  /// with_periodic_images, and the surface ends open at the faces, continuing across them.
  PeriodicDomain periodic;
};

/// Where the grid lies. Node (i, j, k) is at origin + (i, j, k) * spacing, 0 <= i <= cells[0].
struct GridLayout {
  Vec3 origin = Vec3::Zero();
  double spacing = 0;
  std::array<std::int64_t, 3> cells{0, 0, 0};  ///< grid cells per axis (multiples of step)
  int step = 1;                                ///< coarse step, in grid cells
  int tile_cells = 0;                          ///< grid cells per tile edge (multiple of step)
  std::array<std::int64_t, 3> tiles{0, 0, 0};  ///< tiles per axis
  std::size_t num_tiles() const {
    return static_cast<std::size_t>(tiles[0] * tiles[1] * tiles[2]);
  }
};

/// The grid of a field: the fluid's bounding box grown by support + spacing (so the outermost
/// nodes have phi_f = 0 and the surface is closed), cells rounded up to whole coarse steps;
/// along a periodic axis of o.periodic, the domain's extent.
/// An empty field gives a layout without tiles. Throws sphworks::Error on options out of range.
GridLayout grid_layout(const FluidFraction& f, const GridOptions& o);

/// One sampled tile: nodes [first, first + nodes - 1] of the grid (tiles share their boundary
/// nodes, with equal values), values x fastest.
struct GridTile {
  std::size_t index = 0;                        ///< linear tile index (x fastest)
  std::array<std::int64_t, 3> first{0, 0, 0};   ///< grid index of the tile's first node
  std::array<int, 3> nodes{0, 0, 0};
  std::vector<float> fraction;                  ///< phi_f, or the fill 0 / 1 off the band
  std::vector<float> velocity;                  ///< 3 per node (Shepard mean); empty without
  std::vector<std::uint8_t> exact;              ///< 1 where fraction was evaluated exactly
};

struct BandStats {
  std::size_t tiles = 0, active_tiles = 0, band_tiles = 0;
  std::size_t coarse_nodes = 0;   ///< coarse nodes evaluated
  std::size_t band_cells = 0;     ///< coarse cells in the band
  std::size_t exact_nodes = 0;    ///< grid nodes evaluated exactly (tile seams counted twice)
  double classify_s = 0, sample_s = 0;
};

/// Samples phi_f (and velocities when the field has them) on every tile that may hold the
/// surface and hands each to `sink`, one call at a time (inside an OpenMP critical section;
/// tiles come in any order, GridTile::index tells which). Parallel over tiles (OpenMP); each
/// node's value is independent of the thread count and the schedule.
BandStats sample_band(const FluidFraction& f, const GridLayout& layout, const GridOptions& o,
                      const std::function<void(GridTile&)>& sink);

/// A triangulated free surface.
struct SurfaceMesh {
  std::vector<Vec3> points;                          ///< m, the particles' (local) frame
  std::vector<std::array<std::int64_t, 3>> triangles;///< wound so the normal points out of
                                                     ///< the water (right-hand rule)
  std::vector<Vec3> normals;                         ///< unit, per point, out of the water
  std::vector<Vec3> velocity;                        ///< m/s per point; empty without
};

struct SurfaceStats {
  std::size_t fluid = 0, skipped = 0;
  GridLayout layout;
  BandStats band;
  double contour_s = 0, merge_s = 0;
};

/// The iso-surface phi_f = o.level of the field (VTK: vtkFlyingEdges3D per tile, then
/// vtkStaticCleanPolyData to merge the tile seams exactly and vtkPolyDataNormals). Empty when
/// the field is.
SurfaceMesh extract_free_surface(const FluidFraction& f, const GridOptions& o,
                                 SurfaceStats* stats = nullptr);

/// Provenance written with a surface (field data of the .vtp).
struct SurfaceInfo {
  io::ParticleMetadata meta;  ///< the snapshot's: time, step, dr, case, local origin, crs
  sph::KernelName kernel = sph::KernelName::Wendland;
  double h = 0, spacing = 0, level = 0.5;
};

/// Writes `mesh` as a VTK XML PolyData file (triangles; float32 points, point data "Normals"
/// and "velocity"), atomically. Field data: TimeValue, step, local_origin, dr, case_name, crs,
/// kernel, h, spacing, level.
void write_surface_vtp(const std::filesystem::path& path, const SurfaceMesh& mesh,
                       const SurfaceInfo& info);

// ---- the command: every selected snapshot of a run ----------------------------------------

struct SurfaceRunOptions {
  SnapshotSelection selection;
  /// The kernel: the command resolves it like the other sph-post commands (--case, --kernel,
  /// --alpha; load_post_context in pressure_map.hpp), by default the recommended preset's.
  sph::KernelName kernel = sph::KernelName::Wendland;
  double alpha = 1.5;      ///< h = alpha dr
  double spacing = 0;      ///< m; 0: dr / 2
  double level = 0.5;
  std::filesystem::path out_dir;  ///< empty: RUN_DIR/post/surface
  /// The case's periodic axes, with the domain in the frame of `periodic_frame` (a local origin;
  /// the surfaces are drawn in the first selected snapshot's frame).
  PeriodicDomain periodic;
  Vec3 periodic_frame = Vec3::Zero();
};

/// Writes OUT/surface_NNNNNN.vtp for every selected snapshot out/snap_NNNNNN.h5 and
/// OUT/surface.pvd (the series, for ParaView), all atomically; one progress line per snapshot
/// on `log`. Fluid masses a snapshot left out come from RUN/fluid.h5 (SnapshotReader,
/// pressure_map.hpp); points are in the first selected snapshot's local frame. InputError (one
/// line, naming the file or option) for options out of range, a snapshot without density or
/// without a mass to be found, or a bad run folder. Returns the files written.
std::vector<std::filesystem::path> write_surface_series(const std::filesystem::path& run_dir,
                                                        const SurfaceRunOptions& o, Log& log);


}  // namespace sphworks::post
