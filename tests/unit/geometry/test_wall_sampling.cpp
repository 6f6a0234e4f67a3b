// Wall and fictitious particles (sph-wall core): the SPHERIC tank + box at a coarse dr, a
// periodic channel and a DEM-like terrain. Checks counts, spacing, normals, parents, the
// exact face offsets, the largest hole and the periodic seam; the kernel sums of the SPHERIC
// set are in test_wall_completeness.cpp.
#include "spheric_walls.hpp"

#include "sphworks/core/error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <unordered_map>

using namespace sphworks;
using namespace sphworks::test::walls;

TEST(WallSampling, SphericCountsNormalsParents) {
  const auto& [ps, rep] = spheric();
  ASSERT_EQ(rep.bodies.size(), 2u);
  for (const auto& b : rep.bodies)
    std::printf("%s: %zu wall, %zu fictitious (%zu fill), %zu patches, %zu trimmed, %zu merged\n",
                b.name.c_str(), b.wall, b.fictitious, b.fill, b.planar_patches, b.trimmed, b.merged);
  EXPECT_EQ(rep.bodies[0].planar_patches, 5u);
  EXPECT_EQ(rep.bodies[1].planar_patches, 6u);
  // Tank wall area / dr^2 (floor 3.22, sides 2*3.22 + 2*1): the lattice puts one particle per cell.
  const double tank_area = 3.22 + 2 * 3.22 + 2 * 1.0;
  EXPECT_NEAR(rep.bodies[0].wall, tank_area / (kDr * kDr), 0.03 * tank_area / (kDr * kDr));
  std::size_t nw = 0;
  double tank_area_sum = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    EXPECT_EQ(ps.id[i], i);
    EXPECT_NEAR(ps.normal[i].norm(), 1.0, 1e-12);
    if (ps.kind[i] == Kind::Wall) {
      ++nw;
      EXPECT_EQ(ps.parent[i], -1);
      const Vec3 probe = ps.position[i] + 0.3 * kDr * ps.normal[i];  // must be in the fluid
      EXPECT_LT(box_distance(probe, Vec3::Zero(), kTankHi + Vec3(0, 0, 1)), 0) << i;
      if (ps.body[i] == 1) {
        EXPECT_GT(box_distance(probe, kBoxLo, kBoxHi), 0) << i;
      }
      if (ps.body[i] == 0) tank_area_sum += ps.volume[i];
    } else {
      ASSERT_EQ(ps.kind[i], Kind::Fictitious);
      ASSERT_GE(ps.parent[i], 0);
      ASSERT_LT(static_cast<std::size_t>(ps.parent[i]), nw);
      const auto w = static_cast<std::size_t>(ps.parent[i]);
      EXPECT_EQ(ps.kind[w], Kind::Wall);
      EXPECT_EQ(ps.body[w], ps.body[i]);
      EXPECT_EQ(ps.normal[i], ps.normal[w]);
      if (!(ps.flags[i] & flag::kFill)) {  // face offset: exactly at r_w - k D n_w
        const double k = std::round((ps.position[w] - ps.position[i]).dot(ps.normal[w]) / kDr);
        EXPECT_GE(k, 1);
        EXPECT_LE(k, 3);
        EXPECT_LE((ps.position[i] - (ps.position[w] - k * kDr * ps.normal[w])).norm(), 1e-9);
      }
    }
  }
  // Wall volumes: area * dr * 3/8 (EndCorrected), the tank's wall area exactly (plus the box
  // bottom's share merged into the floor under it).
  const double box_bottom = (kBoxHi.x() - kBoxLo.x()) * (kBoxHi.y() - kBoxLo.y());
  EXPECT_NEAR(tank_area_sum / (kDr * 0.375), tank_area + box_bottom, 0.02 * box_bottom);
  // Fill parents: the nearest wall particle of the same body (brute force).
  for (std::size_t i = nw; i < ps.size(); ++i) {
    if (!(ps.flags[i] & flag::kFill)) continue;
    double best = 1e300;
    for (std::size_t w = 0; w < nw; ++w)
      if (ps.body[w] == ps.body[i]) best = std::min(best, (ps.position[w] - ps.position[i]).norm());
    EXPECT_NEAR((ps.position[ps.parent[i]] - ps.position[i]).norm(), best, 1e-12) << i;
  }
  EXPECT_GT(rep.bodies[0].fill, 0u);  // the tank's wedges behind its floor edges
}

