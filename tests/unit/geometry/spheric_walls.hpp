#pragma once
// Shared by the wall-sampling tests: the SPHERIC tank + box at a coarse dr (generated once per
// test program), a point binning, the kernel-sum check over the preset kernels, and the fluid
// lattice and test regions of the completeness tests.
#include "sphworks/geometry/primitives.hpp"
#include "sphworks/geometry/wall_sampling.hpp"
#include "sphworks/sph/kernels.hpp"
#include "surface_bodies.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace sphworks::test::walls {

namespace g = sphworks::geometry;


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

inline io::SurfaceSet spheric_surfaces() {
  io::SurfaceSet s;
  s.bodies = {test::open_top_tank("tank", Vec3::Zero(), kTankHi), test::solid_box("box", kBoxLo, kBoxHi)};
  s.dr = kDr;
  return s;
}

inline std::vector<g::WallBodySpec> spheric_specs(int layers = 3) {
  return {{"tank", 0, io::FluidSide::Inside, layers, 0.0}, {"box", 1, io::FluidSide::Outside, layers, 0.0}};
}

inline g::WallOptions spheric_options(double dr = kDr) {
  g::WallOptions o;
  o.dr = dr;
  o.lattice_origin = Vec3(3.22, 0, 0);
  return o;
}

inline double box_distance(const Vec3& p, const Vec3& lo, const Vec3& hi) {  // outside: >0
  const Vec3 d = (lo - p).cwiseMax(p - hi);
  if (d.maxCoeff() <= 0) return d.maxCoeff();
  return d.cwiseMax(0.0).norm();
}

struct Generated {
  ParticleSet ps;
  g::WallReport report;
};

inline const Generated& spheric() {  // generated once for the suite
  static const Generated gen = [] {
    Generated r;
    r.ps = g::generate_walls(spheric_surfaces(), spheric_specs(), spheric_options(), r.report);
    return r;
  }();
  return gen;
}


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
inline void check_completeness(const std::vector<Vec3>& pos, const std::vector<double>& vol,
                        const std::vector<Vec3>& points, double dr, double period, const char* what,
                        bool assert_band, double lo = 0.97, double hi = 1.03, bool every_kernel = false,
                        bool with_cubic_1 = false) {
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
      if (assert_band && (p.band_met || (every_kernel && (with_cubic_1 || !cubic_1)))) {
        EXPECT_GE(mn, lo) << what << " " << sph::kernel_name(p.k) << " " << p.alpha;
        EXPECT_LE(mx, hi) << what << " " << sph::kernel_name(p.k) << " " << p.alpha;
      }
    });
  }
}


// Fluid lattice (design §5b): cell-centred nodes from (3.22, 0, 0), 0.25 dr clear of the
// walls, the whole tank below z = 1 (so no free surface near the test points).
inline ParticleSet spheric_fluid() {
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

inline std::array<std::vector<Vec3>, kRegions> spheric_region_points(std::size_t want = 1200) {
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

inline void append_set(std::vector<Vec3>& pos, std::vector<double>& vol, const ParticleSet& ps) {
  pos.insert(pos.end(), ps.position.begin(), ps.position.end());
  vol.insert(vol.end(), ps.volume.begin(), ps.volume.end());
}

}  // namespace sphworks::test::walls
