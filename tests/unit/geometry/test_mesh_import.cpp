// Mesh and CAD import: one polyhedron through every mesh format, CAD solids through gmsh, and
// every error case with its message.
#include "sphworks/core/error.hpp"
#include "sphworks/geometry/mesh_import.hpp"
#include "sphworks/geometry/primitives.hpp"
#include "test_files.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

using namespace sphworks;
using namespace sphworks::geometry;
namespace fs = std::filesystem;
using sphworks::test::mesh_area;
using sphworks::test::mesh_volume;

namespace {

// A cube [-1,2] x [0,3] x [0.5,3.5] with a pyramid roof (apex z = 5): side and bottom faces
// split in four about their centres, 24 triangles, 14 vertices, outward winding. Every
// coordinate is a multiple of 0.5, exact in the float32 that STL and assimp use.
TriangleMesh house() {
  const Vec3 lo(-1, 0, 0.5), hi(2, 3, 3.5);
  TriangleMesh m;
  for (int c = 0; c < 8; ++c)
    m.vertices.emplace_back(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(),
                            c & 4 ? hi.z() : lo.z());
  const int faces[5][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}};
  for (const auto& q : faces) {
    const Vec3 centre =
        0.25 * (m.vertices[q[0]] + m.vertices[q[1]] + m.vertices[q[2]] + m.vertices[q[3]]);
    const auto e = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.push_back(centre);
    for (int k = 0; k < 4; ++k)
      m.triangles.push_back({std::uint32_t(q[k]), std::uint32_t(q[(k + 1) % 4]), e});
  }
  const auto apex = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.emplace_back(0.5, 1.5, 5.0);
  const std::uint32_t top[4] = {4, 5, 7, 6};  // counter-clockwise seen from above
  for (int k = 0; k < 4; ++k) m.triangles.push_back({top[k], top[(k + 1) % 4], apex});
  return m;
}

