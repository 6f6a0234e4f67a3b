#pragma once
// Stage 1 of the pipeline (sph-mesh2particles): a case's geometry in, the fluid particle set
// and the solid surface set out. The fluid set is owned by this stage alone: its clearance from
// the solid surfaces is decided here and later stages never edit it.
#include "sphworks/core/log.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/io/particle_file.hpp"
#include "sphworks/io/surface_file.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace sphworks::geometry {

/// Per-geometry line of the stage summary.
struct GeometrySummary {
  std::string name, type, role;
  std::size_t triangles = 0;
  double volume = 0;          ///< mesh volume (closed meshes), m^3
  std::string repairs;        ///< what repair changed, "" if nothing
};

struct Mesh2ParticlesResult {
  io::ParticleFile fluid;
  io::SurfaceSet surfaces;
  std::vector<GeometrySummary> geometry;
  double fluid_mesh_volume = 0;       ///< sum of the fluid volumes' mesh volumes, m^3
  std::uint64_t removed_by_clearance = 0, removed_by_solids = 0;
  double seconds = 0;
};

/// Builds the particles and surfaces a case describes. Throws InputError on bad input.
/// Generated pieces (type `spillway`) are also written to `export_dir`/NAME.step and .stl
/// when `export_dir` is not empty.
Mesh2ParticlesResult mesh_to_particles(const io::CaseConfig& config, Log& log,
                                       const std::filesystem::path& export_dir = {});

/// The files a run of the stage writes into `dir`.
struct Mesh2ParticlesOutputs {
  std::filesystem::path fluid_h5, surfaces_h5, fluid_vtu, surfaces_vtp;
};
Mesh2ParticlesOutputs output_paths(const std::filesystem::path& dir);

/// Writes the result (each file atomically); VTK files only when `vtk`.
void write_outputs(const Mesh2ParticlesResult& r, const Mesh2ParticlesOutputs& out, bool vtk,
                   int compression);

/// The human-readable end-of-run summary.
std::string summary_text(const Mesh2ParticlesResult& r);

}  // namespace sphworks::geometry