TEST(WallSampling, SphericSpacing) {
  const auto& [ps, rep] = spheric();
  for (int body = 0; body < 2; ++body) {
    std::vector<Vec3> pts;
    std::vector<double> border;
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.kind[i] == Kind::Wall && ps.body[i] == body) pts.push_back(ps.position[i]), border.push_back(rep.wall_border_distance[i]);
    Bins bins(pts, kDr);
    std::size_t face = 0, face_ok = 0, edge = 0, edge_ok = 0;
    double emin = 1e9;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double nn = bins.nearest(pts[i], 3 * kDr, i) / kDr;
      const bool ok = nn >= 0.7 && nn <= 1.3;
      if (border[i] > kDr) ++face, face_ok += ok;
      else ++edge, edge_ok += ok, emin = std::min(emin, nn);
    }
    std::printf("body %d: face particles %zu (%.2f%% in [0.7,1.3]dr), edge particles %zu (%.2f%%, min %.3f dr)\n",
                body, face, 100.0 * face_ok / face, edge, 100.0 * edge_ok / edge, emin);
    EXPECT_GE(face_ok, 0.98 * face);
    EXPECT_GE(emin, 0.5);  // merge distance
  }
}

TEST(WallSampling, SphericLargestHole) {
  const auto& [ps, rep] = spheric();
  Bins bins(ps.position, kDr);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  double worst = 0, worst_face = 0;
  Vec3 worst_at = Vec3::Zero();
  // A centre is a "face" centre when it is farther than (N + 1) dr from every edge of its
  // body: there the layers alone must cover (asserted); near edges and corners the fill does
  // (measured, docs/walls.md).
  auto edge_distance = [](const Vec3& x, const Vec3& lo, const Vec3& hi) {
    double best = 1e300;
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      for (double pb : {lo[b], hi[b]})
        for (double pc : {lo[c], hi[c]}) best = std::min(best, std::hypot(x[b] - pb, x[c] - pc));
    }
    return best;
  };
  // Centres on the tank surface and its offset surfaces at k dr behind it (outside the tank),
  // by radial projection of random points onto {distance = k dr}: dense at edges and corners.
  for (int n = 0; n < 40000; ++n) {
    const int k = n % 4;
    const double d = k * kDr;
    Vec3 x;
    if (n % 3 == 0) {  // near a bottom edge or corner of the tank
      x = Vec3(U(rng) < 0.5 ? 0 : 3.22, U(rng) < 0.5 ? 0 : 1, 0) + 4 * kDr * Vec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5) * 2;
      if (n % 2) x.x() = 3.22 * U(rng);
    } else {
      x = Vec3(-0.1 + 3.42 * U(rng), -0.1 + 1.2 * U(rng), -0.1 + 1.1 * U(rng));
    }
    const Vec3 c = x.cwiseMax(Vec3::Zero()).cwiseMin(kTankHi);
    Vec3 dir;
    if (k == 0) {
      Vec3 q = c;  // a point on one tank face (not the open top)
      const int f = static_cast<int>(U(rng) * 5);
      if (f == 0) q.z() = 0; else if (f == 1) q.x() = 0; else if (f == 2) q.x() = 3.22; else if (f == 3) q.y() = 0; else q.y() = 1;
      x = q;
    } else {
      if (box_distance(x, Vec3::Zero(), kTankHi) <= 0) continue;
      x = c + d * (x - c).normalized();
    }
    if (x.z() > 1 - kDr) continue;
    const double h = bins.nearest(x, 3 * kDr);
    if (h > worst) worst = h, worst_at = x;
    if (edge_distance(x, Vec3::Zero(), kTankHi) > 4 * kDr) worst_face = std::max(worst_face, h);
  }
  // Centres on the box surface and inside it at depth k dr (up to the half-thickness).
  const Vec3 half = 0.5 * (kBoxHi - kBoxLo);
  for (int n = 0; n < 20000; ++n) {
    const double d = std::min(1.0 * (n % 4) * kDr, half.minCoeff() - 1e-9);
    const Vec3 lo = kBoxLo + Vec3::Constant(d), hi = kBoxHi - Vec3::Constant(d);
    Vec3 x(lo.x() + (hi.x() - lo.x()) * U(rng), lo.y() + (hi.y() - lo.y()) * U(rng), lo.z() + (hi.z() - lo.z()) * U(rng));
    const int a = static_cast<int>(U(rng) * 3);
    x[a] = U(rng) < 0.5 ? lo[a] : hi[a];
    if (n % 2) {  // on an edge of the (inner) box
      const int b = (a + 1 + static_cast<int>(U(rng) * 2)) % 3;
      x[b] = U(rng) < 0.5 ? lo[b] : hi[b];
    }
    const double h = bins.nearest(x, 3 * kDr);
    if (h > worst) worst = h, worst_at = x;
    if (edge_distance(x, kBoxLo, kBoxHi) > 4 * kDr) worst_face = std::max(worst_face, h);
  }
  std::printf("largest hole: faces %.3f dr; overall (edges, corners) %.3f dr at (%.4f, %.4f, %.4f)\n",
              worst_face / kDr, worst / kDr, worst_at.x(), worst_at.y(), worst_at.z());
  // Centres at any depth within the layers behind the tank's floor, away from its edges: the
  // item's "within the layer thickness" read literally. Between two layers the wall lattice and
  // its offsets are simple cubic, whose cube-centre holes have radius sqrt(3)/2 dr (docs/walls.md).
  double worst_between = 0;
  for (int n = 0; n < 20000; ++n) {
    const Vec3 x(0.5 + 2.2 * U(rng), 0.2 + 0.6 * U(rng), -3 * kDr * U(rng));
    worst_between = std::max(worst_between, bins.nearest(x, 3 * kDr));
  }
  std::printf("largest hole at any depth within the layers behind the floor: %.3f dr\n", worst_between / kDr);
  EXPECT_LE(worst_between, (std::sqrt(3.0) / 2 + 0.01) * kDr);
  EXPECT_LE(worst_face, 0.75 * kDr);
  // Measured 0.831 dr (was 0.94 dr before the right-angle wedge fill). Not 0.75 dr: the
  // wedge grid, like the face layers, is simple cubic, whose cube-centre holes are
  // sqrt(3)/2 = 0.866 dr; on a face the integer-depth centres used here miss them, but the
  // offset cylinders around an edge pass close to them (docs/walls.md).
  EXPECT_LE(worst, 0.85 * kDr);
}



