#pragma once
// Stage 2 of the pipeline (sph-wall): the solid surfaces handed over by sph-mesh2particles in,
// the wall and fictitious particles out. The fluid set is read only to check that no fluid
// particle sits closer to a wall particle than the case's clearance; it is never edited.
#include "sphworks/core/log.hpp"
#include "sphworks/geometry/wall_sampling.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/io/particle_file.hpp"
#include "sphworks/io/surface_file.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sphworks::geometry {

/// What the stage needs besides the surfaces: one entry per body, and the lattice.
struct WallStageInput {
  io::SurfaceSet surfaces;
  std::vector<WallBodySpec> specs;
  WallOptions options;
  std::optional<io::ParticleFile> fluid;  ///< for the clearance check and the id base
  double clearance = 0;                   ///< m; fluid closer than this to a wall fails
  std::string fluid_file;                 ///< named in the clearance error
};

struct WallStageResult {
  io::ParticleFile walls;
  WallReport report;
  double seconds = 0;
};

/// Builds the stage input from a case: per-body layers and spacing, lattice origin, periodic
/// axes, clearance. `surfaces` and `fluid` come from the run folder.
WallStageInput wall_input_from_case(const io::CaseConfig& config, io::SurfaceSet surfaces,
                                    std::optional<io::ParticleFile> fluid,
                                    const std::string& fluid_file);

/// `sph-wall --surface FILE`: one body from any mesh, CAD or DEM file the first stage reads, or
/// every body of a surface set (.h5). Closed meshes are repaired and oriented with CGAL, then
/// wound for `side`; a DEM (or side Up) gets upward normals. `side` empty: outside for meshes,
/// up for DEMs, as stored for surface sets.
io::SurfaceSet surfaces_from_file(const std::filesystem::path& file, const std::string& side,
                                  double scale, double dr, double weld);

/// Generates the walls; ids continue after the fluid's next_id so that ids stay unique across
/// the files of a run. Throws InputError when the fluid violates the clearance.
WallStageResult make_walls(const WallStageInput& input, Log& log);

/// The end-of-run summary, per body.
std::string wall_summary_text(const WallStageResult& r, const io::SurfaceSet& surfaces);

}  // namespace sphworks::geometry
