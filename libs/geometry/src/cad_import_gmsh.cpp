// CAD formats (STEP, IGES, BREP) through gmsh's OpenCASCADE kernel, meshed into triangles.
#include "sphworks/core/error.hpp"
#include "sphworks/geometry/mesh_import.hpp"
#include "gmsh_support.hpp"

#include <gmsh.h>

#include <cctype>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <stdexcept>
#include <unistd.h>
#include <string>
#include <unordered_map>

namespace sphworks::geometry::detail {
namespace {

std::string last_gmsh_error(const std::string& fallback) {
  std::string e;
  try {
    gmsh::logger::getLastError(e);
  } catch (...) {
  }
  return e.empty() ? fallback : e;
}

TriangleMesh mesh_surfaces(const std::string& name, double mesh_size) {
  {
    StdoutCapture capture;
    try {
      gmsh::open(name);
    } catch (...) {
      const std::string said = capture.restore();
      if (said.empty()) throw;
      throw std::runtime_error("OpenCASCADE: " + said);
    }
  }
  return mesh_current_model(name, mesh_size);
}

}  // namespace

std::mutex& gmsh_mutex() {
  static std::mutex m;
  return m;
}

GmshSession::GmshSession() : lock_(gmsh_mutex()) {
  gmsh::initialize(0, nullptr, /*readConfigFiles=*/false);
  // gmsh options outlive finalize (they are static), so every option this code depends on
  // is set here on each call rather than assumed at its default.
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::option::setNumber("General.Verbosity", 0);
  // OpenCASCADE converts STEP/IGES coordinates from the unit the file declares (usually mm)
  // into metres; BREP files carry no unit and are read as they are.
  gmsh::option::setString("Geometry.OCCTargetUnit", "M");
}

GmshSession::~GmshSession() {
  try {
    gmsh::finalize();
  } catch (...) {  // nothing sensible to do in a destructor
  }
}

TriangleMesh mesh_current_model(const std::string& name, double mesh_size) {
  // One uniform edge length: the wall sampling downstream wants even triangles, and no
  // curvature or CAD point size may override the case's choice.
  gmsh::option::setNumber("Mesh.MeshSizeMax", mesh_size);
  gmsh::option::setNumber("Mesh.MeshSizeMin", mesh_size);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  gmsh::option::setNumber("Mesh.RecombineAll", 0);  // triangles, never quads
  gmsh::model::mesh::generate(2);

  std::vector<std::size_t> node_tags;
  std::vector<double> coords, param;
  gmsh::model::mesh::getNodes(node_tags, coords, param, -1, -1, /*includeBoundary=*/false,
                              /*returnParametricCoord=*/false);
  std::unordered_map<std::size_t, std::size_t> where;  // node tag -> position in node_tags
  where.reserve(node_tags.size());
  for (std::size_t i = 0; i < node_tags.size(); ++i) where.emplace(node_tags[i], i);

  std::vector<std::size_t> elem_tags, elem_nodes;
  gmsh::model::mesh::getElementsByType(/*3-node triangle=*/2, elem_tags, elem_nodes);

  // Node tags become indices in first-use order; nodes on curves and points that no triangle
  // uses are left out.
  TriangleMesh m;
  std::unordered_map<std::size_t, std::uint32_t> index;
  auto vertex = [&](std::size_t tag) {
    auto [it, inserted] = index.try_emplace(tag, static_cast<std::uint32_t>(m.vertices.size()));
    if (inserted) {
      const auto w = where.find(tag);
      if (w == where.end())
        throw Error(name + ": gmsh returned a triangle with unknown node " + std::to_string(tag));
      const double* c = &coords[3 * w->second];
      m.vertices.emplace_back(c[0], c[1], c[2]);
    }
    return it->second;
  };
  m.triangles.reserve(elem_tags.size());
  for (std::size_t e = 0; e + 2 < elem_nodes.size(); e += 3)
    m.triangles.push_back({vertex(elem_nodes[e]), vertex(elem_nodes[e + 1]),
                           vertex(elem_nodes[e + 2])});
  return m;
}

TriangleMesh read_cad_gmsh(const std::filesystem::path& file, double mesh_size) {
  const std::string name = file.string();
  const std::string fix = "check that the file is a valid STEP, IGES or BREP export";
  GmshSession session;
  // gmsh reports errors by throwing (General.AbortOnError = 2 under the API): a std::string
  // in gmsh 4.8, a std::exception in other versions.
  try {
    return mesh_surfaces(name, mesh_size);
  } catch (const Error&) {
    throw;
  } catch (const std::string& e) {
    throw InputError(input_message(name, "", "gmsh cannot read or mesh the CAD file: " + e, fix));
  } catch (const std::exception& e) {
    throw InputError(
        input_message(name, "", std::string("gmsh cannot read or mesh the CAD file: ") + e.what(),
                      fix));
  } catch (...) {
    throw InputError(input_message(
        name, "", "gmsh cannot read or mesh the CAD file: " + last_gmsh_error("unknown error"),
        fix));
  }
}

}  // namespace sphworks::geometry::detail
