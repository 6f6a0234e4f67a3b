// The free surface (libs/post/include/sphworks/post/free_surface.hpp; docs/post.md "surface"):
// the fluid fraction against the solver's own (probes), the still-tank level read back from the
// .vtp with VTK's reader, the narrow band against the full grid, watertight tile seams, thread
// independence, and refusals. Measured numbers are printed ("[surface] ...") and quoted in
// docs/post.md.
#include "sphworks/core/error.hpp"
#include "sphworks/core/particle_set.hpp"
#include "sphworks/post/free_surface.hpp"
#include "sphworks/solver/probes.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/sph/kernels.hpp"
#include "test_support.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <omp.h>
#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <utility>
#include <vector>

namespace {

using sphworks::Kind;
using sphworks::ParticleSet;
using sphworks::Vec3;
namespace post = sphworks::post;
namespace sph = sphworks::sph;

constexpr double kDr = 0.01;
constexpr double kRho0 = 1000.0;

struct KernelCase {
  sph::KernelName kernel;
  double alpha;
};
// The presets' kernels (seed: quartic 1.5, dualsphysics: cubic sqrt 3, recommended: Wendland
// 1.5) and the sharpest the probes test (cubic 1.0).
const KernelCase kKernels[] = {{sph::KernelName::Quartic, 1.5},
                               {sph::KernelName::Cubic, 1.7320508075688772},
                               {sph::KernelName::Wendland, 1.5},
                               {sph::KernelName::Cubic, 1.0}};

void add(ParticleSet& ps, const Vec3& x, Kind kind, double volume, const Vec3& u) {
  const std::size_t i = ps.size();
  ps.resize(i + 1);
  ps.id[i] = i;
  ps.kind[i] = kind;
  ps.position[i] = x;
  ps.velocity[i] = u;
  ps.density[i] = kRho0;
  ps.mass[i] = kRho0 * volume;
  ps.pressure[i] = kind == Kind::Fluid ? 0.0 : 1e9;  // walls hold nonsense: must not count
}

/// A still tank: nx * ny * nz fluid particles at ((i + 1/2) dr, ...) above z = 0, inside three
/// lattice layers of wall particles (floor and four sides, open top) that hold a velocity of
/// their own. The expected level is nz dr (top layer + dr/2).
ParticleSet still_tank(int nx, int ny, int nz, const Vec3& u, bool walls = true) {
  ParticleSet ps;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        add(ps, kDr * Vec3(i + 0.5, j + 0.5, k + 0.5), Kind::Fluid, kDr * kDr * kDr, u);
  if (!walls) return ps;
  for (int k = -3; k < nz + 4; ++k)
    for (int j = -3; j < ny + 3; ++j)
      for (int i = -3; i < nx + 3; ++i) {
        const bool inside = i >= 0 && i < nx && j >= 0 && j < ny && k >= 0;
        if (inside) continue;
        add(ps, kDr * Vec3(i + 0.5, j + 0.5, k + 0.5), k < 0 ? Kind::Wall : Kind::Fictitious,
            kDr * kDr * kDr, Vec3(5, -7, 9));
      }
  return ps;
}

post::GridOptions grid(double spacing = kDr / 2) {
  post::GridOptions g;
  g.spacing = spacing;
  g.coarse = kDr;
  g.level = 0.5;
  return g;
}

post::SurfaceInfo info_for(const KernelCase& k, double spacing) {
  post::SurfaceInfo info;
  info.meta.dr = kDr;
  info.meta.time = 0.25;
  info.meta.step = 7;
  info.meta.case_name = "still";
  info.kernel = k.kernel;
  info.h = k.alpha * kDr;
  info.spacing = spacing;
  return info;
}

vtkSmartPointer<vtkPolyData> read_vtp(const std::filesystem::path& p) {
  vtkNew<vtkXMLPolyDataReader> r;
  r->SetFileName(p.c_str());
  r->Update();
  return r->GetOutput();
}

// Edges of a triangle mesh and how many triangles use each.
std::map<std::pair<std::int64_t, std::int64_t>, int> edge_use(const post::SurfaceMesh& m) {
  std::map<std::pair<std::int64_t, std::int64_t>, int> e;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const auto a = t[k], b = t[(k + 1) % 3];
      ++e[{std::min(a, b), std::max(a, b)}];
    }
  return e;
}