using P = std::array<double, 3>;
P key(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

std::vector<P> vertex_set(const TriangleMesh& m) {
  std::vector<P> s;
  for (const auto& v : m.vertices) s.push_back(key(v));
  std::sort(s.begin(), s.end());
  return s;
}

// Triangles by coordinates, each rotated to start at its smallest corner (orientation kept).
std::vector<std::array<P, 3>> triangle_set(const TriangleMesh& m) {
  std::vector<std::array<P, 3>> s;
  for (const auto& t : m.triangles) {
    std::array<P, 3> c = {key(m.vertices[t[0]]), key(m.vertices[t[1]]), key(m.vertices[t[2]])};
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    s.push_back(c);
  }
  std::sort(s.begin(), s.end());
  return s;
}

// The InputError message of read_mesh, or "" if it did not throw one.
std::string error_of(const fs::path& f, const ImportOptions& o = {}) {
  try {
    read_mesh(f, o);
  } catch (const InputError& e) {
    EXPECT_EQ(sphworks::test::count_lines(e.what()), 1) << e.what();
    EXPECT_NE(std::string(e.what()).find(f.string()), std::string::npos) << e.what();
    return e.what();
  }
  return "";
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(MeshImport, EveryMeshFormatReadsTheSamePolyhedron) {
  const auto dir = sphworks::test::scratch_dir();
  const TriangleMesh ref = house();
  ASSERT_EQ(ref.num_triangles(), 24u);
  ASSERT_NEAR(mesh_volume(ref), 27.0 + 4.5, 1e-12);
  test::write_stl_ascii(dir / "house_ascii.stl", ref);
  test::write_stl_binary(dir / "house_binary.stl", ref);
  test::write_stl_binary(dir / "house_solid_header.stl", ref, /*header_starts_with_solid=*/true);
  test::write_obj(dir / "house.obj", ref);
  test::write_ply(dir / "house.ply", ref);
  for (const char* name :
       {"house_ascii.stl", "house_binary.stl", "house_solid_header.stl", "house.obj", "house.ply"}) {
    SCOPED_TRACE(name);
    const TriangleMesh m = read_mesh(dir / name);
    EXPECT_EQ(m.num_triangles(), 24u);
    EXPECT_EQ(m.num_vertices(), 14u);  // shared vertices joined, also across STL facets
    EXPECT_EQ(vertex_set(m), vertex_set(ref));
    EXPECT_EQ(triangle_set(m), triangle_set(ref));  // same triangles, same winding
    EXPECT_NEAR(mesh_volume(m), 31.5, 1e-12);
  }
}

TEST(MeshImport, ObjGroupsMergeIntoOneClosedMesh) {
  const auto dir = sphworks::test::scratch_dir();
  const TriangleMesh ref = house();
  // Walls and roof as two OBJ groups: assimp makes two meshes, whose shared eaves vertices
  // must be welded into one surface.
  std::string text;
  for (const auto& v : ref.vertices)
    text += "v " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " +
            std::to_string(v.z()) + "\n";
  for (std::size_t t = 0; t < ref.num_triangles(); ++t) {
    if (t == 0) text += "g walls\n";
    if (t == 20) text += "g roof\n";
    const auto& f = ref.triangles[t];
    text += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " +
            std::to_string(f[2] + 1) + "\n";
  }
  sphworks::test::write_text(dir / "groups.obj", text);
  const TriangleMesh m = read_mesh(dir / "groups.obj");
  EXPECT_EQ(m.num_vertices(), 14u);
  EXPECT_EQ(triangle_set(m), triangle_set(ref));
}

TEST(MeshImport, ScaleAndCaseInsensitiveExtension) {
  const auto dir = sphworks::test::scratch_dir();
  test::write_stl_binary(dir / "HOUSE.STL", house());
  ImportOptions o;
  o.scale = 0.001;  // a mesh in millimetres
  const TriangleMesh m = read_mesh(dir / "HOUSE.STL", o);
  EXPECT_NEAR(mesh_volume(m), 31.5e-9, 1e-20);
  Vec3 lo, hi;
  ASSERT_TRUE(m.bounds(lo, hi));
  EXPECT_NEAR(hi.z(), 0.005, 1e-15);
}

TEST(MeshImport, StepAndBrepBoxThroughGmsh) {
  const auto dir = sphworks::test::scratch_dir();
  const Vec3 lo(-0.5, 1.0, 2.0), hi(1.5, 2.0, 3.5);
  const double area = mesh_area(box_mesh(lo, hi));
  test::write_step_box(dir / "box.step", lo, hi);
  test::write_step_box(dir / "box.brep", lo, hi);
  ImportOptions o;
  o.cad_mesh_size = 0.25;
  for (const char* name : {"box.step", "box.brep", "box.step"}) {  // again: gmsh re-initialises
    SCOPED_TRACE(name);
    const TriangleMesh m = read_mesh(dir / name, o);
    EXPECT_GT(m.num_triangles(), 12u * 4);  // meshed at 0.25 m, not two per face
    Vec3 mlo, mhi;
    ASSERT_TRUE(m.bounds(mlo, mhi));
    EXPECT_LT((mlo - lo).norm(), 1e-9 * hi.norm());
    EXPECT_LT((mhi - hi).norm(), 1e-9 * hi.norm());
    EXPECT_NEAR(mesh_area(m), area, 1e-9 * area);
    // Every vertex on the box's surface (one coordinate at a bound).
    for (const auto& v : m.vertices) {
      const double d = std::min({(v - lo).cwiseAbs().minCoeff(), (v - hi).cwiseAbs().minCoeff()});
      ASSERT_LT(d, 1e-9);
    }
  }
  // The edge length follows the requested size: a finer size gives more triangles.
  o.cad_mesh_size = 0.125;
  EXPECT_GT(read_mesh(dir / "box.step", o).num_triangles(), 3u * (12u * 4));
}

TEST(MeshImport, StepSphereNodesLieOnTheSphere) {
  const auto dir = sphworks::test::scratch_dir();
  const Vec3 c(1, 2, 3);
  const double r = 0.5;
  test::write_step_sphere(dir / "ball.stp", c, r);
  ImportOptions o;
  o.cad_mesh_size = 0.05;
  const TriangleMesh m = read_mesh(dir / "ball.stp", o);
  EXPECT_GT(m.num_triangles(), 500u);
  for (const auto& v : m.vertices) ASSERT_NEAR((v - c).norm(), r, 1e-6 * r);
  const double exact = 4 * std::numbers::pi * r * r;
  EXPECT_NEAR(mesh_area(m), exact, 0.02 * exact);  // chords fall inside the sphere
  EXPECT_LT(mesh_area(m), exact);
}

TEST(MeshImport, MissingEmptyAndUnsupportedFiles) {
  const auto dir = sphworks::test::scratch_dir();
  EXPECT_TRUE(has(error_of(dir / "nothing.stl"), "not found"));
  sphworks::test::write_text(dir / "empty.obj", "");
  EXPECT_TRUE(has(error_of(dir / "empty.obj"), "empty (0 bytes)"));
  sphworks::test::write_text(dir / "model.3ds", "x");
  const std::string m = error_of(dir / "model.3ds");
  EXPECT_TRUE(has(m, "unsupported") && has(m, ".stl") && has(m, ".ply") && has(m, ".step") &&
              has(m, ".brep"))
      << m;
  EXPECT_FALSE(is_supported_mesh_file("a.fbx"));
  EXPECT_TRUE(is_supported_mesh_file("a.IGS"));
}

TEST(MeshImport, CorruptFilesNameTheLibraryError) {
  const auto dir = sphworks::test::scratch_dir();
  // assimp's own reason is passed on.
  sphworks::test::write_text(dir / "bad.ply", "this is no PLY file\n");
  const std::string m = error_of(dir / "bad.ply");
  EXPECT_TRUE(has(m, "cannot read the mesh: ") && has(m, "magic")) << m;
  sphworks::test::write_text(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n");
  const std::string obj = error_of(dir / "bad.obj");
  EXPECT_TRUE(has(obj, "cannot read the mesh: ") && has(obj, "index")) << obj;
  // Headers on which assimp 5.2 would hang are refused first.
  sphworks::test::write_text(dir / "count.ply", "ply\nformat ascii 1.0\nelement vertex banana\n");
  EXPECT_TRUE(has(error_of(dir / "count.ply"), "corrupt PLY header: 'element vertex banana'"));
  sphworks::test::write_text(dir / "cut.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  EXPECT_TRUE(has(error_of(dir / "cut.ply"), "no end_header"));
  sphworks::test::write_text(dir / "bad.step", "this is not a STEP file\n");
  ImportOptions o;
  o.cad_mesh_size = 0.1;
  EXPECT_TRUE(has(error_of(dir / "bad.step", o), "gmsh cannot read")) << error_of(dir / "bad.step", o);
  // CAD needs a mesh size.
  test::write_step_box(dir / "box.step", Vec3(0, 0, 0), Vec3(1, 1, 1));
  EXPECT_TRUE(has(error_of(dir / "box.step"), "mesh_size"));
  o.scale = -1;
  EXPECT_TRUE(has(error_of(dir / "box.step", o), "scale"));
}

TEST(MeshImport, TruncatedBinaryStlIsRefused) {
  const auto dir = sphworks::test::scratch_dir();
  for (bool solid : {false, true}) {
    SCOPED_TRACE(solid ? "header starts with solid" : "plain header");
    const fs::path f = dir / (solid ? "cut_solid.stl" : "cut.stl");
    test::write_stl_binary(f, house(), solid);
    ASSERT_EQ(fs::file_size(f), 84u + 50u * 24u);
    fs::resize_file(f, 84 + 50 * 10 + 23);  // cut in the middle of triangle 11
    const std::string m = error_of(f);
    EXPECT_TRUE(has(m, "expected 1284 bytes, actual 607")) << m;
  }
  sphworks::test::write_text(dir / "tiny.stl", "abc");
  EXPECT_TRUE(has(error_of(dir / "tiny.stl"), "too short"));
}

TEST(MeshImport, BinaryPlyReadsAndATruncatedOneIsRefused) {
  const auto dir = sphworks::test::scratch_dir();
  const TriangleMesh m = house();
  // A binary little-endian PLY written here byte by byte: float32 vertices, uchar + int32 faces.
  std::string body;
  auto put = [&body](const auto& v) { body.append(reinterpret_cast<const char*>(&v), sizeof v); };
  for (const auto& v : m.vertices) {
    put(static_cast<float>(v.x()));
    put(static_cast<float>(v.y()));
    put(static_cast<float>(v.z()));
  }
  for (const auto& t : m.triangles) {
    put(static_cast<std::uint8_t>(3));
    for (int k = 0; k < 3; ++k) put(static_cast<std::int32_t>(t[k]));
  }
  const std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                             std::to_string(m.num_vertices()) +
                             "\nproperty float x\nproperty float y\nproperty float z\n"
                             "element face " + std::to_string(m.num_triangles()) +
                             "\nproperty list uchar int vertex_indices\nend_header\n";
  sphworks::test::write_text(dir / "house.ply", header + body);
  EXPECT_EQ(read_mesh(dir / "house.ply").num_triangles(), m.num_triangles());
  // Cut in the middle of the faces: refused before assimp reads past the end.
  sphworks::test::write_text(dir / "cut.ply", header + body.substr(0, body.size() - 40));
  const std::string e = error_of(dir / "cut.ply");
  EXPECT_TRUE(has(e, "truncated binary PLY")) << e;
}

TEST(MeshImport, NoTrianglesAndNonFiniteVertices) {
  const auto dir = sphworks::test::scratch_dir();
  sphworks::test::write_text(dir / "lines.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nl 1 2\nl 2 3\n");
  const std::string lines = error_of(dir / "lines.obj");
  EXPECT_TRUE(has(lines, "no triangles") || has(lines, "cannot read the mesh")) << lines;
  sphworks::test::write_text(dir / "empty_solid.stl", "solid nothing\nendsolid nothing\n");
  const std::string empty = error_of(dir / "empty_solid.stl");
  EXPECT_TRUE(has(empty, "no triangles") || has(empty, "cannot read the mesh")) << empty;

  TriangleMesh bad = house();
  bad.vertices.push_back(Vec3(0.5, std::numeric_limits<double>::quiet_NaN(), 1.0));
  bad.triangles[3][1] = static_cast<std::uint32_t>(bad.vertices.size() - 1);
  test::write_stl_binary(dir / "nan.stl", bad);
  const std::string m = error_of(dir / "nan.stl");
  EXPECT_TRUE(has(m, "non-finite") && has(m, "(of triangle 3)")) << m;
  EXPECT_TRUE(has(m, "vertex ")) << m;
}