TEST(WallSampling, PeriodicChannelIsContinuousAcrossTheSeam) {
  const double dr = 0.02, L = 20 * dr, W = 0.3, H = 0.2;
  io::SurfaceSet s;
  s.bodies = {test::box_fluid_inside("channel", Vec3::Zero(), Vec3(L, W, H))};
  g::WallOptions o;
  o.dr = dr;
  o.periodic_axes = {0};
  o.domain_min = Vec3(0, -1, -1);
  o.domain_max = Vec3(L, 1, 1);
  g::WallReport rep;
  const auto ps = g::generate_walls(s, {{"channel", 0, io::FluidSide::Inside, 3, 0.0}}, o, rep);
  EXPECT_EQ(rep.bodies[0].periodic_patches_skipped, 2u);
  std::vector<Vec3> walls;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    EXPECT_GE(ps.position[i].x(), 0.0);
    EXPECT_LT(ps.position[i].x(), L);
    if (ps.kind[i] == Kind::Wall) {
      walls.push_back(ps.position[i]);
      EXPECT_NEAR(std::abs(ps.normal[i].x()), 0.0, 1e-12);  // no wall on the periodic faces
    }
  }
  // Spacing with the minimum image: the seam is like any other place.
  Bins wb(walls, dr, L);
  std::size_t ok = 0, seam = 0;
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const double nn = wb.nearest(walls[i], 3 * dr, i) / dr;
    ok += nn >= 0.7 && nn <= 1.3;
    if (walls[i].x() < dr || walls[i].x() > L - dr) {
      ++seam;
      EXPECT_NEAR(nn, 1.0, 0.3) << "seam particle " << i;
    }
  }
  EXPECT_GT(seam, 0u);
  EXPECT_GE(ok, 0.98 * walls.size());
  // Completeness near the seam, fluid on the periodic lattice inside the channel.
  std::vector<Vec3> pos(ps.position);
  std::vector<double> vol(ps.volume);
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 15; ++j)
      for (int k = 0; k < 10; ++k) pos.push_back(Vec3((i + 0.5) * dr, (j + 0.5) * dr, (k + 0.5) * dr)), vol.push_back(dr * dr * dr);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(0, 1);
  // Points near the seam and within one support of a wall; "face" points are farther than one
  // support from the channel's edges, "edge" points nearer (the right-angle wedge fill).
  std::vector<Vec3> face_pts, edge_pts;
  const double S = 3.75 * dr;
  while (face_pts.size() < 2000 || edge_pts.size() < 2000) {
    const Vec3 x((U(rng) < 0.5 ? 0.0 : L - 3 * dr) + 3 * dr * U(rng), 0.25 * dr + U(rng) * (W - 0.5 * dr), 0.25 * dr + U(rng) * (H - 0.5 * dr));
    const double dy = std::min(x.y(), W - x.y()), dz = std::min(x.z(), H - x.z());
    if (std::min(dy, dz) > S) continue;
    (std::max(dy, dz) > S ? face_pts : edge_pts).push_back(x);
  }
  check_completeness(pos, vol, face_pts, dr, L, "periodic channel seam, faces", true);
  check_completeness(pos, vol, edge_pts, dr, L, "periodic channel seam, edges", true);
  // The same channel in the lattice layout: complete across the seam for every preset kernel,
  // cubic alpha 1 and Wendland 1.5 included (docs/walls.md "Lattice layout").
  g::WallBodySpec lattice{"channel", 0, io::FluidSide::Inside, 3, 0.0};
  lattice.layout = g::WallLayout::Lattice;
  g::WallReport lattice_rep;
  const auto pl = g::generate_walls(s, {lattice}, o, lattice_rep);
  std::vector<Vec3> lpos(pl.position);
  std::vector<double> lvol(pl.volume);
  lpos.insert(lpos.end(), pos.begin() + static_cast<std::ptrdiff_t>(ps.size()), pos.end());
  lvol.insert(lvol.end(), vol.begin() + static_cast<std::ptrdiff_t>(ps.size()), vol.end());
  check_completeness(lpos, lvol, face_pts, dr, L, "periodic channel seam, lattice layout, faces", true, 0.97, 1.03, true, true);
  check_completeness(lpos, lvol, edge_pts, dr, L, "periodic channel seam, lattice layout, edges", true, 0.97, 1.03, true, true);
}

