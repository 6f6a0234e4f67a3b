// Compensation of the fluid's gap next to surfaces off the fluid lattice (docs/walls.md,
// "Off-lattice surfaces").
//
// Why: near a flat wall the kernel sum is fluid (midpoint rule, nodes at g + j dr along the
// normal) + wall layers (trapezoid at -k D). The layer fractions of layer_fractions() assume
// g = dr/2, where the fluid's cells start exactly at the surface. Stage 1 places the fluid on
// a global lattice and drops nodes closer than its clearance, so next to a surface off that
// lattice g lies anywhere in [clearance, clearance + dr): the fluid's cells start at
// delta = g - dr/2, and the slab [0, delta] is missing (delta > 0) or counted twice (delta < 0).
// sph-wall never edits the fluid, but the slab sits right at the wall layer: with F the
// plane-integrated kernel profile, the missing part is delta F(0) + delta^2/2 F'(0) + O(delta^3).
// Adding delta (per unit area) to the wall particle at 0 cancels the first term; moving
// delta^2/(2D) from layer 1 (at -D) to the wall cancels the second, since
// b F(0) - b F(-D) ~ b D F'(0). At g = dr/2 nothing changes. Where two such faces meet at a
// right angle their slabs miss (convex) or double (concave) a delta_1 x delta_2 rectangle of the
// cross-section: compensate_edges adds it to the edge rows.
#include "sphworks/core/error.hpp"
#include "sphworks/geometry/wall_sampling.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <utility>

namespace sphworks::geometry {

namespace {

/// Particles binned in cubes of side `cell` (counting sort by packed cell key); only
/// those inside `lo`..`hi` are kept (e.g. the walls' bounding box grown by the search reach).
class ParticleCells {
 public:
  ParticleCells(const ParticleSet& ps, double cell, const Vec3& lo, const Vec3& hi)
      : cell_(cell) {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
    for (std::size_t f = 0; f < ps.size(); ++f) {
      const Vec3& p = ps.position[f];
      if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) continue;
      keyed.emplace_back(key(cell_of(p)), static_cast<std::uint32_t>(f));
    }
    std::sort(keyed.begin(), keyed.end());
    index_.reserve(keyed.size());
    for (std::size_t i = 0; i < keyed.size();) {
      std::size_t j = i;
      while (j < keyed.size() && keyed[j].first == keyed[i].first) index_.push_back(keyed[j++].second);
      ranges_.emplace(keyed[i].first, std::make_pair(i, j));
      i = j;
    }
  }

  /// Calls f(index) for every binned particle in the cells within `r` of q.
  template <class F>
  void around(const Vec3& q, double r, F&& f) const {
    const auto c = cell_of(q);
    const auto s = static_cast<std::int64_t>(std::ceil(r / cell_));
    for (std::int64_t i = c[0] - s; i <= c[0] + s; ++i)
      for (std::int64_t j = c[1] - s; j <= c[1] + s; ++j)
        for (std::int64_t k = c[2] - s; k <= c[2] + s; ++k) {
          const auto it = ranges_.find(key({i, j, k}));
          if (it == ranges_.end()) continue;
          for (std::size_t n = it->second.first; n < it->second.second; ++n) f(index_[n]);
        }
  }

 private:
  std::array<std::int64_t, 3> cell_of(const Vec3& p) const {
    return {static_cast<std::int64_t>(std::floor(p.x() / cell_)),
            static_cast<std::int64_t>(std::floor(p.y() / cell_)),
            static_cast<std::int64_t>(std::floor(p.z() / cell_))};
  }
  // Exact packing (21 bits per axis): no hash collisions to reason about.
  static std::uint64_t key(const std::array<std::int64_t, 3>& c) {
    constexpr std::int64_t kOff = std::int64_t{1} << 20;
    std::uint64_t k = 0;
    for (int a = 0; a < 3; ++a) {
      const std::int64_t v = c[a] + kOff;
      if (v < 0 || v >= 2 * kOff)
        throw Error("compensate_fluid_gap: the domain spans more than 2^21 search cells on an axis");
      k = (k << 21) | static_cast<std::uint64_t>(v);
    }
    return k;
  }

