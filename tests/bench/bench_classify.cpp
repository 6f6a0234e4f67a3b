// Benchmark: lattice nodes classified per second by the column scan of sphworks::geometry
// (fill_lattice over one Solid) against UV spheres of ~100k and ~1M triangles, ~200^3 nodes
// over the bounding box, 1 and 2 threads; and, for contrast, the per-node exact test
// (CGAL::Side_of_triangle_mesh through Solid::inside) on a sample of the same nodes.
// Run: ctest --test-dir build -L bench -R bench_classify -V   (Release build)
#include "sphworks/geometry/fill.hpp"
#include "sphworks/geometry/mesh_repair.hpp"
#include "sphworks/geometry/solid.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace {

using sphworks::TriangleMesh;
using sphworks::Vec3;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Latitude-longitude sphere: 2 n_lon (n_lat - 1) triangles, counter-clockwise from outside.
TriangleMesh uv_sphere(double R, int n_lat, int n_lon) {
  using std::numbers::pi;
  TriangleMesh m;
  m.vertices.emplace_back(0, 0, R);
  for (int i = 1; i < n_lat; ++i)
    for (int j = 0; j < n_lon; ++j) {
      const double th = pi * i / n_lat, ph = 2 * pi * j / n_lon;
      m.vertices.emplace_back(R * std::sin(th) * std::cos(ph), R * std::sin(th) * std::sin(ph),
                              R * std::cos(th));
    }
  m.vertices.emplace_back(0, 0, -R);
  const auto south = static_cast<std::uint32_t>(m.vertices.size() - 1);
  auto ring = [&](int i, int j) { return static_cast<std::uint32_t>(1 + (i - 1) * n_lon + j % n_lon); };
  for (int j = 0; j < n_lon; ++j) m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < n_lat; ++i)
    for (int j = 0; j < n_lon; ++j) {
      const auto a0 = ring(i, j), a1 = ring(i, j + 1), b0 = ring(i + 1, j), b1 = ring(i + 1, j + 1);
      m.triangles.push_back({a0, b0, b1});
      m.triangles.push_back({a0, b1, a1});
    }
  for (int j = 0; j < n_lon; ++j) m.triangles.push_back({south, ring(n_lat - 1, j + 1), ring(n_lat - 1, j)});
  return m;
}

void run(int n_lat, int n_lon) {
  namespace g = sphworks::geometry;
  const double R = 1.0;
  const TriangleMesh mesh = uv_sphere(R, n_lat, n_lon);
  const double volume = g::mesh_volume(mesh);
  auto t0 = Clock::now();
  const g::Solid solid(mesh);
  const double setup = since(t0);
  std::printf("\nUV sphere %d x %d: %zu triangles; Solid setup (Surface_mesh, AABB tree, KD tree) %.3f s\n",
              n_lat, n_lon, solid.num_triangles(), setup);

  g::FillRequest rq;
  const double dr = 2 * R / 200;  // 200 nodes across the bounding box
  rq.lattice = g::Lattice{Vec3(0.37, 0.61, 0.13) * dr, dr};  // generic offset: no symmetric ties
  rq.fluid_volumes = {&solid};
  rq.box_min = solid.bbox_min();
  rq.box_max = solid.bbox_max();
  for (int threads : {1, 2}) {
    rq.threads = threads;
    const g::FillResult r = g::fill_lattice(rq);
    std::printf("  column scan, %d thread%s: %llu nodes in %.3f s = %.3g nodes/s; inside %zu "
                "(volume error %+.3f %%), fallback columns %llu, exact node tests %llu\n",
                threads, threads > 1 ? "s" : " ", static_cast<unsigned long long>(r.scanned),
                r.seconds, r.scanned / r.seconds, r.positions.size(),
                100 * (r.positions.size() * dr * dr * dr - volume) / volume,
                static_cast<unsigned long long>(r.fallback_columns),
                static_cast<unsigned long long>(r.exact_node_tests));
  }

  // The classification alone (no output positions), one thread: what the fill adds on top.
  const auto range = g::nodes_in_box(rq.lattice, rq.box_min, rq.box_max);
  {
    std::vector<double> z;
    for (auto k = range.lo[2]; k <= range.hi[2]; ++k) z.push_back(rq.lattice.coord(2, k));
    std::vector<std::uint8_t> in;
    std::uint64_t nodes = 0, inside = 0;
    t0 = Clock::now();
    for (auto i = range.lo[0]; i <= range.hi[0]; ++i)
      for (auto j = range.lo[1]; j <= range.hi[1]; ++j) {
        solid.classify_column(rq.lattice.coord(0, i), rq.lattice.coord(1, j), z, in);
        for (auto b : in) inside += b;
        nodes += z.size();
      }
    const double t = since(t0);
    std::printf("  classify_column alone, 1 thread: %llu nodes in %.3f s = %.3g nodes/s (inside %llu)\n",
                static_cast<unsigned long long>(nodes), t, nodes / t,
                static_cast<unsigned long long>(inside));
  }

  // Per-node exact test on every 101st node of the same lattice (one thread).
  std::uint64_t n = 0, inside = 0, idx = 0;
  t0 = Clock::now();
  for (auto i = range.lo[0]; i <= range.hi[0]; ++i)
    for (auto j = range.lo[1]; j <= range.hi[1]; ++j)
      for (auto k = range.lo[2]; k <= range.hi[2]; ++k)
        if (idx++ % 101 == 0) {
          inside += solid.inside(rq.lattice.node(i, j, k));
          ++n;
        }
  const double t = since(t0);
  std::printf("  per-node Side_of_triangle_mesh, 1 thread: %llu nodes in %.3f s = %.3g nodes/s "
              "(inside fraction %.4f)\n",
              static_cast<unsigned long long>(n), t, n / t, double(inside) / double(n));
}

}  // namespace

int main() {
  std::printf("bench_classify: lattice inside classification, ~200^3 nodes over the bbox\n");
  run(224, 224);  // 99,904 triangles
  run(708, 708);  // 1,001,112 triangles
  return 0;
}
