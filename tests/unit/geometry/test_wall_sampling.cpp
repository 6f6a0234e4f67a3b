// Wall and fictitious particles (sph-wall core): the SPHERIC tank + box at a coarse dr, a
// periodic channel and a DEM-like terrain. Checks counts, spacing, normals, parents, the
// exact face offsets, the largest hole and kernel completeness next to walls.
#include "sphworks/core/error.hpp"
#include "sphworks/geometry/primitives.hpp"
#include "sphworks/geometry/wall_sampling.hpp"
#include "sphworks/sph/kernels.hpp"
#include "surface_bodies.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <unordered_map>

using namespace sphworks;
namespace g = sphworks::geometry;

namespace {

// Points binned in cubes of side `cell`, optionally periodic along x with period L.
struct Bins {
  double cell, L;
  std::map<std::array<long, 3>, std::vector<std::size_t>> m;
  const std::vector<Vec3>* pts;
  Bins(const std::vector<Vec3>& p, double c, double period = 0) : cell(c), L(period), pts(&p) {
    for (std::size_t i = 0; i < p.size(); ++i) m[key(p[i])].push_back(i);
  }
  std::array<long, 3> key(const Vec3& p) const {
    return {static_cast<long>(std::floor(p.x() / cell)), static_cast<long>(std::floor(p.y() / cell)),
            static_cast<long>(std::floor(p.z() / cell))};
  }
  template <class F>
  void around(const Vec3& q, double r, F&& f) const {
    const int s = static_cast<int>(std::ceil(r / cell));
    for (int img = (L > 0 ? -1 : 0); img <= (L > 0 ? 1 : 0); ++img) {
      const Vec3 qi = q + Vec3(img * L, 0, 0);
      const auto k = key(qi);
      for (long i = k[0] - s; i <= k[0] + s; ++i)
        for (long j = k[1] - s; j <= k[1] + s; ++j)
          for (long l = k[2] - s; l <= k[2] + s; ++l) {
            auto it = m.find({i, j, l});
            if (it == m.end()) continue;
            for (auto id : it->second) {
              const double d = ((*pts)[id] - qi).norm();
              if (d < r) f(id, d);
            }
          }
    }
  }
  double nearest(const Vec3& q, double r, std::size_t skip = SIZE_MAX) const {
    double best = r;
    around(q, r, [&](std::size_t id, double d) { if (id != skip) best = std::min(best, d); });
    return best;
  }
};

const double kDr = 0.55 / 15;  // coarse version of the paper's 0.55/30
const Vec3 kBoxLo(0.6635, 0.295, 0.0), kBoxHi(0.8245, 0.698, 0.161);
const Vec3 kTankHi(3.22, 1.0, 1.0);

io::SurfaceSet spheric_surfaces() {
  io::SurfaceSet s;
  s.bodies = {test::open_top_tank("tank", Vec3::Zero(), kTankHi), test::solid_box("box", kBoxLo, kBoxHi)};
  s.dr = kDr;
  return s;
}

std::vector<g::WallBodySpec> spheric_specs(int layers = 3) {
  return {{"tank", 0, io::FluidSide::Inside, layers, 0.0}, {"box", 1, io::FluidSide::Outside, layers, 0.0}};
}

g::WallOptions spheric_options(double dr = kDr) {
  g::WallOptions o;
  o.dr = dr;
  o.lattice_origin = Vec3(3.22, 0, 0);
  return o;
}

double box_distance(const Vec3& p, const Vec3& lo, const Vec3& hi) {  // outside: >0
  const Vec3 d = (lo - p).cwiseMax(p - hi);
  if (d.maxCoeff() <= 0) return d.maxCoeff();
  return d.cwiseMax(0.0).norm();
}

struct Generated {
  ParticleSet ps;
  g::WallReport report;
};

const Generated& spheric() {  // generated once for the suite
  static const Generated gen = [] {
    Generated r;
    r.ps = g::generate_walls(spheric_surfaces(), spheric_specs(), spheric_options(), r.report);
    return r;
  }();
  return gen;
}

}  // namespace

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
  EXPECT_LE(worst_face, 0.75 * kDr);
  // Measured 0.831 dr (was 0.94 dr before the right-angle wedge fill). Not 0.75 dr: the
  // wedge grid, like the face layers, is simple cubic, whose cube-centre holes are
  // sqrt(3)/2 = 0.866 dr; on a face the integer-depth centres used here miss them, but the
  // offset cylinders around an edge pass close to them (docs/walls.md).
  EXPECT_LE(worst, 0.85 * kDr);
}