  double cell_;
  std::vector<std::uint32_t> index_;
  std::unordered_map<std::uint64_t, std::pair<std::size_t, std::size_t>> ranges_;
};

// q and its images across the periodic faces it is within `reach` of (up to 8 with three
// periodic axes).
std::vector<Vec3> periodic_images(const Vec3& q, double reach, const std::vector<int>& periodic,
                                  const WallOptions& options) {
  std::vector<Vec3> images{q};
  for (int a : periodic) {
    const double L = options.domain_max[a] - options.domain_min[a];
    const std::size_t m = images.size();
    for (std::size_t k = 0; k < m; ++k) {
      if (q[a] - options.domain_min[a] < reach) images.push_back(images[k] + L * Vec3::Unit(a));
      if (options.domain_max[a] - q[a] < reach) images.push_back(images[k] - L * Vec3::Unit(a));
    }
  }
  return images;
}

// The two face slabs of a right-angle edge leave out (convex) or count twice (concave) the
// rectangle delta_1 x delta_2 of the edge's cross-section where they would meet: with the
// fluid's cells starting at delta_i off each face, inclusion-exclusion leaves
// +delta_1 delta_2 per unit length of a convex edge and -delta_1 delta_2 of a concave one after
// both faces' slabs are added. The two edge rows share it by inverse distance from the
// rectangle's centre, each over the edge length its particle stands for (half the spacing to
// its row neighbours on either side). Only perpendicular pairs of one body; where either face
// is on the lattice (delta = 0) nothing changes.
template <class MinImage>
void compensate_edges(ParticleSet& walls, const std::vector<double>& slab,
                      const std::vector<double>& slab_area, double dr, const MinImage& min_image,
                      const std::vector<int>& periodic, const WallOptions& options, GapReport& rep) {
  const double reach = 1.5 * dr, row = dr;
  // The compensated wall particles (slab != 0), searched by position.
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < walls.size(); ++i)
    if (slab[i] != 0) {
      index.push_back(i);
      lo = lo.cwiseMin(walls.position[i]), hi = hi.cwiseMax(walls.position[i]);
    }
  if (index.empty()) return;
  lo -= Vec3::Constant(reach), hi += Vec3::Constant(reach);
  for (int a : periodic) lo[a] = -std::numeric_limits<double>::infinity(), hi[a] = -lo[a];
  const ParticleCells cells(walls, reach, lo, hi);
  std::vector<double> add(walls.size(), 0.0);
  for (std::size_t w : index) {
    const Vec3 q = walls.position[w], n = walls.normal[w];
    const std::vector<Vec3> images = periodic_images(q, reach, periodic, options);
    double best = reach, sign = 0, partner = 0, share = 0.5;
    Vec3 edge = Vec3::Zero();  // the edge's direction, n x m of the partner found
    for (const Vec3& qi : images)
      cells.around(qi, reach, [&](std::uint32_t v) {
        if (v == w || slab[v] == 0 || walls.body[v] != walls.body[w]) return;
        const Vec3& m = walls.normal[v];
        if (std::abs(n.dot(m)) > 0.05) return;  // not a right angle
        const Vec3 d = min_image(walls.position[v] - q);
        const double dist = d.norm();
        if (dist >= best) return;
        // a_w = d.m: w's distance from v's plane, a_v = d.n: v's from w's (signed); the signs
        // tell convex (each behind the other's plane) from concave (each in front). Both must be
        // the row nearest the edge: less than a spacing from the other face's plane.
        const double aw = d.dot(m), av = d.dot(n);
        if (std::abs(aw) >= row || std::abs(av) >= row || aw == 0 || av == 0) return;
        if ((aw > 0) != (av < 0)) return;  // one in front, one behind: not an edge pair
        best = dist, sign = av < 0 ? 1.0 : -1.0, partner = slab[v], edge = n.cross(m).normalized();
        // The rectangle's centre is delta_w/2 and delta_v/2 off the two planes at the edge:
        // each row's share falls with its distance from it (inverse-distance weights).
        const double dw = std::hypot(std::abs(aw) + 0.5 * slab[v], 0.5 * slab[w]);
        const double dv = std::hypot(std::abs(av) + 0.5 * slab[w], 0.5 * slab[v]);
        share = dv / (dw + dv);
      });
    if (sign == 0) continue;
    // The edge length w stands for: half the distances to its row neighbours on either side
    // along the edge (same face, same distance from the edge), one of them at a row's end.
    double ahead = reach, behind = reach;
    for (const Vec3& qi : images)
      cells.around(qi, reach, [&](std::uint32_t u) {
        if (u == w || slab[u] == 0 || walls.body[u] != walls.body[w] || walls.normal[u].dot(n) < 0.999) return;
        const Vec3 d = min_image(walls.position[u] - q);
        if (std::abs(d.dot(n)) > 1e-6 * dr) return;               // another plane
        const double along = d.dot(edge);
        if ((d - along * edge).norm() > 0.25 * dr) return;         // another row
        if (along > 0) ahead = std::min(ahead, along);
        if (along < 0) behind = std::min(behind, -along);
      });
    const bool a = ahead < reach, b = behind < reach;
    const double length = a && b ? 0.5 * (ahead + behind) : a ? ahead : b ? behind : std::sqrt(slab_area[w]);
    add[w] = sign * share * slab[w] * partner * length;
  }
  for (std::size_t w : index)
    if (add[w] != 0) {
      const double v0 = walls.volume[w];
      walls.volume[w] = std::max(0.0, v0 + add[w]);
      rep.volume_added += walls.volume[w] - v0;
      ++rep.edge_rows;
    }
}

}  // namespace

