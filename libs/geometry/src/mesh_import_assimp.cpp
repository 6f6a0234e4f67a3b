// Mesh formats (STL, OBJ, PLY) through assimp.
#include "sphworks/core/error.hpp"
#include "sphworks/geometry/mesh_import.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cstdint>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <unordered_map>

namespace sphworks::geometry::detail {
namespace {

std::string lower_extension(const std::filesystem::path& file) {
  std::string e = file.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

// assimp tells a binary STL from an ASCII one by its size (84 + 50 n bytes); a truncated binary
// STL then fails that test and, if its free-form 80-byte header happens to start with "solid",
// is parsed as ASCII text and may come back as a partial or empty mesh without an error. So
// the size is checked here first, for every file that is not plain ASCII text.
void check_binary_stl_size(const std::filesystem::path& file) {
  const auto size = std::filesystem::file_size(file);
  std::ifstream in(file, std::ios::binary);
  char head[512] = {};
  in.read(head, sizeof head);
  const auto got = static_cast<std::size_t>(in.gcount());
  std::size_t p = 0;
  while (p < got && std::isspace(static_cast<unsigned char>(head[p]))) ++p;
  const bool says_solid = got >= p + 5 && std::strncmp(head + p, "solid", 5) == 0;
  const bool text = std::all_of(head, head + got, [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u == '\n' || u == '\r' || u == '\t' || (u >= 32 && u < 127);
  });
  if (says_solid && text) return;  // ASCII STL: assimp parses it and reports its errors
  if (size < 84)
    throw InputError(input_message(file.string(), "",
                                   "not an ASCII STL and too short for a binary STL (" +
                                       std::to_string(size) + " bytes, the header alone is 84)",
                                   "export the STL again"));
  std::uint32_t n = 0;
  std::memcpy(&n, head + 80, 4);  // little-endian on every platform sphworks targets
  const std::uint64_t expected = 84 + 50ull * n;
  if (size != expected)
    throw InputError(input_message(
        file.string(), "",
        "truncated or corrupt binary STL: header declares " + std::to_string(n) +
            " triangles, so expected " + std::to_string(expected) + " bytes, actual " +
            std::to_string(size),
        "export the STL again (a copy may have been cut short)"));
}

// assimp 5.2's PLY parser loops forever on some malformed headers (an element count that is
// not a number, a header without end_header) and reads past the end of a truncated binary
// body. The header is small and line-based, so its shape is checked here before assimp sees
// the file, and a binary body shorter than the header's elements need is refused; everything
// else is assimp's to judge.
std::size_t ply_type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" ||
      t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

void check_ply_header(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  std::size_t bytes = 0;
  bool first = true, binary = false, sizes_known = true;
  // Smallest body the declared elements need: fixed properties, and lists of at least 3
  // items (a face is a polygon).
  std::uintmax_t body_min = 0, element_count = 0;
  auto bad = [&](const std::string& what) {
    return InputError(input_message(file.string(), "", "corrupt PLY header: " + what,
                                    "export the PLY again"));
  };
  while (std::getline(in, line) && bytes < (1u << 16)) {
    bytes += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (first) {
      if (line != "ply" && line != "PLY") return;  // assimp reports the bad magic number
      first = false;
      continue;
    }
    std::istringstream words(line);
    std::string kw;
    words >> kw;
    if (kw == "end_header") {
      const auto size = std::filesystem::file_size(file);
      if (binary && sizes_known && size < bytes + body_min)
        throw InputError(input_message(
            file.string(), "",
            "truncated binary PLY: the header's elements need at least " +
                std::to_string(bytes + body_min) + " bytes, the file has " + std::to_string(size),
            "export the PLY again (a copy may have been cut short)"));
      return;
    }
    if (kw == "format") {
      std::string f;
      words >> f;
      binary = f.rfind("binary", 0) == 0;
    } else if (kw == "element") {
      std::string name, count;
      words >> name >> count;
      if (count.empty() || !std::all_of(count.begin(), count.end(),
                                        [](unsigned char c) { return std::isdigit(c); }))
        throw bad("'" + line + "' has no element count");
      element_count = std::stoull(count);
    } else if (kw == "property") {
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type;
        const auto c = ply_type_size(count_type), i = ply_type_size(item_type);
        sizes_known = sizes_known && c && i;
        body_min += element_count * (c + 3 * i);
      } else {
        const auto t = ply_type_size(type);
        sizes_known = sizes_known && t;
        body_min += element_count * t;
      }
    }
  }
  if (!first) throw bad("no end_header line");
}

void check_finite(const std::filesystem::path& file, const aiScene* scene) {
  for (unsigned k = 0; k < scene->mNumMeshes; ++k) {
    const aiMesh* a = scene->mMeshes[k];
    for (unsigned v = 0; v < a->mNumVertices; ++v) {
      const aiVector3D& p = a->mVertices[v];
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) continue;
      unsigned face = 0;
      while (face < a->mNumFaces &&
             std::find(a->mFaces[face].mIndices,
                       a->mFaces[face].mIndices + a->mFaces[face].mNumIndices,
                       v) == a->mFaces[face].mIndices + a->mFaces[face].mNumIndices)
        ++face;
      std::string what = "vertex " + std::to_string(v) + " (of triangle " + std::to_string(face) +
                         (scene->mNumMeshes > 1 ? ", mesh " + std::to_string(k) : "") +
                         ") has a non-finite coordinate (" + std::to_string(p.x) + ", " +
                         std::to_string(p.y) + ", " + std::to_string(p.z) + ")";
      throw InputError(input_message(file.string(), "", what, "repair the mesh"));
    }
  }
}

struct Collector {
  const aiScene* scene;
  TriangleMesh out;
  void node(const aiNode* n, const aiMatrix4x4& parent) {
    const aiMatrix4x4 m = parent * n->mTransformation;
    for (unsigned k = 0; k < n->mNumMeshes; ++k) mesh(scene->mMeshes[n->mMeshes[k]], m);
    for (unsigned c = 0; c < n->mNumChildren; ++c) node(n->mChildren[c], m);
  }
  void mesh(const aiMesh* a, const aiMatrix4x4& m) {
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned v = 0; v < a->mNumVertices; ++v) {
      const aiVector3D p = m * a->mVertices[v];
      out.vertices.emplace_back(p.x, p.y, p.z);
    }
    // Points and lines (faces of 1 or 2 indices) are not surface: skipped.
    for (unsigned f = 0; f < a->mNumFaces; ++f) {
      const aiFace& face = a->mFaces[f];
      if (face.mNumIndices != 3) continue;
      out.triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
};

// Merges vertices with bitwise-identical coordinates across the whole scene. assimp joins
// only within one mesh, so the seams between an OBJ's groups would stay open; downstream
// CGAL steps need the shared vertices to see a closed surface.
void weld_identical(TriangleMesh& m) {
  struct Hash {
    std::size_t operator()(const Vec3& v) const {
      std::uint64_t h = 1469598103934665603ull;
      for (int i = 0; i < 3; ++i) {
        std::uint64_t b;
        const double d = v[i] == 0.0 ? 0.0 : v[i];  // -0 and +0 are one point
        std::memcpy(&b, &d, 8);
        h = (h ^ b) * 1099511628211ull;
      }
      return static_cast<std::size_t>(h);
    }
  };
  std::unordered_map<Vec3, std::uint32_t, Hash> index;
  index.reserve(m.vertices.size());
  std::vector<std::uint32_t> map(m.vertices.size());
  std::vector<Vec3> kept;
  kept.reserve(m.vertices.size());
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    // A NaN never equals itself: such vertices stay apart, and read_mesh reports them.
    auto [it, inserted] = index.try_emplace(m.vertices[v], static_cast<std::uint32_t>(kept.size()));
    if (inserted) kept.push_back(m.vertices[v]);
    map[v] = it->second;
  }
  for (auto& t : m.triangles)
    for (auto& i : t) i = map[i];
  m.vertices = std::move(kept);
}

}  // namespace