namespace {

struct Preset {
  sph::KernelName k;
  double alpha;
  bool band_met;  // [0.97, 1.03] asserted only where measured to hold (docs/walls.md)
};
const std::vector<Preset> kPresets{{sph::KernelName::Quartic, 1.5, true},
                                   {sph::KernelName::Cubic, 1.0, false},
                                   {sph::KernelName::Cubic, 1.732, true},
                                   {sph::KernelName::Wendland, 1.5, false},
                                   {sph::KernelName::Wendland, 2.0, true}};

// Sum_b V_b W(x - r_b) at each point, for each preset; prints and checks min/max.
// With assert_band false the values are only printed (measured, recorded in docs/walls.md).
void check_completeness(const std::vector<Vec3>& pos, const std::vector<double>& vol,
                        const std::vector<Vec3>& points, double dr, double period, const char* what,
                        bool assert_band, double lo = 0.97, double hi = 1.03, bool every_kernel = false) {
  Bins bins(pos, 3.75 * dr, period);
  for (const auto& p : kPresets) {
    sph::with_kernel(p.k, p.alpha * dr, [&](const auto& k) {
      double mn = 1e9, mx = 0;
      std::size_t out = 0;
      Vec3 at_min = Vec3::Zero(), at_max = Vec3::Zero();
      for (const auto& x : points) {
        double s = 0;
        bins.around(x, k.support(), [&](std::size_t id, double d) { s += vol[id] * k.W(d); });
        out += s < 0.97 || s > 1.03;
        if (s < mn) mn = s, at_min = x;
        if (s > mx) mx = s, at_max = x;
      }
      std::printf("  min at (%.4f %.4f %.4f), max at (%.4f %.4f %.4f)\n", at_min.x(), at_min.y(),
                  at_min.z(), at_max.x(), at_max.y(), at_max.z());
      std::printf("completeness %s %s alpha=%.3f: min %.4f max %.4f (%zu points, %zu outside [0.97, 1.03])\n", what,
                  std::string(sph::kernel_name(p.k)).c_str(), p.alpha, mn, mx, points.size(), out);
      const bool cubic_1 = p.k == sph::KernelName::Cubic && p.alpha == 1.0;
      if (assert_band && (p.band_met || (every_kernel && !cubic_1))) {
        EXPECT_GE(mn, lo) << what << " " << sph::kernel_name(p.k) << " " << p.alpha;
        EXPECT_LE(mx, hi) << what << " " << sph::kernel_name(p.k) << " " << p.alpha;
      }
    });
  }
}

}  // namespace