GapReport compensate_fluid_gap(ParticleSet& walls, const ParticleSet& fluid,
                               const std::vector<WallBodySpec>& specs, const WallOptions& options,
                               const GapOptions& gap, const std::vector<double>& wall_area) {
  GapReport rep;
  const double dr = options.dr;
  if (!gap.enabled || walls.empty() || fluid.empty()) return rep;
  if (dr <= 0) throw Error("compensate_fluid_gap: dr must be positive");
  if (fluid.size() > std::numeric_limits<std::uint32_t>::max())
    throw Error("compensate_fluid_gap: more than 2^32 fluid particles");
  const double R = gap.lateral_radius_dr * dr, H = gap.max_gap_dr * dr;
  const double reach = std::sqrt(R * R + H * H);

  // Periodic images: a wall particle near a periodic face looks for fluid across the seam too.
  std::vector<int> periodic;
  for (int a : options.periodic_axes)
    if (a >= 0 && a < 3 && options.domain_max[a] > options.domain_min[a]) periodic.push_back(a);

  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i = 0; i < walls.size(); ++i)
    if (walls.kind[i] == Kind::Wall) lo = lo.cwiseMin(walls.position[i]), hi = hi.cwiseMax(walls.position[i]);
  if (!(lo.array() <= hi.array()).all()) return rep;  // no wall particles
  lo -= Vec3::Constant(reach), hi += Vec3::Constant(reach);
  for (int a : periodic) lo[a] = -std::numeric_limits<double>::infinity(), hi[a] = -lo[a];
  const ParticleCells cells(fluid, reach, lo, hi);

  // Per body: layer spacing D, fractions; the layer-1 child of each wall particle (face offset
  // at exactly D behind it), found by parent id.
  std::unordered_map<int, std::size_t> spec_of_body;
  for (std::size_t s = 0; s < specs.size(); ++s) spec_of_body.emplace(specs[s].body_index, s);
  std::unordered_map<std::int64_t, std::size_t> index_of_id;
  for (std::size_t i = 0; i < walls.size(); ++i)
    if (walls.kind[i] == Kind::Wall) index_of_id.emplace(static_cast<std::int64_t>(walls.id[i]), i);
  auto min_image = [&](Vec3 d) {
    for (int a : periodic) {
      const double L = options.domain_max[a] - options.domain_min[a];
      d[a] -= L * std::round(d[a] / L);
    }
    return d;
  };
  auto spacing = [&](const WallBodySpec& s) { return s.layer_spacing > 0 ? s.layer_spacing : dr; };
  // A wall particle's area: merging (generate_walls step 4) only ever ADDS a removed
  // particle's volume to a kept one, so volume / (D f_k) of the wall particle and of each of its
  // face-offset children (layer k at exactly k D behind it) is an upper bound of the area, exact
  // for any of them that took no merged volume: the smallest is the estimate, and the merged
  // remainder is kept as it is rather than scaled. A particle whose layers were all trimmed
  // (edge rows of a thin body) has only its own volume to go by.
  std::vector<std::size_t> first_child(walls.size(), SIZE_MAX);
  std::vector<double> area(walls.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < walls.size(); ++i) {
    if (walls.kind[i] != Kind::Fictitious || (walls.flags[i] & flag::kFill) || walls.parent[i] < 0) continue;
    const auto w = index_of_id.find(walls.parent[i]);
    const auto s = spec_of_body.find(walls.body[i]);
    if (w == index_of_id.end() || s == spec_of_body.end()) continue;
    const WallBodySpec& spec = specs[s->second];
    const double D = spacing(spec);
    const double depth = min_image(walls.position[w->second] - walls.position[i]).dot(walls.normal[w->second]);
    const double k = std::round(depth / D);
    if (k < 1 || k > spec.layers || std::abs(depth - k * D) > 1e-6 * dr) continue;
    const LayerFractions f = layer_fractions(options.volume_rule, dr, D, spec.layers);
    const double fk = k == 1 ? f.first : 1.0;
    area[w->second] = std::min(area[w->second], walls.volume[i] / (D * fk));
    if (k == 1) first_child[w->second] = i;
  }

  rep.gap_min_dr = std::numeric_limits<double>::infinity();
  rep.gap_max_dr = 0;
  // Per wall particle, for the edge pass below: its slab thickness delta (0 where unchanged)
  // and its area.
  std::vector<double> slab(walls.size(), 0.0), slab_area(walls.size(), 0.0);
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (walls.kind[w] != Kind::Wall) continue;
    ++rep.walls;
    const auto s = spec_of_body.find(walls.body[w]);
    if (s == spec_of_body.end()) continue;
    if (specs[s->second].layout == WallLayout::Lattice) {  // on the fluid lattice by construction
      ++rep.on_lattice;
      continue;
    }
    const Vec3 q = walls.position[w], n = walls.normal[w];
    double g = std::numeric_limits<double>::infinity();
    const std::vector<Vec3> images = periodic_images(q, reach, periodic, options);
    for (const Vec3& qi : images)
      cells.around(qi, reach, [&](std::uint32_t f) {
        const Vec3 d = fluid.position[f] - qi;
        const double h = d.dot(n);
        // h > 0: fluid behind the wall (the other side of a thin plate) is not this side's gap.
        if (h <= 0 || h >= H || h >= g) return;
        if (d.squaredNorm() - h * h < R * R) g = h;
      });
    if (!std::isfinite(g)) {
      ++rep.no_fluid;
      continue;
    }
    rep.gap_min_dr = std::min(rep.gap_min_dr, g / dr);
    rep.gap_max_dr = std::max(rep.gap_max_dr, g / dr);
    const double delta = g - 0.5 * dr;
    // On the lattice the computed g differs from dr/2 by rounding only: leave it bit-identical.
    if (std::abs(delta) < 1e-6 * dr) {
      ++rep.on_lattice;
      continue;
    }
    const WallBodySpec& spec = specs[s->second];
    const double D = spacing(spec);
    const LayerFractions f = layer_fractions(options.volume_rule, dr, D, spec.layers);
    const std::size_t id = static_cast<std::size_t>(walls.id[w]);
    const double A = id < wall_area.size() && wall_area[id] > 0 ? wall_area[id]
                     : f.wall > 0 ? std::min(area[w], walls.volume[w] / (D * f.wall))
                                  : area[w];
    if (!std::isfinite(A)) continue;  // no layers and no wall fraction: area unknown
    slab[w] = delta, slab_area[w] = A;
    const double merged = walls.volume[w] - A * D * f.wall;  // volume merged into it, kept as is
    const std::size_t child = first_child[w];
    double shift = gap.second_order && child != SIZE_MAX ? delta * delta / (2 * D * D) : 0.0;
    double f0 = f.wall + delta / D + shift;
    if (f0 < 0 || f0 > gap.max_fraction || shift > f.first) {
      // Far outside the expected gaps (a hole in the fluid, a fluid set from another lattice):
      // first order only, clamped, so no volume turns negative.
      shift = 0;
      f0 = std::clamp(f.wall + delta / D, 0.0, gap.max_fraction);
      ++rep.clamped;
    }
    const double v0 = walls.volume[w];
    walls.volume[w] = A * D * f0 + merged;
    rep.volume_added += walls.volume[w] - v0;
    if (shift > 0) {
      const double take = std::min(A * D * shift, walls.volume[child]);
      walls.volume[child] -= take;
      rep.volume_added -= take;
    }
    ++rep.compensated;
  }
  if (gap.edges) compensate_edges(walls, slab, slab_area, dr, min_image, periodic, options, rep);
  if (!std::isfinite(rep.gap_min_dr)) rep.gap_min_dr = 0;
  return rep;
}

}  // namespace sphworks::geometry