void expect_same_mesh(const post::SurfaceMesh& a, const post::SurfaceMesh& b, const char* what) {
  ASSERT_EQ(a.points.size(), b.points.size()) << what;
  ASSERT_EQ(a.triangles.size(), b.triangles.size()) << what;
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.points.size(); ++i) differ += a.points[i] != b.points[i];
  for (std::size_t i = 0; i < a.triangles.size(); ++i) differ += a.triangles[i] != b.triangles[i];
  for (std::size_t i = 0; i < a.velocity.size() && i < b.velocity.size(); ++i)
    differ += a.velocity[i] != b.velocity[i];
  EXPECT_EQ(differ, 0u) << what;
}

// ---- the field: the solver's definition ---------------------------------------------------

TEST(FluidFraction, EqualsTheSolversFluidFraction) {
  // A disordered block over walls: jittered positions, varied densities and velocities.
  ParticleSet ps = still_tank(10, 8, 6, Vec3::Zero());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> j(-0.3, 0.3);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind[i] != Kind::Fluid) continue;
    ps.position[i] += kDr * Vec3(j(rng), j(rng), j(rng));
    ps.density[i] = kRho0 * (1 + 0.05 * j(rng));
    ps.velocity[i] = Vec3(j(rng), 2 * j(rng), 1 + j(rng));
  }
  // The solver's sampler wants the set sorted into its own cell grid (fluid and walls).
  sphworks::spatial::Box box;
  box.lo = Vec3::Constant(-0.1);
  box.hi = Vec3::Constant(0.2);
  double worst = 0, worst_u = 0;
  for (const KernelCase& k : kKernels) {
    const double h = k.alpha * kDr;
    const post::FluidFraction f(ps, k.kernel, h, true);
    EXPECT_EQ(f.used(), 10u * 8 * 6);
    sphworks::spatial::CellGrid g(box, f.support());
    ParticleSet sorted = ps;
    g.build(sorted.position, sorted.id);
    sorted.permute(g.order());
    std::mt19937 pr(11);
    std::uniform_real_distribution<double> px(-0.04, 0.14), pz(-0.04, 0.1);
    for (int n = 0; n < 400; ++n) {
      const Vec3 p(px(pr), px(pr) * 0.8, pz(pr));
      const double mine = f.at(p);
      const double theirs = sphworks::solver::fluid_fraction(sorted, g, k.kernel, h, p);
      worst = std::max(worst, std::abs(mine - theirs));
      EXPECT_NEAR(mine, theirs, 1e-12) << "at " << p.transpose();
      const auto s = sphworks::solver::fluid_sample(sorted, g, k.kernel, h, p);
      if (s.wet()) worst_u = std::max(worst_u, (f.sample(p).velocity - s.velocity).norm());
    }
  }
  EXPECT_LT(worst_u, 1e-12);
  std::printf("[surface] phi_f vs solver::fluid_fraction: max |diff| %.2g; velocity %.2g m/s\n",
              worst, worst_u);
}

TEST(FluidFraction, SkipsWhatCannotCount) {
  ParticleSet ps = still_tank(4, 4, 4, Vec3::Zero(), false);
  ps.position[3] = Vec3(NAN, 0, 0);
  ps.density[5] = 0;  // V = m / 0
  ps.velocity[6] = Vec3(0, INFINITY, 0);
  const post::FluidFraction with_u(ps, sph::KernelName::Wendland, 1.5 * kDr, true);
  EXPECT_EQ(with_u.used(), 61u);
  EXPECT_EQ(with_u.skipped(), 3u);
  const post::FluidFraction without_u(ps, sph::KernelName::Wendland, 1.5 * kDr, false);
  EXPECT_EQ(without_u.skipped(), 2u);  // velocity not asked for: it cannot poison anything
  EXPECT_THROW(post::FluidFraction(ps, sph::KernelName::Wendland, 0.0, false), sphworks::Error);
}

// ---- acceptance: the still tank -------------------------------------------------------------

