#pragma once
// Pressure maps on the solid surfaces (docs/post.md "pressure-map"): the pressure of a body's
// wall particles carried onto that body's surface mesh from surfaces.h5, per snapshot, and the
// extremes over a series of snapshots (peak loads, and the lowest pressure: cavitation risk on a
// flip bucket).
//
// Interpolation (a Shepard average, zeroth-order consistent: a uniform pressure is reproduced
// exactly, a linear one exactly where the wall particles are symmetric about the vertex):
//
//   p(v) = sum_w V_w p_w W(|v - x_w|) / sum_w V_w W(|v - x_w|)
//
// over the WALL particles w (kind wall, not fictitious) of the same body (particle field `body`
// = the body's index in surfaces.h5) within the kernel support of the vertex v that face the
// vertex's side: n_w·n_v > -1/2, n_w the particle's normal, n_v the vertex's angle-weighted
// normal (so a vertex on one face of a thin plate never reads the other face's pressure, while
// the faces meeting at an edge or a corner all count there). W is the
// interpolation kernel at h = alpha dr; V_w the wall particle's sampling volume (area x layer
// spacing), or 1 where no volume is known (then a plain kernel-weighted mean: the wall lattice
// is uniform on planar patches, so the difference is small). A vertex with no wall particle of
// its body within the support reads NaN (no data; ParaView draws it in its NaN colour).
//
// The meshes of surfaces.h5 are what the geometry gave: a box has 12 triangles, whose 8
// vertices would make a map useless. They are first refined (refine_mesh) so that no edge is
// longer than dr; the map lives on the refined mesh's vertices.
#include "sphworks/core/log.hpp"
#include "sphworks/core/particle_set.hpp"
#include "sphworks/core/triangle_mesh.hpp"
#include "sphworks/io/particle_file.hpp"
#include "sphworks/post/run_folder.hpp"
#include "sphworks/sph/kernels.hpp"

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace sphworks::io {
class CaseConfig;
}

namespace sphworks::post {

// ---- shared by the pressure maps, the discharge and the jet ---------------------------------

/// The kernel that carries particle values onto points: the solver's kernel and h = alpha dr
/// by default (load_post_context), so a map sees what the solver's pressure sums saw.
struct Interpolation {
  sph::KernelName kernel = sph::KernelName::Wendland;
  double alpha = 1.5;  ///< h = alpha dr
};

/// The periodic axes of a run's domain (the case's domain.periodic) and the domain box, in the
/// frame of some local origin (PostContext::domain_frame). Water that crosses a periodic face continues on the other side, so
/// its surface must not be closed there.
struct PeriodicDomain {
  std::array<bool, 3> axes{false, false, false};
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  bool any() const { return axes[0] || axes[1] || axes[2]; }
};

/// What the commands take from the command line about the case and the kernel.
struct CaseOptions {
  std::string case_file;              ///< "" : no case (sections, lips from the command line)
  std::string variant;
  std::vector<std::string> sets;      ///< --set KEY=VALUE overrides
  std::string kernel;                 ///< "" : the case's (or the recommended preset's)
  double alpha = 0;                   ///< 0 : the case's (or the recommended preset's)
  bool interpolates = true;           ///< false: the command uses no kernel (not logged)
};

/// The case (null without --case) and the kernel resolved: --kernel/--alpha when given, else
/// the case's solver.kernel and solver.alpha as sph-solve resolves them (the case's preset
/// filling what the case leaves at its default; the bounding box of RUN/surfaces.h5 stands
/// for a domain the case does not give), else the
/// `recommended` preset's Wendland, alpha 1.5 (logged, so a run made otherwise is not read
/// silently with another kernel). InputError for an unknown kernel name or alpha <= 0.
struct PostContext {
  std::shared_ptr<const io::CaseConfig> config;
  Interpolation interpolation;
  /// The case's domain.periodic axes and its domain box, in the frame of `domain_frame` (the
  /// run's surfaces.h5 local origin; zero without one). No case: no periodic axis.
  PeriodicDomain periodic;
  Vec3 domain_frame = Vec3::Zero();
};
PostContext load_post_context(const CaseOptions& options, const std::filesystem::path& run_dir,
                              Log& log);

/// A snapshot read for post-processing, positions moved into the frame of `frame_origin` (the
/// surface set's local origin): x_frame = x_file + (file origin - frame origin).
/// Fields that the snapshot left out (output.fields) and that a command needs are filled from
/// the run's own inputs where they cannot have changed: `body`, `volume` and `normal` of wall
/// particles from RUN/walls.h5, `mass` of fluid particles from RUN/fluid.h5 (by id; a single mass when
/// fluid.h5 holds one mass for all). What is still missing is refused (InputError naming the
/// snapshot, the field and the fix: add it to output.fields).
struct SnapshotData {
  io::ParticleFile file;
  bool has_volume = false;  ///< wall volumes known (snapshot or walls.h5)
  bool has_normal = false;  ///< wall normals known (snapshot or walls.h5)
};

/// What a command needs of each snapshot.
struct FieldNeeds {
  bool pressure = false, velocity = false, density = false;
  bool fluid_mass = false;  ///< fluid mass (from fluid.h5 when absent)
  bool wall_body = false;   ///< body of wall particles (from walls.h5 when absent)
  std::string command;      ///< for messages: "pressure-map"
};

/// Reads the run's walls.h5 / fluid.h5 once, on first need, to fill absent fields.
class SnapshotReader {
 public:
  SnapshotReader(std::filesystem::path run_dir, Vec3 frame_origin, FieldNeeds needs);
  SnapshotData read(const std::filesystem::path& snapshot);

