#pragma once
// The surface-set HDF5 file (docs/file-format.md): each solid body's triangle mesh, with
// outward normals, its name and which side the fluid is on. Written by sph-mesh2particles,
// read by sph-wall, sph-post and the wall-crossing check.
#include "sphworks/core/triangle_mesh.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace sphworks::io {

inline constexpr int kSurfaceFormatMajor = 1;
inline constexpr int kSurfaceFormatMinor = 0;

/// Which side of a body's surface the fluid is on. In the file every body's triangles are
/// wound so that the right-hand normal points INTO THE FLUID: out of a closed obstacle
/// (Outside, the box), into a container (Inside, the tank), upwards for terrain (Up).
enum class FluidSide { Outside, Inside, Up };
std::string_view fluid_side_name(FluidSide s);

struct SurfaceBody {
  std::string name;
  FluidSide fluid_side = FluidSide::Outside;
  bool closed = true;            ///< watertight (volume-bounding) surface
  TriangleMesh mesh;             ///< normals point into the fluid (see FluidSide)
  std::vector<std::string> open_faces;  ///< e.g. {"+z"} for a tank without lid (informative)
};

struct SurfaceSet {
  std::vector<SurfaceBody> bodies;
  double dr = 0.0;
  std::string case_name;
  std::string creator;
  Vec3 local_origin = Vec3::Zero();
  std::string crs;
};

void write_surface_file(const std::filesystem::path& path, const SurfaceSet& s);
SurfaceSet read_surface_file(const std::filesystem::path& path);

}  // namespace sphworks::io