TEST(FreeSurface, StillTankLevelFromTheVtp) {
  const auto dir = sphworks::test::scratch_dir();
  const int nx = 24, ny = 16, nz = 12;
  const Vec3 u0(0.25, -0.5, 0.125);
  const ParticleSet ps = still_tank(nx, ny, nz, u0);
  const double level = nz * kDr;
  for (const KernelCase& k : kKernels) {
    const double h = k.alpha * kDr;
    const post::FluidFraction f(ps, k.kernel, h, true);
    post::SurfaceStats st;
    const auto mesh = post::extract_free_surface(f, grid(), &st);
    ASSERT_GT(mesh.triangles.size(), 100u);
    const auto path = dir / ("still_" + std::string(sph::kernel_name(k.kernel)) + ".vtp");
    post::write_surface_vtp(path, mesh, info_for(k, kDr / 2));

    const auto pd = read_vtp(path);
    ASSERT_EQ(pd->GetNumberOfPoints(), static_cast<vtkIdType>(mesh.points.size()));
    ASSERT_EQ(pd->GetNumberOfPolys(), static_cast<vtkIdType>(mesh.triangles.size()));
    EXPECT_EQ(pd->GetPolys()->GetMaxCellSize(), 3);
    vtkDataArray* n = pd->GetPointData()->GetNormals();
    vtkDataArray* u = pd->GetPointData()->GetArray("velocity");
    ASSERT_TRUE(n && u);
    EXPECT_DOUBLE_EQ(pd->GetFieldData()->GetArray("TimeValue")->GetTuple1(0), 0.25);
    EXPECT_DOUBLE_EQ(pd->GetFieldData()->GetArray("h")->GetTuple1(0), h);

    // The horizontal part: points whose normal is within 25 degrees of +z, 2h or more from
    // the walls' inner faces (x = 0, nx dr; y = 0, ny dr), in the top half.
    double sum2 = 0, worst = 0, worst_u = 0, lowest_nz = 1;
    std::size_t count = 0;
    for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i) {
      double x[3];
      pd->GetPoint(i, x);
      const double* nv = n->GetTuple3(i);
      if (nv[2] < std::cos(25 * M_PI / 180) || x[2] < level / 2) continue;
      if (x[0] < 2 * h || x[0] > nx * kDr - 2 * h || x[1] < 2 * h || x[1] > ny * kDr - 2 * h)
        continue;
      const double d = x[2] - level;
      sum2 += d * d;
      worst = std::max(worst, std::abs(d));
      lowest_nz = std::min(lowest_nz, nv[2]);
      const double* uv = u->GetTuple3(i);
      worst_u = std::max(worst_u, (Vec3(uv[0], uv[1], uv[2]) - u0).norm());
      ++count;
    }
    // At spacing dr/2 the horizontal part holds about one point per (dr/2)^2.
    const double area = (nx * kDr - 4 * h) * (ny * kDr - 4 * h);
    EXPECT_GT(static_cast<double>(count), 0.8 * area / (kDr * kDr / 4));
    const double rms = std::sqrt(sum2 / static_cast<double>(count));
    EXPECT_LE(rms, 0.25 * kDr);
    EXPECT_LE(worst, 0.5 * kDr);
    // Walls never count: the fluid's own uniform velocity, to float precision.
    EXPECT_LT(worst_u, 1e-6);
    std::printf("[surface] still tank %s alpha %.3f: %zu points on the horizontal part, level "
                "RMS %.2e dr, max %.2e dr; %zu triangles; velocity error %.1e m/s\n",
                std::string(sph::kernel_name(k.kernel)).c_str(), k.alpha, count, rms / kDr,
                worst / kDr, mesh.triangles.size(), worst_u);
  }
}

TEST(FreeSurface, WallsNeverCountAndNormalsPointOut) {
  const ParticleSet with = still_tank(12, 10, 8, Vec3(1, 0, 0));
  const ParticleSet without = still_tank(12, 10, 8, Vec3(1, 0, 0), false);
  const post::FluidFraction fw(with, sph::KernelName::Wendland, 1.5 * kDr, true);
  const post::FluidFraction fo(without, sph::KernelName::Wendland, 1.5 * kDr, true);
  const auto a = post::extract_free_surface(fw, grid());
  const auto b = post::extract_free_surface(fo, grid());
  expect_same_mesh(a, b, "with and without walls");
  // Outward: from the block's centre to every point, the normal points away (the block is
  // convex, its skin rounded at the edges).
  const Vec3 c = kDr * Vec3(6, 5, 4);
  std::size_t inward = 0;
  for (std::size_t i = 0; i < a.points.size(); ++i) inward += a.normals[i].dot(a.points[i] - c) <= 0;
  EXPECT_EQ(inward, 0u);
  // The winding agrees with the normals (right-hand rule).
  std::size_t against = 0;
  for (const auto& t : a.triangles) {
    const Vec3 fn = (a.points[t[1]] - a.points[t[0]]).cross(a.points[t[2]] - a.points[t[0]]);
    against += fn.dot(a.normals[t[0]] + a.normals[t[1]] + a.normals[t[2]]) <= 0;
  }
  EXPECT_EQ(against, 0u);
}

