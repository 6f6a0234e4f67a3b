// Benchmark: wall particles generated per second by sphworks::geometry::generate_walls for
// ~1M-triangle surfaces, 1 wall + 3 fictitious layers:
//   - a unit box with each face split into 289 x 289 squares (1,002,252 triangles, fluid
//     outside, dr = 0.005 m): six planar patches, lattice sampling; its edges are convex seen
//     from the fluid, so the layers are trimmed there (no wedges);
//   - the same box as a tank (fluid inside, open at the top, 998,560 triangles): concave
//     edges and corners, right-angle wedge fill;
//   - a UV sphere of radius 1 m, 708 x 708 (1,001,112 triangles, dr = 0.01 m): one curved
//     region, Poisson-disk sampling.
// Each is also run with 0 layers (wall layer only) to split the time between sampling and the
// layers (trimming queries, merging, fill).
// Run: ctest --test-dir build -L bench -R bench_walls -V   (Release build)
#include "sphworks/geometry/primitives.hpp"
#include "sphworks/geometry/wall_sampling.hpp"

#include <chrono>
#include <cstdio>
#include <string>

namespace {

using sphworks::TriangleMesh;
using sphworks::Vec3;
namespace g = sphworks::geometry;
namespace io = sphworks::io;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Unit cube [0,1]^3, each face an n x n grid of squares (2 triangles each), outward normals.
// `open_top` leaves out the +z face.
TriangleMesh fine_box(int n, bool open_top) {
  TriangleMesh m;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      if (open_top && axis == 2 && side == 1) continue;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const auto base = static_cast<std::uint32_t>(m.vertices.size());
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          Vec3 p = Vec3::Zero();
          p[axis] = side;
          p[u] = static_cast<double>(i) / n;
          p[v] = static_cast<double>(j) / n;
          m.vertices.push_back(p);
        }
      auto id = [&](int i, int j) { return base + static_cast<std::uint32_t>(j * (n + 1) + i); };
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          // (u, v, axis) is right-handed: counter-clockwise in (u, v) gives +axis normals.
          if (side == 1) {
            m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
          } else {
            m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
            m.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
          }
        }
    }
  return m;
}

void run(const std::string& what, const TriangleMesh& mesh, io::FluidSide side, bool closed, double dr) {
  io::SurfaceSet s;
  io::SurfaceBody b;
  b.name = what;
  b.fluid_side = side;
  b.closed = closed;
  b.mesh = mesh;
  s.bodies = {b};
  s.dr = dr;
  g::WallOptions o;
  o.dr = dr;
  o.lattice_origin = Vec3::Zero();
  std::printf("\n%s: %zu triangles, dr = %g m\n", what.c_str(), mesh.triangles.size(), dr);
  double t_walls = 0;
  for (int layers : {0, 3}) {
    g::WallReport rep;
    const auto t0 = Clock::now();
    const auto ps = g::generate_walls(s, {{what, 0, side, layers, 0.0}}, o, rep);
    const double t = since(t0);
    if (layers == 0) t_walls = t;
    const auto& r = rep.bodies[0];
    std::printf("  %d layers: %zu wall + %zu fictitious (%zu fill, %zu trimmed, %zu merged) in %.2f s: "
                "%.3g wall particles/s, %.3g particles/s\n",
                layers, r.wall, r.fictitious, r.fill, r.trimmed, r.merged, t, r.wall / t,
                static_cast<double>(ps.size()) / t);
    if (layers == 3)
      std::printf("  layers, merge and fill: %.2f s of %.2f s (%.0f %%)\n", t - t_walls, t,
                  100.0 * (t - t_walls) / t);
  }
}

}  // namespace

int main() {
  std::printf("bench_walls: generate_walls on ~1M-triangle surfaces, 1 wall + 3 layers (and 0 layers)\n");
  TriangleMesh box = fine_box(289, false);
  run("fine box (fluid outside)", box, io::FluidSide::Outside, true, 0.005);
  TriangleMesh tank = fine_box(316, true);  // 5 faces x 316^2 x 2 = 998,560 triangles
  g::flip_winding(tank);
  run("fine tank (fluid inside, open top)", tank, io::FluidSide::Inside, false, 0.005);
  run("UV sphere (fluid outside)", g::uv_sphere_mesh(Vec3::Zero(), 1.0, 708, 708), io::FluidSide::Outside, true, 0.01);
  return 0;
}