TEST(WallSampling, DemTerrainOneLayerAtTwoDr) {
  // A sloped, wavy heightfield (fluid above), 0.05 m cells, dr = 0.04 m: all curved.
  auto height = [](double x, double y) {
    return 0.1 * x + 0.05 * std::sin(2 * std::numbers::pi * x / 0.7) * std::sin(2 * std::numbers::pi * y / 0.5);
  };
  const int nx = 40, ny = 20;
  const double cell = 0.05, dr = 0.04;
  io::SurfaceSet s;
  io::SurfaceBody t;
  t.name = "valley";
  t.fluid_side = io::FluidSide::Up;
  t.closed = false;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) t.mesh.vertices.push_back(Vec3(i * cell, j * cell, height(i * cell, j * cell)));
  auto v = [&](int i, int j) { return static_cast<std::uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      t.mesh.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      t.mesh.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  s.bodies = {t};
  g::WallOptions o;
  o.dr = dr;
  g::WallReport rep;
  const auto ps = g::generate_walls(s, {{"valley", 0, io::FluidSide::Up, 1, 2 * dr}}, o, rep);
  const auto& b = rep.bodies[0];
  std::printf("terrain: %zu wall, %zu fictitious (%zu fill), %zu curved regions, %zu planar patches, %zu trimmed, %zu merged\n",
              b.wall, b.fictitious, b.fill, b.curved_regions, b.planar_patches, b.trimmed, b.merged);
  ASSERT_GT(b.wall, 0u);
  std::vector<Vec3> walls;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    EXPECT_NEAR(ps.normal[i].norm(), 1.0, 1e-12);
    EXPECT_GT(ps.normal[i].z(), 0.5);  // up (slopes here are below 30 degrees)
    if (ps.kind[i] == Kind::Wall) {
      walls.push_back(ps.position[i]);
      EXPECT_NEAR(ps.position[i].z(), height(ps.position[i].x(), ps.position[i].y()), 0.01);  // on the facets
    } else {
      EXPECT_LT(ps.position[i].z(), height(ps.position[i].x(), ps.position[i].y())) << i;
      EXPECT_GE(ps.parent[i], 0);
    }
  }
  // Area per particle ~ dr^2 and the spacing distribution of the Poisson-disk sampler.
  const double area = 2.0 * 1.0;  // plan area; the surface is slightly larger
  EXPECT_NEAR(b.wall * dr * dr / area, 1.0, 0.15);
  Bins wb(walls, dr);
  std::size_t in = 0;
  double mn = 1e9, mx = 0;
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const double nn = wb.nearest(walls[i], 3 * dr, i) / dr;
    in += nn >= 0.7 && nn <= 1.3;
    mn = std::min(mn, nn), mx = std::max(mx, nn);
  }
  std::printf("terrain NN spacing: %.1f%% in [0.7,1.3]dr, min %.3f max %.3f dr\n", 100.0 * in / walls.size(), mn, mx);
  EXPECT_GE(mn, 0.85 - 1e-9);  // the Poisson-disk radius
  EXPECT_GE(in, 0.95 * walls.size());
}