// Periodic axes: a slab of water 12 x 10 dr wide, periodic along x and y, without walls. With
// its images and the grid on the domain, the surface is the slab's top and bottom only, each
// spanning the whole period, and the top lies at the level; without, the skin closes at the
// faces. The same holds with the slab shifted by half a period (water across the faces).
TEST(FreeSurface, PeriodicAxesContinueAcrossTheFaces) {
  for (const double shift : {0.0, 6.0}) {
    ParticleSet ps = still_tank(12, 10, 8, Vec3(1, 0, 0), false);
    post::PeriodicDomain d;
    d.axes = {true, true, false};
    d.lo = Vec3(0, 0, -5 * kDr);
    d.hi = Vec3(12 * kDr, 10 * kDr, 15 * kDr);
    for (auto& x : ps.position)  // the slab moved along x, wrapped into the domain
      x.x() = std::fmod(x.x() + shift * kDr, 12 * kDr);
    const ParticleSet images = post::with_periodic_images(ps, d, 4 * kDr);
    EXPECT_GT(images.size(), ps.size());
    const post::FluidFraction f(images, sph::KernelName::Wendland, 1.5 * kDr, true);
    post::GridOptions g = grid();
    g.periodic = d;
    const auto m = post::extract_free_surface(f, g);
    ASSERT_FALSE(m.triangles.empty());
    Vec3 lo = Vec3::Constant(1e9), hi = -lo;
    std::size_t sideways = 0, top = 0;
    double top_err = 0;
    for (std::size_t i = 0; i < m.points.size(); ++i) {
      lo = lo.cwiseMin(m.points[i]);
      hi = hi.cwiseMax(m.points[i]);
      sideways += std::abs(m.normals[i].z()) < 0.99;
      if (m.normals[i].z() > 0) {
        ++top;
        top_err = std::max(top_err, std::abs(m.points[i].z() - 8 * kDr));
      }
    }
    std::printf("  shift %.0f dr: %zu points, x in [%.4f, %.4f] dr, y in [%.4f, %.4f] dr, %zu "
                "not horizontal, top within %.2e dr of the level\n",
                shift, m.points.size(), lo.x() / kDr, hi.x() / kDr, lo.y() / kDr, hi.y() / kDr,
                sideways, top_err / kDr);
    EXPECT_EQ(sideways, 0u) << "shift " << shift;
    EXPECT_GT(top, 0u);
    EXPECT_LE(top_err, 0.05 * kDr);
    EXPECT_LE(lo.x(), 1e-12);
    EXPECT_GE(hi.x(), 12 * kDr - 1e-12);
    EXPECT_LE(lo.y(), 1e-12);
    EXPECT_GE(hi.y(), 10 * kDr - 1e-12);
    // Without the images and the domain grid the skin closes at the faces.
    const post::FluidFraction plain(ps, sph::KernelName::Wendland, 1.5 * kDr, true);
    const auto closed = post::extract_free_surface(plain, grid());
    std::size_t closed_sideways = 0;
    for (const Vec3& n : closed.normals) closed_sideways += std::abs(n.z()) < 0.99;
    EXPECT_GT(closed_sideways, 0u);
  }
  post::PeriodicDomain bad;
  bad.axes = {false, true, false};
  EXPECT_THROW(post::with_periodic_images(ParticleSet(), bad, kDr), sphworks::Error);
}

// ---- the band, the tiles, the threads -------------------------------------------------------

