// Benchmark: one snapshot of about 1 M fluid particles to its free surface (sph-post surface's
// library path: read, FluidFraction, band sampling, vtkFlyingEdges3D per tile, seam merge and
// normals, .vtp write) on a grid of spacing dr/2; the target is under 10 s on the 2
// cores of the CI machine. Prints the time of each phase, on 2 and on 1 OpenMP thread(s).
//
// Scene (dr = 0.01 m, Wendland C2, h = 1.5 dr, the recommended preset): a 2.4 x 1.2 m tank of
// water whose surface is a standing wave 0.36 m deep +- 0.08 m (columns of lattice particles,
// jittered by up to 0.2 dr, densities +-1 %), a spray of 20,000 loose droplets above it, and a
// floor and four side walls of 3 layers of wall particles (not counted by the fluid fraction,
// but read and skipped as in a real snapshot). The snapshot is written first (not timed).
// Each row is the best of 3 runs (or of the count given as the first argument). Exit code 1
// when the 2-thread total is 10 s or more.
// Run: ctest --test-dir build -L bench -R bench_free_surface -V   (Release build)
#include "sphworks/io/particle_file.hpp"
#include "sphworks/post/free_surface.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <random>
#include <sys/resource.h>
#include <unistd.h>

namespace {

using sphworks::Kind;
using sphworks::ParticleSet;
using sphworks::Vec3;
namespace post = sphworks::post;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// CPU time of the process so far (all threads), s: on a shared machine the wall times above
// include waiting for a core, the CPU time does not.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

constexpr double kDr = 0.01;
constexpr int kNx = 240, kNy = 120;

ParticleSet scene() {
  ParticleSet ps;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> j(-0.2, 0.2), d(-0.01, 0.01);
  auto add = [&](const Vec3& x, Kind k, const Vec3& u) {
    const std::size_t n = ps.size();
    ps.resize(n + 1);
    ps.id[n] = n;
    ps.kind[n] = k;
    ps.position[n] = x;
    ps.velocity[n] = u;
    ps.density[n] = 1000 * (1 + (k == Kind::Fluid ? d(rng) : 0.0));
    ps.mass[n] = 1000 * kDr * kDr * kDr;
  };
  ps.reserve(1200000);
  for (int i = 0; i < kNx; ++i)
    for (int jj = 0; jj < kNy; ++jj) {
      const double x = (i + 0.5) * kDr, y = (jj + 0.5) * kDr;
      const double top = 0.36 + 0.08 * std::sin(2 * M_PI * x / 1.2) * std::cos(2 * M_PI * y / 1.2);
      const Vec3 u(0.5 * std::cos(2 * M_PI * x / 1.2), 0, 0.3);
      for (int k = 0; (k + 0.5) * kDr < top; ++k)
        add(kDr * Vec3(i + 0.5 + j(rng), jj + 0.5 + j(rng), k + 0.5 + j(rng)), Kind::Fluid, u);
    }
  std::uniform_real_distribution<double> sx(0, kNx * kDr), sy(0, kNy * kDr), sz(0.46, 0.7);
  for (int n = 0; n < 20000; ++n) add(Vec3(sx(rng), sy(rng), sz(rng)), Kind::Fluid, Vec3(1, 0, 2));
  for (int k = -3; k < 60; ++k)
    for (int jj = -3; jj < kNy + 3; ++jj)
      for (int i = -3; i < kNx + 3; ++i) {
        if (i >= 0 && i < kNx && jj >= 0 && jj < kNy && k >= 0) continue;
        add(kDr * Vec3(i + 0.5, jj + 0.5, k + 0.5), k < 0 ? Kind::Wall : Kind::Fictitious, Vec3::Zero());
      }
  return ps;
}

struct Times {
  double read = 0, field = 0, classify = 0, sample = 0, contour = 0, merge = 0, write = 0, total = 0, cpu = 0;
  std::size_t fluid = 0, triangles = 0, exact = 0, band_tiles = 0, tiles = 0, coarse = 0;
  double grid_nodes = 0;
};

Times run_once(const fs::path& snap, const fs::path& vtp) {
  Times t;
  const auto t_all = Clock::now();
  const double cpu0 = cpu_seconds();
  auto t0 = Clock::now();
  const auto file = sphworks::io::read_particle_file(snap);
  t.read = since(t0);
  t0 = Clock::now();
  const post::FluidFraction f(file.particles, sphworks::sph::KernelName::Wendland, 1.5 * kDr, true);
  t.field = since(t0);
  post::GridOptions g;
  g.spacing = kDr / 2;
  g.coarse = kDr;
  post::SurfaceStats st;
  const auto mesh = post::extract_free_surface(f, g, &st);
  t0 = Clock::now();
  post::SurfaceInfo info;
  info.meta = file.meta;
  info.h = 1.5 * kDr;
  info.spacing = g.spacing;
  post::write_surface_vtp(vtp, mesh, info);
  t.write = since(t0);
  t.total = since(t_all);
  t.cpu = cpu_seconds() - cpu0;
  t.classify = st.band.classify_s;
  t.sample = st.band.sample_s;
  t.contour = st.contour_s;
  t.merge = st.merge_s;
  t.fluid = f.used();
  t.triangles = mesh.triangles.size();
  t.exact = st.band.exact_nodes;
  t.band_tiles = st.band.band_tiles;
  t.tiles = st.band.tiles;
  t.coarse = st.band.coarse_nodes;
  t.grid_nodes = 1;
  for (int a = 0; a < 3; ++a) t.grid_nodes *= static_cast<double>(st.layout.cells[a] + 1);
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  // Each row is the best (by total) of `reps` runs: the machine is shared.
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const fs::path dir = fs::temp_directory_path() / ("bench_free_surface_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const ParticleSet ps = scene();
  std::size_t fluid = 0;
  for (auto k : ps.kind) fluid += k == Kind::Fluid;
  sphworks::io::ParticleMetadata meta;
  meta.dr = kDr;
  meta.time = 1.0;
  meta.case_name = "bench";
  sphworks::io::write_particle_file(dir / "snap_000100.h5", ps, meta);
  std::printf("bench_free_surface: %zu particles (%zu fluid), dr = %g m, Wendland h = 1.5 dr, "
              "spacing dr/2, %d threads available\n",
              ps.size(), fluid, kDr, omp_get_max_threads());
  std::printf("%7s %6s %6s %8s %8s %8s %8s %6s %7s %7s | %9s %11s %10s\n", "threads", "read",
              "field", "classify", "sample", "(contour)", "merge", "write", "total", "cpu", "triangles",
              "exact nodes", "band tiles");
  int code = 0;
  const int max_threads = omp_get_max_threads();
  for (const int threads : {2, 1}) {
    omp_set_num_threads(threads);
    Times t;
    for (int r = 0; r < reps; ++r) {
      const Times x = run_once(dir / "snap_000100.h5", dir / "surface_000100.vtp");
      if (r == 0 || x.total < t.total) t = x;
    }
    std::printf("%7d %6.2f %6.2f %8.2f %8.2f %8.2f %8.2f %6.2f %7.2f %7.2f | %9zu %11zu %5zu/%zu\n",
                threads, t.read, t.field, t.classify, t.sample, t.contour, t.merge, t.write,
                t.total, t.cpu, t.triangles, t.exact, t.band_tiles, t.tiles);
    if (threads == 2 && t.total >= 10) code = 1;
    if (threads == 1)
      std::printf("grid: %.3g nodes, %zu coarse nodes evaluated, %zu exact nodes, %zu triangles\n",
                  t.grid_nodes, t.coarse, t.exact, t.triangles);
  }
  omp_set_num_threads(max_threads);
  std::printf("(sample includes the contouring of each tile, done one tile at a time while the "
              "other threads sample; wall times in s; cpu: CPU time of all threads)\n");
  if (code) std::printf("FAILED: the 2-thread total is not under 10 s\n");
  fs::remove_all(dir);
  return code;
}