TEST(WallSampling, RefusesNormalsAwayFromTheFluid) {
  io::SurfaceSet s;
  io::SurfaceBody box;
  box.name = "box";
  box.mesh = g::box_mesh(Vec3::Zero(), Vec3::Ones());
  g::flip_winding(box.mesh);  // inward: wrong for fluid outside
  s.bodies = {box};
  g::WallReport rep;
  EXPECT_THROW(g::generate_walls(s, {{"box", 0, io::FluidSide::Outside, 3, 0.0}}, spheric_options(0.1), rep),
               InputError);
  EXPECT_THROW(g::generate_walls(s, {{"box", 3, io::FluidSide::Outside, 3, 0.0}}, spheric_options(0.1), rep),
               InputError);
}

// The paper's dr = 0.55/30, 1 wall + 3 fictitious layers: counts for docs/walls.md, next to
// Lee et al.'s 38,142 wall + 113,592 fictitious. Not asserted; run with
// --gtest_also_run_disabled_tests --gtest_filter='*PaperResolution*'.
TEST(WallSampling, DISABLED_PaperResolutionCounts) {
  g::WallReport rep;
  auto surf = spheric_surfaces();
  const auto ps = g::generate_walls(surf, spheric_specs(), spheric_options(0.55 / 30), rep);
  std::size_t w = 0, f = 0;
  for (const auto& b : rep.bodies) {
    std::printf("%s: %zu wall, %zu fictitious (%zu fill), %zu trimmed, %zu merged\n", b.name.c_str(), b.wall,
                b.fictitious, b.fill, b.trimmed, b.merged);
    w += b.wall, f += b.fictitious;
  }
  std::printf("total: %zu wall + %zu fictitious (paper: 38142 + 113592)\n", w, f);
}
