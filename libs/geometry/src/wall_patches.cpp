// Surface analysis for wall sampling: welding, planar patches, their lattice sampling (with
// exact cell areas), and the point grid. See wall_sampling.hpp for the conventions.
#include "wall_internal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>

namespace sphworks::geometry::wall {

namespace {

using P2 = Eigen::Vector2d;

double cross2(const P2& a, const P2& b) { return a.x() * b.y() - a.y() * b.x(); }

double polygon_area(const std::vector<P2>& p) {
  double s = 0;
  for (std::size_t i = 0; i < p.size(); ++i) s += cross2(p[i], p[(i + 1) % p.size()]);
  return 0.5 * s;
}

// Sutherland-Hodgman: the part of `poly` left of the directed line a -> b.
std::vector<P2> clip_left(const std::vector<P2>& poly, const P2& a, const P2& b) {
  std::vector<P2> out;
  const P2 d = b - a;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const P2& p = poly[i];
    const P2& q = poly[(i + 1) % poly.size()];
    const double sp = cross2(d, p - a), sq = cross2(d, q - a);
    if (sp >= 0) out.push_back(p);
    if ((sp >= 0) != (sq >= 0)) out.push_back(p + (q - p) * (sp / (sp - sq)));
  }
  return out;
}

double point_segment_distance(const P2& p, const P2& a, const P2& b) {
  const P2 d = b - a;
  const double L2 = d.squaredNorm();
  const double t = L2 > 0 ? std::clamp((p - a).dot(d) / L2, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

struct Node {
  double area = 0;
  bool inside = false;
};

}  // namespace

WeldedMesh weld(const TriangleMesh& mesh) {
  WeldedMesh m;
  std::map<std::array<double, 3>, std::uint32_t> index;
  std::vector<std::uint32_t> remap(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& v = mesh.vertices[i];
    auto [it, fresh] = index.try_emplace({v.x(), v.y(), v.z()},
                                         static_cast<std::uint32_t>(m.vertices.size()));
    if (fresh) m.vertices.push_back(v);
    remap[i] = it->second;
  }
  Vec3 lo, hi;
  const double scale = mesh.bounds(lo, hi) ? (hi - lo).norm() : 1.0;
  for (const auto& t : mesh.triangles) {
    const std::array<std::uint32_t, 3> w{remap[t[0]], remap[t[1]], remap[t[2]]};
    const Vec3 c = (m.vertices[w[1]] - m.vertices[w[0]]).cross(m.vertices[w[2]] - m.vertices[w[0]]);
    const double area = 0.5 * c.norm();
    if (!(area > 1e-14 * scale * scale)) continue;  // degenerate: its points lie on neighbours' edges
    m.triangles.push_back(w);
    m.normals.push_back(c / c.norm());
    m.areas.push_back(area);
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::pair<std::size_t, int>>> edges;
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int e = 0; e < 3; ++e) {
      const auto a = m.triangles[t][e], b = m.triangles[t][(e + 1) % 3];
      edges[{std::min(a, b), std::max(a, b)}].push_back({t, e});
    }
  m.neighbours.assign(m.triangles.size(), {-1, -1, -1});
  for (const auto& [key, uses] : edges) {
    if (uses.size() == 2) {
      m.neighbours[uses[0].first][uses[0].second] = static_cast<std::int64_t>(uses[1].first);
      m.neighbours[uses[1].first][uses[1].second] = static_cast<std::int64_t>(uses[0].first);
    } else if (uses.size() > 2) {
      for (const auto& [t, e] : uses) m.neighbours[t][e] = -2;
    }
  }
  return m;
}

namespace {

// Lattice sampling of one planar patch: nodes inside the patch, each owning the patch area in
// its cell; cells of the patch whose node falls outside give their area to the nearest inside
// node, so the areas sum to the patch area. Returns false when the patch is too small for a
// lattice (fewer than two inside nodes): it is then sampled as a curved region.
bool sample_patch(const WeldedMesh& m, PlanarPatch& patch, const AnalysisOptions& o) {
  const PatchFrame& f = patch.frame;
  auto to2 = [&](const Vec3& p) { return P2((p - f.o).dot(f.u), (p - f.o).dot(f.v)); };
  std::map<std::pair<std::int64_t, std::int64_t>, Node> nodes;
  std::vector<std::pair<P2, P2>> border;
  P2 lo(1e300, 1e300), hi(-1e300, -1e300);
  std::map<std::uint32_t, char> member;
  for (auto t : patch.triangles) member[t] = 1;
  for (auto t : patch.triangles) {
    std::array<P2, 3> q;
    for (int k = 0; k < 3; ++k) q[k] = to2(m.vertices[m.triangles[t][k]]);
    if (cross2(q[1] - q[0], q[2] - q[0]) < 0) std::swap(q[1], q[2]);  // counter-clockwise in (u, v)
    for (int e = 0; e < 3; ++e) {
      const auto nb = m.neighbours[t][e];
      if (nb < 0 || !member.count(static_cast<std::uint32_t>(nb)))
        border.push_back({to2(m.vertices[m.triangles[t][e]]), to2(m.vertices[m.triangles[t][(e + 1) % 3]])});
    }
    P2 tlo = q[0].cwiseMin(q[1]).cwiseMin(q[2]), thi = q[0].cwiseMax(q[1]).cwiseMax(q[2]);
    lo = lo.cwiseMin(tlo);
    hi = hi.cwiseMax(thi);
    const auto i0 = static_cast<std::int64_t>(std::floor((tlo.x() - f.ou) / f.su));
    const auto i1 = static_cast<std::int64_t>(std::floor((thi.x() - f.ou) / f.su));
    const auto j0 = static_cast<std::int64_t>(std::floor((tlo.y() - f.ov) / f.sv));
    const auto j1 = static_cast<std::int64_t>(std::floor((thi.y() - f.ov) / f.sv));
    const double tol = 1e-12 * (thi - tlo).norm();
    for (auto i = i0; i <= i1; ++i)
      for (auto j = j0; j <= j1; ++j) {
        const double x0 = f.ou + i * f.su, y0 = f.ov + j * f.sv;
        std::vector<P2> cell{{x0, y0}, {x0 + f.su, y0}, {x0 + f.su, y0 + f.sv}, {x0, y0 + f.sv}};
        for (int e = 0; e < 3 && !cell.empty(); ++e) cell = clip_left(cell, q[e], q[(e + 1) % 3]);
        const double a = cell.size() >= 3 ? polygon_area(cell) : 0.0;
        const P2 c(f.ou + (i + 0.5) * f.su, f.ov + (j + 0.5) * f.sv);
        bool inside = true;  // closed test: a node on a border is inside (duplicates merge later)
        for (int e = 0; e < 3; ++e)
          if (cross2(q[(e + 1) % 3] - q[e], c - q[e]) < -tol * (q[(e + 1) % 3] - q[e]).norm()) inside = false;
        if (a <= 0 && !inside) continue;
        Node& n = nodes[{i, j}];
        n.area += a;
        n.inside = n.inside || inside;
      }
  }
  std::vector<std::pair<std::int64_t, std::int64_t>> in_keys;
  for (const auto& [k, n] : nodes)
    if (n.inside) in_keys.push_back(k);
  if (in_keys.size() < 2) return false;
  // Cell areas inside the patch before the orphan transfer: the extension areas need them.
  std::map<std::pair<std::int64_t, std::int64_t>, double> inside_area;
  for (const auto& [k, n] : nodes) inside_area[k] = n.area;
  // Orphan cells (area but the node outside): give the area to the nearest inside node.
  for (auto& [k, n] : nodes) {
    if (n.inside || n.area <= 0) continue;
    const P2 c(f.ou + (k.first + 0.5) * f.su, f.ov + (k.second + 0.5) * f.sv);
    double best = 1e300;
    Node* target = nullptr;
    for (int ring = 1; ring <= 3 && !target; ++ring)
      for (auto i = k.first - ring; i <= k.first + ring; ++i)
        for (auto j = k.second - ring; j <= k.second + ring; ++j) {
          auto it = nodes.find({i, j});
          if (it == nodes.end() || !it->second.inside) continue;
          const P2 d(f.ou + (i + 0.5) * f.su - c.x(), f.ov + (j + 0.5) * f.sv - c.y());
          if (d.norm() < best) best = d.norm(), target = &it->second;
        }
    if (!target) {  // rare (a cell more than three cells from any inside node): full search
      for (const auto& key : in_keys) {
        const P2 d(f.ou + (key.first + 0.5) * f.su - c.x(), f.ov + (key.second + 0.5) * f.sv - c.y());
        if (d.norm() < best) best = d.norm(), target = &nodes[key];
      }
    }
    target->area += n.area;
    n.area = 0;
  }
  for (const auto& key : in_keys) {
    const Node& n = nodes[key];
    Sample s;
    s.position = f.node(key.first, key.second);
    s.normal = f.n;
    s.area = n.area;
    s.cell_u = f.su;
    s.cell_v = f.sv;
    const P2 c(f.ou + (key.first + 0.5) * f.su, f.ov + (key.second + 0.5) * f.sv);
    for (const auto& [a, b] : border) s.border_distance = std::min(s.border_distance, point_segment_distance(c, a, b));
    patch.samples.push_back(s);
  }
  // Extension nodes: the lattice continued past the borders, within reach of the patch.
  if (o.extension_reach > 0) {
    const auto M = static_cast<std::int64_t>(std::ceil(o.extension_reach / std::min(f.su, f.sv))) + 1;
    const double cell = f.su * f.sv;
    std::map<std::pair<std::int64_t, std::int64_t>, std::size_t> ext_index;
    const auto i0 = static_cast<std::int64_t>(std::floor((lo.x() - f.ou) / f.su)) - M;
    const auto i1 = static_cast<std::int64_t>(std::floor((hi.x() - f.ou) / f.su)) + M;
    const auto j0 = static_cast<std::int64_t>(std::floor((lo.y() - f.ov) / f.sv)) - M;
    const auto j1 = static_cast<std::int64_t>(std::floor((hi.y() - f.ov) / f.sv)) + M;
    for (auto i = i0; i <= i1; ++i)
      for (auto j = j0; j <= j1; ++j) {
        auto it = nodes.find({i, j});
        if (it != nodes.end() && it->second.inside) continue;
        const P2 c(f.ou + (i + 0.5) * f.su, f.ov + (j + 0.5) * f.sv);
        double d = 1e300;
        for (const auto& [a, b] : border) d = std::min(d, point_segment_distance(c, a, b));
        if (d > o.extension_reach) continue;
        auto a = inside_area.find({i, j});
        ext_index[{i, j}] = patch.extension.size();
        patch.extension.push_back(f.node(i, j));
        patch.extension_area.push_back(cell - (a == inside_area.end() ? 0.0 : a->second));
      }
    // Inside nodes whose cell sticks out of the patch (off-lattice borders): the outside part
    // goes to the nearest extension node, mirroring the orphan transfer above.
    for (const auto& key : in_keys) {
      const double out = cell - inside_area[key];
      if (out <= 1e-12 * cell) continue;
      double best = 1e300;
      std::size_t target = SIZE_MAX;
      for (int ring = 1; ring <= 2 && target == SIZE_MAX; ++ring)
        for (auto i = key.first - ring; i <= key.first + ring; ++i)
          for (auto j = key.second - ring; j <= key.second + ring; ++j) {
            auto it = ext_index.find({i, j});
            if (it == ext_index.end()) continue;
            const double d = std::hypot((i - key.first) * f.su, (j - key.second) * f.sv);
            if (d < best) best = d, target = it->second;
          }
      if (target != SIZE_MAX) patch.extension_area[target] += out;
    }
  }
  return true;
}

PatchFrame make_frame(const WeldedMesh& m, const std::vector<std::uint32_t>& tris, const AnalysisOptions& o,
                      bool& aligned, int& axis, double& plane) {
  PatchFrame f;
  Vec3 n = Vec3::Zero();
  for (auto t : tris) n += m.areas[t] * m.normals[t];
  n.normalize();
  n.cwiseAbs().maxCoeff(&axis);
  aligned = std::abs(n[axis]) >= 1 - 1e-12;
  if (aligned) {
    const int a = axis, ua = (a + 1) % 3, va = (a + 2) % 3;
    f.n = Vec3::Zero();
    f.n[a] = n[a] > 0 ? 1.0 : -1.0;
    f.u = Vec3::Unit(ua);
    f.v = Vec3::Unit(va);
    plane = 0;
    std::size_t cnt = 0;
    for (auto t : tris)
      for (auto vi : m.triangles[t]) plane += m.vertices[vi][a], ++cnt;
    plane /= static_cast<double>(cnt);
    f.o = Vec3::Zero();
    f.o[a] = plane;
    f.ou = o.lattice_origin[ua];
    f.ov = o.lattice_origin[va];
    f.su = f.sv = o.dr;
    return f;
  }
  // Oriented along the longest border edge, anchored at the bounding rectangle.
  std::map<std::uint32_t, char> member;
  for (auto t : tris) member[t] = 1;
  Vec3 best = Vec3::Zero();
  for (auto t : tris)
    for (int e = 0; e < 3; ++e) {
      const auto nb = m.neighbours[t][e];
      if (nb >= 0 && member.count(static_cast<std::uint32_t>(nb))) continue;
      const Vec3 d = m.vertices[m.triangles[t][(e + 1) % 3]] - m.vertices[m.triangles[t][e]];
      if (d.norm() > best.norm()) best = d;
    }
  f.n = n;
  f.u = (best - best.dot(n) * n).normalized();
  f.v = n.cross(f.u);
  f.o = m.vertices[m.triangles[tris[0]][0]];
  double ulo = 1e300, uhi = -1e300, vlo = 1e300, vhi = -1e300;
  for (auto t : tris)
    for (auto vi : m.triangles[t]) {
      const Vec3 d = m.vertices[vi] - f.o;
      ulo = std::min(ulo, d.dot(f.u)), uhi = std::max(uhi, d.dot(f.u));
      vlo = std::min(vlo, d.dot(f.v)), vhi = std::max(vhi, d.dot(f.v));
    }
  const double nu = std::max(1.0, std::round((uhi - ulo) / o.dr));
  const double nv = std::max(1.0, std::round((vhi - vlo) / o.dr));
  f.ou = ulo;
  f.ov = vlo;
  f.su = (uhi - ulo) / nu;
  f.sv = (vhi - vlo) / nv;
  return f;
}

}  // namespace

SurfaceAnalysis analyse_and_sample_planar(const WeldedMesh& m, const AnalysisOptions& o) {
  SurfaceAnalysis out;
  const std::size_t nt = m.triangles.size();
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const auto& v : m.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double tol = 1e-9 * (1.0 + (nt ? (hi - lo).norm() : 0.0));
  std::vector<std::int64_t> patch_of(nt, -1);
  std::vector<std::vector<std::uint32_t>> patches;
  for (std::size_t seed = 0; seed < nt; ++seed) {
    if (patch_of[seed] >= 0) continue;
    const auto pid = static_cast<std::int64_t>(patches.size());
    patches.emplace_back();
    std::vector<std::uint32_t> stack{static_cast<std::uint32_t>(seed)};
    patch_of[seed] = pid;
    const Vec3 n0 = m.normals[seed], p0 = m.vertices[m.triangles[seed][0]];
    while (!stack.empty()) {
      const auto t = stack.back();
      stack.pop_back();
      patches.back().push_back(t);
      for (auto nb : m.neighbours[t]) {
        if (nb < 0 || patch_of[nb] >= 0) continue;
        if (m.normals[nb].dot(n0) < 1 - 1e-10) continue;
        bool coplanar = true;
        for (auto vi : m.triangles[nb]) coplanar = coplanar && std::abs((m.vertices[vi] - p0).dot(n0)) <= tol;
        if (!coplanar) continue;
        patch_of[nb] = pid;
        stack.push_back(static_cast<std::uint32_t>(nb));
      }
    }
    std::sort(patches.back().begin(), patches.back().end());
  }
  std::vector<char> curved(nt, 0);
  for (auto& tris : patches) {
    bool aligned;
    int axis;
    double plane = 0;
    PlanarPatch p;
    p.triangles = tris;
    p.frame = make_frame(m, tris, o, aligned, axis, plane);
    if (aligned && std::find(o.periodic_axes.begin(), o.periodic_axes.end(), axis) != o.periodic_axes.end() &&
        (std::abs(plane - o.domain_min[axis]) <= tol || std::abs(plane - o.domain_max[axis]) <= tol)) {
      ++out.periodic_skipped;  // a face on a periodic domain face gets no wall
      continue;
    }
    double area = 0;
    for (auto t : tris) area += m.areas[t];
    if (area >= 6.0 * o.dr * o.dr && sample_patch(m, p, o)) {  // else too small for a lattice
      out.planar.push_back(std::move(p));
    } else {
      for (auto t : tris) curved[t] = 1;
    }
  }
  // Curved triangles grouped into edge-connected regions.
  std::vector<char> seen(nt, 0);
  for (std::size_t s = 0; s < nt; ++s) {
    if (!curved[s] || seen[s]) continue;
    std::vector<std::uint32_t> region, stack{static_cast<std::uint32_t>(s)};
    seen[s] = 1;
    while (!stack.empty()) {
      const auto t = stack.back();
      stack.pop_back();
      region.push_back(t);
      for (auto nb : m.neighbours[t])
        if (nb >= 0 && curved[nb] && !seen[nb]) seen[nb] = 1, stack.push_back(static_cast<std::uint32_t>(nb));
    }
    std::sort(region.begin(), region.end());
    out.curved_regions.push_back(std::move(region));
  }
  return out;
}

PointGrid::PointGrid(double cell, const std::vector<int>& periodic_axes, const Vec3& lo, const Vec3& hi)
    : cell_(cell), axes_(periodic_axes), lo_(lo), len_(hi - lo) {}

Vec3 PointGrid::wrap(const Vec3& p) const {
  Vec3 q = p;
  for (int a : axes_) {
    q[a] = lo_[a] + std::fmod(q[a] - lo_[a], len_[a]);
    if (q[a] < lo_[a]) q[a] += len_[a];
    if (q[a] >= lo_[a] + len_[a]) q[a] = lo_[a];
  }
  return q;
}

Vec3 PointGrid::diff(const Vec3& a, const Vec3& b) const {
  Vec3 d = a - b;
  for (int ax : axes_) d[ax] -= len_[ax] * std::round(d[ax] / len_[ax]);
  return d;
}

std::int64_t PointGrid::key(const Vec3& p) const {
  const auto i = static_cast<std::int64_t>(std::floor(p.x() / cell_));
  const auto j = static_cast<std::int64_t>(std::floor(p.y() / cell_));
  const auto k = static_cast<std::int64_t>(std::floor(p.z() / cell_));
  return (i * 73856093) ^ (j * 19349663) ^ (k * 83492791);
}

void PointGrid::insert(const Vec3& p, std::size_t id) {
  const Vec3 q = wrap(p);
  cells_[key(q)].push_back({q, id});
}

bool PointGrid::nearest(const Vec3& p, double r, std::size_t& id, double& dist) const {
  const Vec3 q = wrap(p);
  const int span = static_cast<int>(std::ceil(r / cell_));
  bool found = false;
  dist = r;
  // Images of q across the periodic axes (the stored points are wrapped into the domain).
  std::vector<Vec3> images{q};
  for (int a : axes_) {
    const std::size_t n = images.size();
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 lo = images[i], hi = images[i];
      lo[a] -= len_[a];
      hi[a] += len_[a];
      images.push_back(lo);
      images.push_back(hi);
    }
  }
  for (const Vec3& im : images) {
    const Vec3 c(std::floor(im.x() / cell_), std::floor(im.y() / cell_), std::floor(im.z() / cell_));
    for (int di = -span; di <= span; ++di)
      for (int dj = -span; dj <= span; ++dj)
        for (int dk = -span; dk <= span; ++dk) {
          const Vec3 cp = (c + Vec3(di + 0.5, dj + 0.5, dk + 0.5)) * cell_;
          auto it = cells_.find(key(cp));
          if (it == cells_.end()) continue;
          for (const auto& [pt, pid] : it->second) {
            const double d = (pt - im).norm();
            if (d < dist || (found && d == dist && pid < id)) {
              if (key(pt) != key(cp)) continue;  // hash collision with another cell
              dist = d, id = pid, found = true;
            }
          }
        }
  }
  return found;
}

}  // namespace sphworks::geometry::wall