// Scenes with surfaces the band must not miss.
ParticleSet scene(const std::string& name) {
  ParticleSet ps;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> j(-0.25, 0.25);
  const double V = kDr * kDr * kDr;
  if (name == "sphere") {
    for (int k = -8; k <= 8; ++k)
      for (int jj = -8; jj <= 8; ++jj)
        for (int i = -8; i <= 8; ++i)
          if (Vec3(i, jj, k).norm() < 6.5) add(ps, kDr * Vec3(i, jj, k), Kind::Fluid, V, Vec3(i, 0, 0));
  } else if (name == "sheet") {  // two layers: phi_f just over 0.5 in its middle
    for (int jj = 0; jj < 20; ++jj)
      for (int i = 0; i < 30; ++i)
        for (int k = 0; k < 2; ++k) add(ps, kDr * Vec3(i, jj, k + 0.3 * i / 30.0), Kind::Fluid, V, Vec3::Zero());
  } else if (name == "splash") {  // a disordered blob, a jet and loose droplets
    std::normal_distribution<double> g(0, 1);
    for (int k = 0; k < 10; ++k)
      for (int jj = 0; jj < 12; ++jj)
        for (int i = 0; i < 16; ++i)
          add(ps, kDr * Vec3(i + j(rng), jj + j(rng), k + j(rng)), Kind::Fluid, V * (1 + j(rng)),
              Vec3(g(rng), g(rng), g(rng)));
    for (int n = 0; n < 300; ++n)
      add(ps, kDr * Vec3(16 + 12 * std::abs(g(rng)), 6 + 1.5 * g(rng), 8 + 1.5 * g(rng)),
          Kind::Fluid, V, Vec3(3, 0, 1));
  }
  return ps;
}

TEST(FreeSurface, BandEqualsTheFullGrid) {
  for (const std::string name : {"sphere", "sheet", "splash"})
    for (const KernelCase& k : kKernels) {
      const ParticleSet ps = scene(name);
      const post::FluidFraction f(ps, k.kernel, k.alpha * kDr, true);
      for (const double spacing : {kDr / 2, kDr / 3}) {
        post::GridOptions band = grid(spacing), full = grid(spacing);
        band.tile_cells = full.tile_cells = 12;  // many tiles: seams everywhere
        full.full = true;
        // Node by node: exact nodes equal, filled nodes on the side the exact value is on.
        std::map<std::size_t, post::GridTile> full_tiles;
        const auto layout = post::grid_layout(f, full);
        post::sample_band(f, layout, full, [&](post::GridTile& t) { full_tiles[t.index] = t; });
        std::size_t wrong_side = 0, unequal = 0, filled = 0, tiles = 0;
        post::sample_band(f, layout, band, [&](post::GridTile& t) {
          ++tiles;
          const auto& ref = full_tiles.at(t.index);
          for (std::size_t i = 0; i < t.fraction.size(); ++i) {
            if (t.exact[i]) {
              unequal += t.fraction[i] != ref.fraction[i];
            } else {
              ++filled;
              wrong_side += (t.fraction[i] > 0.5f) != (ref.fraction[i] > 0.5f);
            }
          }
        });
        EXPECT_GT(tiles, 0u);
        EXPECT_EQ(unequal, 0u) << name;
        EXPECT_EQ(wrong_side, 0u) << name << " " << sph::kernel_name(k.kernel) << " " << k.alpha;
        post::SurfaceStats sb, sf;
        const auto a = post::extract_free_surface(f, band, &sb);
        const auto b = post::extract_free_surface(f, full, &sf);
        EXPECT_GT(a.triangles.size(), 50u) << name;
        expect_same_mesh(a, b, name.c_str());
        if (k.kernel == sph::KernelName::Wendland && spacing == kDr / 2)
          std::printf("[surface] band vs full, %s: %zu triangles equal; exact nodes %zu of %zu "
                      "(full), %zu filled\n", name.c_str(), a.triangles.size(),
                      sb.band.exact_nodes, sf.band.exact_nodes, filled);
      }
    }
}