namespace {

// Fluid lattice (design §5b): cell-centred nodes from (3.22, 0, 0), 0.25 dr clear of the
// walls, the whole tank below z = 1 (so no free surface near the test points).
ParticleSet spheric_fluid() {
  ParticleSet f;
  const double c = 0.25 * kDr;
  for (long i = -200; i < 0; ++i)
    for (long j = 0; j < 40; ++j)
      for (long l = 0; l < 40; ++l) {
        const Vec3 p(3.22 + (i + 0.5) * kDr, (j + 0.5) * kDr, (l + 0.5) * kDr);
        if (p.x() <= c || p.y() <= c || p.y() >= 1 - c || p.z() <= c || p.z() >= 1) continue;
        if (box_distance(p, kBoxLo, kBoxHi) <= c) continue;
        const std::size_t n = f.size();
        f.resize(n + 1);
        f.id[n] = n, f.position[n] = p, f.volume[n] = kDr * kDr * kDr;
      }
  return f;
}

// Points in the fluid within one support S of a wall and at least 0.25 dr from every wall,
// sorted into regions. The tank's floor z = 0, side y = 0 and end x = 3.22 lie on the fluid
// lattice's cell faces (first fluid node half a cell away); its end x = 0 and side y = 1 do
// not (nodes 0.32 dr and 0.77 dr away), nor do the box's faces (0.46..0.83 dr, the top 1.11 dr
// once the 0.25 dr clearance drops the node 0.11 dr above it): there the fluid set itself
// has a gap or an excess next to the wall (compensate_fluid_gap moves it into the walls).
enum Region { TankFace, TankEdge, TankCorner, TankOff, BoxFace, BoxEdge, BoxCorner, BoxOnFloor, kRegions };
const char* const kRegionNames[kRegions] = {"tank faces (on lattice)", "tank concave edges (on lattice)",
                                            "tank concave corner (3.22,0,0)", "tank off-lattice faces/edges (x=0, y=1)",
                                            "box faces", "box convex edges", "box convex corners",
                                            "box-floor concave edges (two bodies)"};

std::array<std::vector<Vec3>, kRegions> spheric_region_points() {
  const double c = 0.25 * kDr, S = 3.75 * kDr;
  std::array<std::vector<Vec3>, kRegions> pts;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  auto classify = [&](const Vec3& x) -> int {
    const double d[5] = {x.x(), 3.22 - x.x(), x.y(), 1 - x.y(), x.z()};  // x0 x1 y0 y1 z0
    const double db = box_distance(x, kBoxLo, kBoxHi);
    double dmin = db;
    for (double v : d) dmin = std::min(dmin, v);
    if (dmin < c || dmin > S || x.z() > 0.6) return -1;
    int near = 0;
    bool off = false;
    for (int f = 0; f < 5; ++f)
      if (d[f] <= S) ++near, off = off || f == 0 || f == 3;
    if (db <= S) {
      if (near > 1 || (near == 1 && d[4] > S)) return -1;  // mixed with tank side walls
      if (near == 1) return BoxOnFloor;
      int outside = 0;
      for (int a = 0; a < 3; ++a) outside += x[a] < kBoxLo[a] || x[a] > kBoxHi[a];
      return outside == 1 ? BoxFace : outside == 2 ? BoxEdge : BoxCorner;
    }
    if (off) return TankOff;
    return near == 1 ? TankFace : near == 2 ? TankEdge : TankCorner;
  };
  const std::size_t want = 1200;
  for (int n = 0; n < 400000; ++n) {
    Vec3 x;
    const double u = U(rng);
    if (u < 0.25) {  // near a tank corner or bottom/vertical edge
      const Vec3 corner(U(rng) < 0.5 ? 0.0 : 3.22, U(rng) < 0.5 ? 0.0 : 1.0, 0.0);
      x = corner + Vec3((corner.x() > 0 ? -1 : 1) * S * U(rng), (corner.y() > 0 ? -1 : 1) * S * U(rng), S * U(rng));
      const int free_axis = static_cast<int>(U(rng) * 4);  // 3: stay at the corner
      if (free_axis == 0) x.x() = 3.22 * U(rng);
      if (free_axis == 1) x.y() = U(rng);
      if (free_axis == 2) x.z() = 0.6 * U(rng);
    } else if (u < 0.6) {  // near the box: its faces, edges and corners
      x = Vec3(kBoxLo.x() - S + (kBoxHi.x() - kBoxLo.x() + 2 * S) * U(rng),
               kBoxLo.y() - S + (kBoxHi.y() - kBoxLo.y() + 2 * S) * U(rng), (kBoxHi.z() + S) * U(rng));
      if (U(rng) < 0.5) x.z() = kBoxHi.z() + S * U(rng);
    } else {
      x = Vec3(3.22 * U(rng), U(rng), 0.6 * U(rng));
    }
    const int r = classify(x);
    if (r >= 0 && pts[r].size() < want) pts[r].push_back(x);
  }
  return pts;
}

void append_set(std::vector<Vec3>& pos, std::vector<double>& vol, const ParticleSet& ps) {
  pos.insert(pos.end(), ps.position.begin(), ps.position.end());
  vol.insert(vol.end(), ps.volume.begin(), ps.volume.end());
}

}  // namespace

