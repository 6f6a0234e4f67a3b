// CAD formats (STEP, IGES, BREP) through gmsh's OpenCASCADE kernel, meshed into triangles.
#include "sphworks/core/error.hpp"
#include "sphworks/geometry/mesh_import.hpp"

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

// gmsh is one global state per process: a session initialises it, and finalises it however
// the call ends, so read_cad_gmsh can be called any number of times. The mutex serialises
// concurrent callers; it guards gmsh's state, not any state of ours.
std::mutex& gmsh_mutex() {
  static std::mutex m;
  return m;
}

class GmshSession {
 public:
  GmshSession() : lock_(gmsh_mutex()) {
    gmsh::initialize(0, nullptr, /*readConfigFiles=*/false);
    // gmsh options outlive finalize (they are static), so every option read_cad_gmsh depends
    // on is set here on each call rather than assumed at its default.
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::option::setNumber("General.Verbosity", 0);
    // OpenCASCADE converts STEP/IGES coordinates from the unit the file declares (usually mm)
    // into metres; BREP files carry no unit and are read as they are.
    gmsh::option::setString("Geometry.OCCTargetUnit", "M");
  }
  ~GmshSession() {
    try {
      gmsh::finalize();
    } catch (...) {  // nothing sensible to do in a destructor
    }
  }
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

 private:
  std::lock_guard<std::mutex> lock_;
};

// OpenCASCADE prints its STEP/IGES parse messages straight to stdout, which gmsh's options
// cannot silence. While a file is read, stdout is sent to a temporary file; the text is kept
// for the error message (a user sees one line, not coloured parser noise) and dropped otherwise.
class StdoutCapture {
 public:
  StdoutCapture() {
    std::cout.flush();
    std::fflush(stdout);
    tmp_ = std::tmpfile();
    saved_ = tmp_ ? ::dup(STDOUT_FILENO) : -1;
    if (saved_ >= 0) ::dup2(::fileno(tmp_), STDOUT_FILENO);
  }
  ~StdoutCapture() { restore(); }
  StdoutCapture(const StdoutCapture&) = delete;
  StdoutCapture& operator=(const StdoutCapture&) = delete;

  /// Restores stdout and returns the first non-empty captured line, escape codes removed.
  std::string restore() {
    if (saved_ < 0) return text_;
    std::cout.flush();
    std::fflush(stdout);
    ::dup2(saved_, STDOUT_FILENO);
    ::close(saved_);
    saved_ = -1;
    std::rewind(tmp_);
    std::string all;
    for (int c; (c = std::fgetc(tmp_)) != EOF;) all.push_back(static_cast<char>(c));
    std::fclose(tmp_);
    tmp_ = nullptr;
    std::string line;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (all[i] == '\x1b') {  // skip an ANSI colour sequence: ESC [ ... final letter
        while (i + 1 < all.size() && !std::isalpha(static_cast<unsigned char>(all[++i]))) {
        }
        continue;
      }
      if (all[i] == '\n') {
        if (line.find_first_not_of(" *") != std::string::npos) break;
        line.clear();
        continue;
      }
      line.push_back(all[i]);
    }
    const auto a = line.find_first_not_of(" *"), b = line.find_last_not_of(" *");
    text_ = a == std::string::npos ? "" : line.substr(a, b - a + 1);
    return text_;
  }

 private:
  std::FILE* tmp_ = nullptr;
  int saved_ = -1;
  std::string text_;
};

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

}  // namespace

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