TEST(FreeSurface, TileSeamsAreWatertight) {
  for (const std::string name : {"sphere", "still"}) {
    const ParticleSet ps = name == "still" ? still_tank(30, 20, 10, Vec3::Zero()) : scene(name);
    const post::FluidFraction f(ps, sph::KernelName::Wendland, 1.5 * kDr, false);
    for (const int tile : {6, 16, 1000}) {
      auto g = grid();
      g.tile_cells = tile;
      post::SurfaceStats st;
      const auto m = post::extract_free_surface(f, g, &st);
      std::size_t open = 0;
      const auto edges = edge_use(m);
      for (const auto& [e, n] : edges) open += n != 2;
      EXPECT_EQ(open, 0u) << name << " tiles of " << tile;
      // One closed surface of genus 0: V - E + F = 2.
      EXPECT_EQ(static_cast<long>(m.points.size()) - static_cast<long>(edges.size()) +
                    static_cast<long>(m.triangles.size()),
                2)
          << name << " tiles of " << tile;
      EXPECT_TRUE(m.velocity.empty());
      if (tile == 6)
        std::printf("[surface] %s over %zu band tiles of %zu: %zu points, closed\n", name.c_str(),
                    st.band.band_tiles, st.band.tiles, m.points.size());
    }
  }
}

TEST(FreeSurface, SameSurfaceOnOneAndTwoThreads) {
  const ParticleSet ps = scene("splash");
  const post::FluidFraction f(ps, sph::KernelName::Wendland, 1.5 * kDr, true);
  auto g = grid();
  g.tile_cells = 8;
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = post::extract_free_surface(f, g);
  omp_set_num_threads(2);
  const auto two = post::extract_free_surface(f, g);
  omp_set_num_threads(before);
  expect_same_mesh(one, two, "1 vs 2 threads");
}

TEST(FreeSurface, LevelMovesTheSurface) {
  const ParticleSet ps = still_tank(16, 16, 10, Vec3::Zero(), false);
  const post::FluidFraction f(ps, sph::KernelName::Wendland, 1.5 * kDr, false);
  auto top = [&](double level) {
    auto g = grid();
    g.level = level;
    double z = -1;
    for (const Vec3& p : post::extract_free_surface(f, g).points)
      if (std::abs(p.x() - 0.08) < 0.01 && std::abs(p.y() - 0.08) < 0.01) z = std::max(z, p.z());
    return z;
  };
  const double z3 = top(0.3), z5 = top(0.5), z7 = top(0.7);
  EXPECT_GT(z3, z5 + 0.1 * kDr);  // phi_f falls upwards: a lower level lies higher
  EXPECT_GT(z5, z7 + 0.1 * kDr);
  EXPECT_NEAR(z5, 10 * kDr, 0.1 * kDr);
}

TEST(FreeSurface, EmptyAndRefusals) {
  const auto dir = sphworks::test::scratch_dir();
  ParticleSet walls_only = still_tank(4, 4, 4, Vec3::Zero());
  for (std::size_t i = 0; i < walls_only.size(); ++i)
    if (walls_only.kind[i] == Kind::Fluid) walls_only.kind[i] = Kind::Wall;
  const post::FluidFraction f(walls_only, sph::KernelName::Wendland, 1.5 * kDr, true);
  EXPECT_TRUE(f.empty());
  EXPECT_EQ(f.at(Vec3::Zero()), 0.0);
  const auto m = post::extract_free_surface(f, grid());
  EXPECT_TRUE(m.points.empty());
  EXPECT_TRUE(m.triangles.empty());
  post::write_surface_vtp(dir / "empty.vtp", m, info_for(kKernels[2], kDr / 2));
  const auto pd = read_vtp(dir / "empty.vtp");
  EXPECT_EQ(pd->GetNumberOfPoints(), 0);
  EXPECT_EQ(pd->GetNumberOfPolys(), 0);

  const ParticleSet ps = still_tank(4, 4, 4, Vec3::Zero(), false);
  const post::FluidFraction g(ps, sph::KernelName::Wendland, 1.5 * kDr, false);
  for (const double s : {0.0, -1.0, double(NAN)}) {
    auto o = grid();
    o.spacing = s;
    EXPECT_THROW(post::extract_free_surface(g, o), sphworks::Error) << s;
  }
  for (const double l : {0.0, 1.0, -0.5, 2.0}) {
    auto o = grid();
    o.level = l;
    EXPECT_THROW(post::extract_free_surface(g, o), sphworks::Error) << l;
  }
  // A triangle naming a missing point is refused before anything is written.
  post::SurfaceMesh bad;
  bad.points = {Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY()};
  bad.normals = bad.points;
  bad.triangles = {{0, 1, 3}};
  EXPECT_THROW(post::write_surface_vtp(dir / "bad.vtp", bad, info_for(kKernels[2], kDr / 2)),
               sphworks::Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.vtp"));
}

}  // namespace