// Uncompensated walls: the fluid's own gap next to off-lattice surfaces shows (docs/walls.md).
TEST(WallSampling, SphericKernelCompleteness) {
  const auto& [ps, rep] = spheric();
  std::vector<Vec3> pos;
  std::vector<double> vol;
  append_set(pos, vol, ps);
  append_set(pos, vol, spheric_fluid());
  // Asserted: the on-lattice tank regions; measured (docs/walls.md): the others.
  const bool asserted[kRegions] = {true, true, true, false, false, false, false, false};
  const auto pts = spheric_region_points();
  for (int r = 0; r < kRegions; ++r) {
    ASSERT_GE(pts[r].size(), 200u) << kRegionNames[r];
    // The concave corner: measured max 1.035 (quartic 1.5), 1.033 (cubic 1.732), 1.025
    // (Wendland 2): the end correction is one-dimensional and the three faces' second-order
    // cross terms add up there; asserted at the measured level, not at 1.03.
    check_completeness(pos, vol, pts[r], kDr, 0, kRegionNames[r], asserted[r], 0.97, r == TankCorner ? 1.04 : 1.03);
  }
}

// The fluid's gap next to off-lattice surfaces moved into the wall volumes
// (compensate_fluid_gap): on-lattice particles keep their volumes bit for bit; the kernel sums
// of the off-lattice regions are printed for both variants (docs/walls.md) and asserted, for
// the default (second order), at the measured levels.
TEST(WallSampling, SphericGapCompensation) {
  const auto& [ps0, rep0] = spheric();
  const ParticleSet fluid = spheric_fluid();
  const auto pts = spheric_region_points();
  // Measured with the default (quartic 1.5, cubic 1.732, Wendland 2; docs/walls.md): tank
  // off-lattice 0.978-1.039, box faces 0.946-1.016, box convex edges 0.967-1.017, box corners
  // 0.983-1.007, box-floor 0.966-1.049 (as generated: 0.87-1.07, 0.70-1.00, 0.77-1.00,
  // 0.90-1.00, 0.80-1.02).
  const double lo[kRegions] = {0.97, 0.97, 0.97, 0.97, 0.94, 0.96, 0.975, 0.96};
  const double hi[kRegions] = {1.03, 1.03, 1.04, 1.045, 1.025, 1.025, 1.01, 1.055};
  for (int variant = 0; variant < 2; ++variant) {
    ParticleSet ps = ps0;
    g::GapOptions go;
    go.second_order = variant == 0;
    const auto gr = g::compensate_fluid_gap(ps, fluid, spheric_specs(), spheric_options(), go, rep0.wall_area);
    std::printf("gap (%s order): %zu walls, %zu compensated (%zu clamped, %zu edge rows), %zu on lattice, %zu no fluid, g %.3f..%.3f dr, net %+.3e m3\n",
                variant ? "first" : "second", gr.walls, gr.compensated, gr.clamped, gr.edge_rows, gr.on_lattice, gr.no_fluid,
                gr.gap_min_dr, gr.gap_max_dr, gr.volume_added);
    // Expected gaps: tank x = 0 at 0.318 dr, the box top at 1.109 dr (its 0.109 dr node dropped).
    EXPECT_NEAR(gr.gap_min_dr, 3.22 / kDr - std::floor(3.22 / kDr - 0.5) - 0.5, 1e-9);
    EXPECT_NEAR(gr.gap_max_dr, 1.0 + (std::ceil(kBoxHi.z() / kDr - 0.5) + 0.5) - kBoxHi.z() / kDr, 1e-9);
    EXPECT_EQ(gr.walls, gr.compensated + gr.on_lattice + gr.no_fluid);
    EXPECT_EQ(gr.clamped, 0u);
    // On-lattice surfaces (tank z = 0, y = 0, x = 3.22) keep every volume exactly; off-lattice
    // wall particles (tank x = 0, y = 1, box faces) all change.
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const Vec3& x = ps.position[i];
      const bool off = ps.body[i] == 1 || x.x() < 1e-9 || x.y() > 1 - 1e-9;
      if (!off) {
        EXPECT_EQ(ps.volume[i], ps0.volume[i]) << i;
      }
      if (off && ps.kind[i] == Kind::Wall && ps.body[i] == 0 && x.z() > kDr) {
        EXPECT_NE(ps.volume[i], ps0.volume[i]) << i;
      }
    }
    std::vector<Vec3> pos;
    std::vector<double> vol;
    append_set(pos, vol, ps);
    append_set(pos, vol, fluid);
    for (int r = 0; r < kRegions; ++r)
      check_completeness(pos, vol, pts[r], kDr, 0, kRegionNames[r], variant == 0, lo[r], hi[r]);
  }
}

