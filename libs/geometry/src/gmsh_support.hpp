#pragma once
// gmsh inside sphworks::geometry (internal): one session per use of gmsh's global state, and
// the surface mesh of the current model as triangles. Used by the CAD import and by the
// spillway generator.
#include "sphworks/core/triangle_mesh.hpp"

#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <string>

namespace sphworks::geometry::detail {

/// gmsh is one global state per process: a session initialises it and finalises it however
/// the call ends, so gmsh can be used any number of times. The mutex serialises concurrent
/// callers; it guards gmsh's state, not any state of ours.
std::mutex& gmsh_mutex();
class GmshSession {
 public:
  GmshSession();
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;

 private:
  std::lock_guard<std::mutex> lock_;
};

// OpenCASCADE prints its STEP/IGES messages straight to stdout, which gmsh's options cannot
// silence. While a file is read or written, stdout is sent to a temporary file; the text is
// kept for an error message (a user sees one line, not coloured parser noise) and dropped
// otherwise.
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


/// Meshes the surfaces of gmsh's current model with one uniform edge length `mesh_size` and
/// returns the triangles (`name` for messages).
TriangleMesh mesh_current_model(const std::string& name, double mesh_size);

}  // namespace sphworks::geometry::detail