 private:
  void load_walls();
  void load_fluid();
  std::filesystem::path run_dir_;
  Vec3 frame_origin_;
  FieldNeeds needs_;
  bool walls_loaded_ = false, fluid_loaded_ = false;
  std::vector<std::uint64_t> wall_ids_;  // sorted, parallel to wall_body_/wall_volume_
  std::vector<std::int32_t> wall_body_;
  std::vector<double> wall_volume_;
  std::vector<Vec3> wall_normal_;
  std::vector<std::uint64_t> fluid_ids_;  // sorted, parallel to fluid_mass_
  std::vector<double> fluid_mass_;
  bool fluid_uniform_ = false;
};

/// A name (body, section, lip) as part of a file name: letters, digits, '_', '-', '.' kept,
/// anything else '_'.
std::string file_name_part(const std::string& name);
/// "snap_000012.h5" -> "000012" (other names: their stem), for the per-snapshot outputs.
std::string snapshot_tag(const std::filesystem::path& snapshot);

/// Writes a ParaView collection (.pvd) of `files` (relative to the .pvd's folder) at `times`,
/// atomically.
void write_pvd(const std::filesystem::path& path,
               const std::vector<std::pair<double, std::string>>& time_file);

// ---- the pressure map ------------------------------------------------------------------------

/// Refines `mesh` until no edge is longer than `max_edge`: each pass splits every edge longer
/// than it at its midpoint (a shared edge once, so the mesh stays conforming: no hanging node)
/// and re-triangulates each triangle by its split edges (1 split: 2 triangles; 2: 3, by the
/// shorter diagonal; 3: 4). Original vertices keep their indices and positions, new vertices
/// lie on the original triangles (the surface is unchanged), the winding is kept. Adaptive: a
/// fine part of the mesh is left alone (a uniform subdivision such as VTK's
/// vtkLinearSubdivisionFilter refines everything by the coarsest triangle). Throws Error when
/// max_edge <= 0.
TriangleMesh refine_mesh(const TriangleMesh& mesh, double max_edge);

/// Angle-weighted vertex normals of a mesh (unit; zero for an unused vertex).
std::vector<Vec3> vertex_normals(const TriangleMesh& mesh);

/// Wall particles of one body: positions in the mesh's frame, pressure, volume (1 if unknown),
/// normals (empty when unknown: then no facing test).
struct WallSamples {
  std::vector<Vec3> position;
  std::vector<double> pressure;
  std::vector<double> volume;
  std::vector<Vec3> normal;
};

/// The Shepard map above at `points` (with their normals, or none: no facing test): p per
/// point (NaN without a wall particle in the support) and how many wall particles contributed.
/// Throws Error when h <= 0.
struct MapValues {
  std::vector<double> p;
  std::vector<int> samples;
};
MapValues shepard_map(const std::vector<Vec3>& points, const WallSamples& walls,
                      sph::KernelName kernel, double h,
                      const std::vector<Vec3>* point_normals = nullptr);

/// Per-vertex extremes over a series of maps; NaN values (no data) are skipped.
struct PressureExtremes {
  std::vector<double> p_max, p_min, t_max, t_min;  ///< Pa, Pa, s, s; NaN until a value came
  void add(const std::vector<double>& p, double time);
};

struct PressureMapOptions {
  SnapshotSelection selection;
  std::filesystem::path out_dir;  ///< default RUN/post
  Interpolation interpolation;
};

struct PressureMapBodyReport {
  std::string name;
  std::size_t vertices = 0, triangles = 0;     ///< of the refined mesh
  std::size_t input_triangles = 0;
  std::size_t wall_particles = 0;              ///< of the first snapshot
  std::size_t dry_vertices = 0;                ///< no data in the last snapshot
  double p_max = 0, p_min = 0, t_max = 0, t_min = 0;  ///< over all vertices and snapshots
  std::filesystem::path summary;
};

struct PressureMapReport {
  std::vector<PressureMapBodyReport> bodies;
  std::size_t snapshots = 0;
  std::vector<std::filesystem::path> files;  ///< every file written
};

/// The command: RUN/surfaces.h5 and the selected snapshots of RUN/out in, per body and snapshot
/// OUT/pressure_<body>_<NNNNNN>.vtp (point data p, samples), per body pressure_<body>.pvd (the
/// series for ParaView), pressure_<body>_summary.vtp (p_max, p_min, t_p_max, t_p_min) and
/// pressure_<body>_mesh.vtp (the refined mesh). Bodies without wall particles are skipped with a
/// warning. InputError for a missing surfaces.h5, a snapshot without pressure, no wall particle
/// at all.
PressureMapReport pressure_maps(const std::filesystem::path& run_dir,
                                const PressureMapOptions& options, Log& log);

// ---- VTK (pressure_map_vtk.cpp, the only file of the maps that includes VTK) ----------------

/// Named point-data arrays of a surface map, one value per mesh vertex.
struct PointArray {
  std::string name;
  const std::vector<double>* values = nullptr;
};

/// Writes `mesh` as a .vtp (triangles, cell data `normal`), point data `arrays`, field data
/// TimeValue (when `time` is finite), local_origin, dr, body; atomically.
void write_surface_map_vtp(const std::filesystem::path& path, const TriangleMesh& mesh,
                           const std::vector<PointArray>& arrays, const std::string& body,
                           const Vec3& local_origin, double dr, double time);

}  // namespace sphworks::post