// A flat floor against fluid whose first node sits g above it (x and y periodic): the gap
// compensation brings the kernel sums into [0.97, 1.03] for g from 0.25 to 1.11 dr ([0.97, 1.04] at 1.25 dr),
// where without it they leave the band (measured minima 0.67..0.87 for g >= 0.78 dr, maxima
// up to 1.08 for g = 0.25 dr).
TEST(WallSampling, GapCompensationOnAFlatFloor) {
  const double dr = 0.02, L = 10 * dr, H = 12 * dr;
  io::SurfaceSet s;
  io::SurfaceBody ch;
  ch.name = "slab";
  ch.fluid_side = io::FluidSide::Inside;
  ch.mesh = g::box_mesh(Vec3::Zero(), Vec3(L, L, H));
  g::flip_winding(ch.mesh);
  s.bodies = {ch};
  g::WallOptions o;
  o.dr = dr;
  o.periodic_axes = {0, 1};
  o.domain_min = Vec3(0, 0, -1);
  o.domain_max = Vec3(L, L, 1);
  const std::vector<g::WallBodySpec> specs{{"slab", 0, io::FluidSide::Inside, 3, 0.0}};
  g::WallReport rep;
  const auto walls0 = g::generate_walls(s, specs, o, rep);
  std::vector<Vec3> points;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(0, 1);
  for (int n = 0; n < 600; ++n) points.push_back(Vec3(L * U(rng), L * U(rng), (0.25 + 3.5 * U(rng)) * dr));
  for (double gdr : {0.25, 0.5, 0.78, 1.11, 1.25}) {
    ParticleSet fluid;  // nodes at (g + k) dr, 0.25 dr clear of the ceiling at 12 dr
    double top = 0;
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j)
        for (int k = 0; gdr + k < 11.75; ++k) {
          const std::size_t n = fluid.size();
          fluid.resize(n + 1);
          fluid.position[n] = Vec3((i + 0.5) * dr, (j + 0.5) * dr, (gdr + k) * dr), fluid.volume[n] = dr * dr * dr;
          top = gdr + k;
        }
    for (int on = 0; on < 2; ++on) {
      ParticleSet walls = walls0;
      g::GapOptions go;
      go.enabled = on == 1;
      const auto gr = g::compensate_fluid_gap(walls, fluid, specs, o, go);
      if (on) {
        EXPECT_EQ(gr.walls, 200u);  // floor and ceiling, 10 x 10 each
        EXPECT_EQ(gr.compensated + gr.on_lattice, 200u);
        EXPECT_NEAR(gr.gap_min_dr, std::min(gdr, 12 - top), 1e-9);  // floor and ceiling gaps
      }
      if (gdr == 0.5) {  // on the lattice: bit-identical
        for (std::size_t i = 0; i < walls.size(); ++i) {
          if (walls.position[i].z() < H / 2) {
            EXPECT_EQ(walls.volume[i], walls0.volume[i]);
          }
        }
      }
      // check_completeness wraps x only: the y images are copied in.
      std::vector<Vec3> pos;
      std::vector<double> vol;
      for (double dy : {-L, 0.0, L}) {
        for (std::size_t i = 0; i < walls.size(); ++i) pos.push_back(walls.position[i] + Vec3(0, dy, 0)), vol.push_back(walls.volume[i]);
        for (std::size_t i = 0; i < fluid.size(); ++i) pos.push_back(fluid.position[i] + Vec3(0, dy, 0)), vol.push_back(fluid.volume[i]);
      }
      char what[80];
      std::snprintf(what, sizeof what, "flat floor g=%.2f dr, %s", gdr, on ? "compensated" : "as generated");
      // g = 1.25 dr, the far end of the clearance range: measured max 1.035 (quartic 1.5), the
      // third-order term of the slab expansion (docs/walls.md).
      check_completeness(pos, vol, points, dr, L, what, on == 1 || gdr == 0.5, 0.97, gdr > 1.2 ? 1.04 : 1.03);
    }
  }
}