TriangleMesh read_mesh_assimp(const std::filesystem::path& file) {
  const std::string ext = lower_extension(file);
  if (ext == ".stl") check_binary_stl_size(file);
  if (ext == ".ply") check_ply_header(file);
  Assimp::Importer importer;
  // Normals, colours and texture coordinates are dropped before joining, so vertices at one
  // position join even where the file gives each facet its own normal (every STL does).
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS,
                              aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                  aiComponent_COLORS | aiComponent_TEXCOORDS);
  // Nothing that moves, adds or flips geometry (no FixInfacingNormals, no PreTransform).
  const aiScene* scene =
      importer.ReadFile(file.string(), aiProcess_RemoveComponent | aiProcess_Triangulate);
  auto unreadable = [&] {
    return InputError(input_message(
        file.string(), "", std::string("cannot read the mesh: ") + importer.GetErrorString(),
        "check that the file is a valid STL, OBJ or PLY"));
  };
  if (!scene || !scene->mRootNode) throw unreadable();
  // Non-finite vertices are reported before joining: assimp's JoinIdenticalVertices compares
  // by distance, and a NaN vertex may be merged into a finite one and vanish silently.
  check_finite(file, scene);
  scene = importer.ApplyPostProcessing(aiProcess_JoinIdenticalVertices);
  if (!scene) throw unreadable();
  Collector c{scene, {}};
  c.node(scene->mRootNode, aiMatrix4x4());
  weld_identical(c.out);
  return std::move(c.out);
}

}  // namespace sphworks::geometry::detail
