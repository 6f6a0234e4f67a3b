// read_mesh: the checks common to every format, and dispatch to the library that reads it.
#include "sphworks/geometry/mesh_import.hpp"

#include "sphworks/core/error.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <string>

namespace sphworks::geometry {
namespace {

const char* const kMeshExt[] = {".stl", ".obj", ".ply"};
const char* const kCadExt[] = {".step", ".stp", ".iges", ".igs", ".brep"};

std::string lower_extension(const std::filesystem::path& file) {
  std::string e = file.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

bool in(const std::string& e, const char* const (&list)[3]) {
  return std::find(std::begin(list), std::end(list), e) != std::end(list);
}
bool in(const std::string& e, const char* const (&list)[5]) {
  return std::find(std::begin(list), std::end(list), e) != std::end(list);
}

std::string supported_list() {
  std::string s;
  for (const char* e : kMeshExt) s += std::string(s.empty() ? "" : " ") + e;
  for (const char* e : kCadExt) s += std::string(" ") + e;
  return s;
}

// Index of the first triangle using vertex v, for a message that helps find the bad spot.
std::size_t first_triangle_of(const TriangleMesh& m, std::size_t v) {
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (auto i : m.triangles[t])
      if (i == v) return t;
  return m.triangles.size();
}

}  // namespace

bool is_supported_mesh_file(const std::filesystem::path& file) {
  const std::string e = lower_extension(file);
  return in(e, kMeshExt) || in(e, kCadExt);
}

TriangleMesh read_mesh(const std::filesystem::path& file, const ImportOptions& options) {
  const std::string name = file.string();
  const std::string e = lower_extension(file);
  const bool cad = in(e, kCadExt);
  if (!cad && !in(e, kMeshExt))
    throw InputError(input_message(name, "", "unsupported geometry format '" + e + "'",
                                   "use one of " + supported_list()));
  if (!(options.scale > 0) || !std::isfinite(options.scale))
    throw InputError(input_message(name, "", "scale must be a positive number",
                                   "set the geometry's scale > 0"));
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw InputError(input_message(name, "", "geometry file not found",
                                   "check the path (relative paths start at the case file)"));
  if (std::filesystem::file_size(file, ec) == 0)
    throw InputError(input_message(name, "", "geometry file is empty (0 bytes)",
                                   "export the geometry again"));
  if (cad && !(options.cad_mesh_size > 0))
    throw InputError(input_message(name, "", "a CAD file needs a surface mesh size",
                                   "set the geometry's mesh_size (m) > 0"));

  // gmsh meshes in the file's units, so the size is given there: size_m / scale.
  TriangleMesh m = cad ? detail::read_cad_gmsh(file, options.cad_mesh_size / options.scale)
                       : detail::read_mesh_assimp(file);

  if (m.triangles.empty())
    throw InputError(input_message(name, "", "the file holds no triangles",
                                   "export surfaces (not points, lines or an empty scene)"));
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    if (!m.vertices[v].allFinite()) {
      std::ostringstream what;
      what << "vertex " << v << " (of triangle " << first_triangle_of(m, v)
           << ") has a non-finite coordinate (" << m.vertices[v].x() << ", " << m.vertices[v].y()
           << ", " << m.vertices[v].z() << ")";
      throw InputError(input_message(name, "", what.str(), "repair the mesh"));
    }
  if (options.scale != 1.0)
    for (auto& v : m.vertices) v *= options.scale;
  return m;
}

}  // namespace sphworks::geometry