TEST(WallSampling, PeriodicChannelIsContinuousAcrossTheSeam) {
  const double dr = 0.02, L = 20 * dr, W = 0.3, H = 0.2;
  io::SurfaceSet s;
  io::SurfaceBody ch;
  ch.name = "channel";
  ch.fluid_side = io::FluidSide::Inside;
  ch.mesh = g::box_mesh(Vec3::Zero(), Vec3(L, W, H));
  g::flip_winding(ch.mesh);
  s.bodies = {ch};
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


// Not the product (docs/walls.md "Not done yet"): what a least-squares calibration of the wall
// and fictitious volumes against the four preset kernels together would give. Samples on a
// dr/2 grid in the fluid within 4 dr of a wall (at least 0.25 dr off), unknowns the relative
// volume change of every wall and fictitious particle, Tikhonov weight 1e-2; measured on
// the test's own random points. ~20 s, 1.4 GB.
TEST(WallSampling, DISABLED_LeastSquaresVolumesReachTheBandForThePresetKernels) {
  const auto& [ps0, rep0] = spheric();
  const ParticleSet fluid = spheric_fluid();
  ParticleSet ps = ps0;
  g::compensate_fluid_gap(ps, fluid, spheric_specs(), spheric_options(), {}, rep0.wall_area);
  const double lambda = 1e-2, spacing = 0.5 * kDr, c = 0.25 * kDr, S = 4 * kDr;
  std::vector<Vec3> samples;
  for (double x = spacing / 2; x < 3.22; x += spacing)
    for (double y = spacing / 2; y < 1; y += spacing)
      for (double z = spacing / 2; z < 0.6; z += spacing) {
        const Vec3 p(x, y, z);
        const double d = std::min({x, 3.22 - x, y, 1 - y, z, box_distance(p, kBoxLo, kBoxHi)});
        if (d >= c && d <= S) samples.push_back(p);
      }
  std::vector<Vec3> pos;
  std::vector<double> vol;
  append_set(pos, vol, ps);
  const std::size_t nsolid = pos.size();
  append_set(pos, vol, fluid);
  Bins bins(pos, S);
  const std::vector<std::pair<sph::KernelName, double>> ks{{sph::KernelName::Quartic, 1.5},
                                                           {sph::KernelName::Cubic, 1.732},
                                                           {sph::KernelName::Wendland, 1.5},
                                                           {sph::KernelName::Wendland, 2.0}};
  std::vector<Eigen::Triplet<double>> trip;
  std::vector<double> rhs;
  for (const auto& [kn, al] : ks)
    sph::with_kernel(kn, al * kDr, [&](const auto& k) {
      for (const auto& x : samples) {
        double s = 0;
        const std::size_t row = rhs.size();
        bins.around(x, k.support(), [&](std::size_t id, double d) {
          const double w = vol[id] * k.W(d);
          s += w;
          if (id < nsolid) trip.emplace_back(row, id, w);
        });
        rhs.push_back(1 - s);
      }
    });
  const std::size_t rows = rhs.size();
  for (std::size_t b = 0; b < nsolid; ++b) trip.emplace_back(rows + b, b, std::sqrt(lambda)), rhs.push_back(0);
  Eigen::SparseMatrix<double> A(static_cast<Eigen::Index>(rhs.size()), static_cast<Eigen::Index>(nsolid));
  A.setFromTriplets(trip.begin(), trip.end());
  const Eigen::VectorXd r = Eigen::Map<Eigen::VectorXd>(rhs.data(), static_cast<Eigen::Index>(rhs.size()));
  Eigen::LeastSquaresConjugateGradient<Eigen::SparseMatrix<double>> lscg;
  lscg.setTolerance(1e-8);
  lscg.compute(A);
  const Eigen::VectorXd x = lscg.solve(r);
  std::printf("least squares: %zu samples, %zu unknowns, %ld iterations; relative volume change %.3f..%.3f\n",
              samples.size(), nsolid, static_cast<long>(lscg.iterations()), x.minCoeff(), x.maxCoeff());
  EXPECT_GT(x.minCoeff(), -0.9);  // every volume stays positive
  for (std::size_t b = 0; b < nsolid; ++b) ps.volume[b] *= 1 + x[static_cast<Eigen::Index>(b)];
  std::vector<Vec3> pos2;
  std::vector<double> vol2;
  append_set(pos2, vol2, ps);
  append_set(pos2, vol2, fluid);
  const auto pts = spheric_region_points();
  for (int reg = 0; reg < kRegions; ++reg)
    check_completeness(pos2, vol2, pts[reg], kDr, 0, kRegionNames[reg], true, 0.97, 1.03, true);
}
