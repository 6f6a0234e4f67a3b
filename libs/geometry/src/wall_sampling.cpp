// generate_walls: wall layer, fictitious layers, trimming, merging and edge fill (see
// wall_sampling.hpp and docs/walls.md). Sampling and surface queries live in wall_*.cpp.
#include "sphworks/geometry/wall_sampling.hpp"

#include "sphworks/core/progress.hpp"

#include "sphworks/core/error.hpp"
#include "wall_internal.hpp"

#include <algorithm>
#include <optional>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <unordered_map>
#include <unordered_set>

namespace sphworks::geometry {

using wall::PointGrid;
using wall::Sample;

LayerFractions layer_fractions(WallVolumeRule rule, double dr, double layer_spacing, int layers) {
  switch (rule) {
    case WallVolumeRule::Slab: return {1.0, 1.0};
    case WallVolumeRule::HalfSlab: return {0.5, 1.0};
    case WallVolumeRule::EndCorrected: break;
  }
  if (layers < 1) return {0.5, 1.0};  // nothing to take the correction
  // Midpoint fluid nodes (spacing dr) over-count by dr^2/24 F'(0), trapezoid layers (spacing
  // D) by D^2/12 F'(0); F'(0) ~ (F(0) - F(-D))/D moves c = (dr/D)^2/24 + 1/12 of D from the
  // wall layer to the first fictitious layer.
  const double q = dr / layer_spacing;
  const double c = q * q / 24.0 + 1.0 / 12.0;
  return {0.5 - c, 1.0 + c};
}

namespace {

struct Particle {
  Vec3 pos, raw, normal;  // raw: before wrapping into the periodic domain
  double area = 0, volume = 0;
  int spec = 0;           // index into the specs
  int layer = 0;          // 0 wall, k fictitious face offset, -1 fill
  std::int64_t wall = -1; // index of the parent wall particle (face offsets)
  double border = std::numeric_limits<double>::infinity();
  bool alive = true;
  bool lattice = false;   // of a WallLayout::Lattice body: no face offsets, kBehindSurface
};

std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  return (a ^ (b + 0x9E3779B97F4A7C15ull + (a << 6) + (a >> 2))) * 0xBF58476D1CE4E5B9ull;
}

// Which planar patch each triangle belongs to (kCurved, kPeriodic for skipped ones), the
// patches at each vertex and the patch normals: what the wedge ownership needs.
constexpr int kCurved = -1, kPeriodic = -2;
struct PatchIndex {
  std::vector<int> of_triangle;
  std::vector<std::vector<int>> at_vertex;
  std::vector<Vec3> normal;
  std::vector<wall::PatchFrame> frame;
};

PatchIndex index_patches(const wall::WeldedMesh& m, const wall::SurfaceAnalysis& an) {
  PatchIndex x;
  x.of_triangle.assign(m.triangles.size(), kPeriodic);
  for (const auto& r : an.curved_regions)
    for (auto t : r) x.of_triangle[t] = kCurved;
  for (std::size_t p = 0; p < an.planar.size(); ++p) {
    x.normal.push_back(an.planar[p].frame.n);
    x.frame.push_back(an.planar[p].frame);
    for (auto t : an.planar[p].triangles) x.of_triangle[t] = static_cast<int>(p);
  }
  x.at_vertex.resize(m.vertices.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (auto v : m.triangles[t]) {
      auto& at = x.at_vertex[v];
      if (std::find(at.begin(), at.end(), x.of_triangle[t]) == at.end()) at.push_back(x.of_triangle[t]);
    }
  return x;
}

// How badly patch F's lattice, continued past the edge it shares with the perpendicular patch
// G, fits the wedge: its first row beyond G's plane sits a fraction g in (0, 1] of a cell
// beyond it; |g - 1/2| is 0 when the row lands at the cell centre (on-lattice faces) and
// approaches 1/2 when it nearly touches G's wall particles (they would merge) or leaves a
// gap. 0 when F's lattice rows do not run parallel to the edge (no preference).
double continuation_misfit(const wall::PatchFrame& F, const Vec3& n_g, const Vec3& on_edge) {
  double s;
  if (std::abs(F.u.dot(n_g)) > 1 - 1e-9) s = F.su;
  else if (std::abs(F.v.dot(n_g)) > 1 - 1e-9) s = F.sv;
  else return 0;
  const double t = (F.node(0, 0) - on_edge).dot(-n_g);
  double g = (t - s * std::floor(t / s)) / s;
  if (g < 1e-9) g = 1;
  return std::abs(g - 0.5);
}

// The patch that owns the fill around a point's nearest feature when that feature is an edge
// or vertex where two or three planar patches meet at right angles (patches on periodic faces
// do not count): the one whose continued lattice fits the wedge best (continuation_misfit,
// summed over the other patches there), ties to the lowest patch index, so the choice
// depends on the surface alone. -1 when the feature is a face, touches a curved region, or
// the angles are not right.
int wedge_owner(const wall::WeldedMesh& m, const PatchIndex& x, const wall::SurfacePoint& c) {
  std::vector<int> at;
  if (c.feature == 1) {
    const auto& tri = m.triangles[c.triangle];
    for (int e = 0; e < 3; ++e)
      if (tri[e] == c.a && tri[(e + 1) % 3] == c.b) {
        const auto nb = m.neighbours[c.triangle][e];
        if (nb < 0) return -1;  // open border or non-manifold edge
        at = {x.of_triangle[c.triangle], x.of_triangle[static_cast<std::size_t>(nb)]};
      }
  } else if (c.feature == 2) {
    at = x.at_vertex[c.a];
  }
  std::sort(at.begin(), at.end());
  at.erase(std::unique(at.begin(), at.end()), at.end());
  at.erase(std::remove(at.begin(), at.end(), kPeriodic), at.end());
  if (at.size() < 2 || at.size() > 3 || at.front() == kCurved) return -1;
  for (std::size_t i = 0; i < at.size(); ++i)
    for (std::size_t j = i + 1; j < at.size(); ++j)
      if (std::abs(x.normal[at[i]].dot(x.normal[at[j]])) > 1e-9) return -1;
  const Vec3& q = m.vertices[c.a];
  int best = -1;
  double best_misfit = 1e300;
  for (int f : at) {
    double misfit = 0;
    for (int g : at)
      if (g != f) misfit += continuation_misfit(x.frame[f], x.normal[g], q);
    if (misfit < best_misfit - 1e-9) best = f, best_misfit = misfit;
  }
  return best;
}

void check_side(const io::SurfaceBody& b, const WallBodySpec& s) {
  double vol6 = 0, up = 0;
  for (std::size_t t = 0; t < b.mesh.triangles.size(); ++t) {
    const auto& tri = b.mesh.triangles[t];
    const Vec3 &p = b.mesh.vertices[tri[0]], &q = b.mesh.vertices[tri[1]], &r = b.mesh.vertices[tri[2]];
    vol6 += p.dot(q.cross(r));
    up += (q - p).cross(r - p).z();
  }
  bool ok = true;
  if (b.closed && s.side == io::FluidSide::Outside) ok = vol6 > 0;
  if (b.closed && s.side == io::FluidSide::Inside) ok = vol6 < 0;
  if (s.side == io::FluidSide::Up) ok = up > 0;
  if (!ok)
    throw InputError(input_message(
        "surface set", "body '" + s.name + "'",
        "its triangle normals point away from the fluid side '" +
            std::string(io::fluid_side_name(s.side)) + "'",
        "wind the triangles so the right-hand normal points into the fluid, or fix the side"));
}

}  // namespace

ParticleSet generate_walls(const io::SurfaceSet& surfaces, const std::vector<WallBodySpec>& specs,
                           const WallOptions& opt, WallReport& report, Log* log) {
  const double dr = opt.dr;
  if (!(dr > 0)) throw InputError(input_message("wall options", "dr", "must be > 0", "give a positive spacing"));
  for (int a : opt.periodic_axes)
    if (a < 0 || a > 2 || !(opt.domain_max[a] > opt.domain_min[a]))
      throw InputError(input_message("wall options", "periodic axis " + std::to_string(a),
                                     "needs an axis 0..2 with domain_max > domain_min", "set the domain box"));
  report = WallReport{};
  const PointGrid wrapper(dr, opt.periodic_axes, opt.domain_min, opt.domain_max);
  const double md = opt.merge_distance_dr * dr, fill_min = opt.fill_distance_dr * dr;

  struct BodyWork {
    wall::WeldedMesh mesh;
    std::unique_ptr<wall::SurfaceQuery> query;
    std::vector<std::pair<Vec3, Vec3>> extension;  // (node, patch normal)
    std::vector<double> ext_area;                   // in-plane area of each extension node
    std::vector<int> ext_patch;                     // planar patch of each extension node
    PatchIndex patches;
    double D = 0;
    int N = 0;
    LayerFractions f{0.5, 1};
  };
  std::vector<BodyWork> work(specs.size());
  std::vector<Particle> walls, fict;

  for (std::size_t s = 0; s < specs.size(); ++s) {
    const WallBodySpec& spec = specs[s];
    const std::string place = "body '" + spec.name + "'";
    if (spec.body_index < 0 || static_cast<std::size_t>(spec.body_index) >= surfaces.bodies.size())
      throw InputError(input_message("surface set", place, "body index " + std::to_string(spec.body_index) + " is out of range",
                                     "name a body of the surface set"));
    if (spec.layers < 0 || spec.layer_spacing < 0)
      throw InputError(input_message("wall options", place, "layers and layer spacing must be >= 0", "fix the body's layers"));
    const io::SurfaceBody& body = surfaces.bodies[spec.body_index];
    check_side(body, spec);
    BodyWork& w = work[s];
    w.D = spec.layer_spacing > 0 ? spec.layer_spacing : dr;
    w.N = spec.layers;
    w.f = layer_fractions(opt.volume_rule, dr, w.D, w.N);
    w.mesh = wall::weld(body.mesh);
    WallBodyReport br;
    br.name = spec.name;
    br.body_index = spec.body_index;
    if (w.mesh.triangles.empty()) {
      br.warnings.push_back("body '" + spec.name + "' has no (non-degenerate) triangles: no walls");
      report.bodies.push_back(br);
      continue;
    }
    w.query = std::make_unique<wall::SurfaceQuery>(w.mesh);
    if (spec.layout == WallLayout::Lattice) {  // made below, once every body has its query
      if (std::abs(w.D - dr) > 1e-9 * dr)
        throw InputError(input_message(
            "wall options", place, "the lattice layout puts its layers on the fluid lattice",
            "leave layer_spacing unset (dr) or use wall_layout = \"surface\""));
      report.bodies.push_back(br);
      continue;
    }
    wall::AnalysisOptions ao{dr, opt.lattice_origin, opt.periodic_axes, opt.domain_min, opt.domain_max,
                             w.N > 0 ? (w.N + 1.0) * w.D : 0.0};
    if (log && w.mesh.triangles.size() > 100000)
      log->info("walls: body '", spec.name, "': sampling ", w.mesh.triangles.size(), " triangles");
    auto an = wall::analyse_and_sample_planar(w.mesh, ao);
    br.planar_patches = an.planar.size();
    br.curved_regions = an.curved_regions.size();
    br.periodic_patches_skipped = an.periodic_skipped;
    std::vector<Sample> samples;
    w.patches = index_patches(w.mesh, an);
    for (std::size_t pi = 0; pi < an.planar.size(); ++pi) {
      const auto& p = an.planar[pi];
      samples.insert(samples.end(), p.samples.begin(), p.samples.end());
      for (std::size_t e = 0; e < p.extension.size(); ++e) {
        w.extension.push_back({p.extension[e], p.frame.n});
        w.ext_area.push_back(p.extension_area[e]);
        w.ext_patch.push_back(static_cast<int>(pi));
      }
    }
    std::vector<Vec3> planar_pos;
    for (const auto& smp : samples) planar_pos.push_back(smp.position);
    for (std::size_t r = 0; r < an.curved_regions.size(); ++r) {
      auto c = wall::sample_curved(w.mesh, an.curved_regions[r], opt.curved_radius_dr * dr,
                                   mix(mix(opt.seed, s), r), planar_pos);
      for (const auto& smp : c) planar_pos.push_back(smp.position);
      samples.insert(samples.end(), c.begin(), c.end());
    }
    for (const auto& smp : samples) {
      Particle p;
      p.raw = smp.position;
      p.pos = wrapper.wrap(smp.position);
      p.normal = smp.normal;
      p.area = smp.area;
      p.volume = smp.area * w.D * w.f.wall;
      p.spec = static_cast<int>(s);
      p.border = smp.border_distance;
      walls.push_back(p);
    }
    report.bodies.push_back(br);
  }

  // Lattice-layout bodies: the fluid lattice's nodes behind each. Faces in contact with another
  // body (a box standing on the floor) are left out of the query, so that the nodes inside
  // the body take their normals from its free faces; a node two lattice bodies share is the
  // first one's.
  // Lattice indices packed into one key (21 bits per axis, offset to non-negative: a million
  // nodes per axis either side of the origin).
  auto key = [](const std::array<std::int64_t, 3>& i) {
    constexpr std::int64_t kOffset = 1 << 20;
    for (std::int64_t v : i)
      if (v < -kOffset || v >= kOffset)
        throw Error("wall generation: a lattice-layout node more than 2^20 spacings from the lattice origin");
    return (static_cast<std::uint64_t>(i[0] + kOffset) << 42) |
           (static_cast<std::uint64_t>(i[1] + kOffset) << 21) |
           static_cast<std::uint64_t>(i[2] + kOffset);
  };
  std::unordered_set<std::uint64_t> taken;
  for (std::size_t s = 0; s < specs.size(); ++s) {
    if (specs[s].layout != WallLayout::Lattice || !work[s].query) continue;
    const auto& mesh = surfaces.bodies[specs[s].body_index].mesh;
    TriangleMesh free_faces;
    free_faces.vertices = mesh.vertices;
    for (const auto& tri : mesh.triangles) {
      const Vec3 c = (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3.0;
      bool contact = false;
      for (std::size_t o = 0; o < specs.size() && !contact; ++o)
        contact = o != s && work[o].query && work[o].query->distance(c) < 1e-6 * dr;
      if (!contact) free_faces.triangles.push_back(tri);
    }
    const wall::WeldedMesh fm = wall::weld(free_faces);
    if (fm.triangles.empty()) continue;
    const wall::SurfaceQuery fq(fm);
    wall::AnalysisOptions ao{dr, opt.lattice_origin, opt.periodic_axes, opt.domain_min, opt.domain_max, 0.0};
    const double front = (opt.fluid_clearance_dr - 1e-6) * dr;
    const auto nodes = wall::lattice_nodes(fm, fq, ao, (work[s].N + 1.0) * dr, front);
    std::unordered_map<std::uint64_t, std::size_t> wall_at;  // this body's wall nodes by index
    std::vector<const wall::LatticeNode*> deeper;
    for (const auto& n : nodes) {
      if (!taken.insert(key(n.index)).second) {
        ++report.bodies[s].merged;
        continue;
      }
      if (n.depth >= dr) {
        deeper.push_back(&n);
        continue;
      }
      Particle p;
      p.raw = n.position;
      p.pos = wrapper.wrap(n.position);
      p.normal = n.normal;
      p.volume = dr * dr * dr;
      p.spec = static_cast<int>(s);
      p.lattice = true;
      wall_at.emplace(key(n.index), walls.size());
      walls.push_back(p);
    }
    // A node k dr deep (k >= 1) behind a face has its wall node k dr along its normal: its
    // parent, as for a face offset; behind edges and corners there is none (a fill particle).
    for (const wall::LatticeNode* n : deeper) {
      Particle p;
      p.raw = n->position;
      p.pos = wrapper.wrap(n->position);
      p.normal = n->normal;
      p.volume = dr * dr * dr;
      p.spec = static_cast<int>(s);
      p.lattice = true;
      p.layer = -1;
      const double k = std::floor(n->depth / dr);
      const Vec3 t = (n->position + k * dr * n->normal - opt.lattice_origin) / dr;
      std::array<std::int64_t, 3> ti{};
      bool on_node = true;
      for (int a = 0; a < 3; ++a) {
        ti[a] = static_cast<std::int64_t>(std::llround(t[a] - 0.5));
        on_node = on_node && std::abs(t[a] - 0.5 - static_cast<double>(ti[a])) < 1e-6;
      }
      if (const auto it = on_node ? wall_at.find(key(ti)) : wall_at.end(); it != wall_at.end()) {
        p.layer = static_cast<int>(k);
        p.wall = static_cast<std::int64_t>(it->second);
      }
      fict.push_back(p);
    }
  }

  // Face offsets, layer by layer (shallower layers come first and win merges), trimmed where
  // a point is nearer to another part of its own surface than its depth.
  int max_layers = 0;
  for (const auto& w : work) max_layers = std::max(max_layers, w.N);
  std::vector<char> thin(walls.size(), 0);
  std::vector<Particle> trimmed;  // fill candidates after the extension nodes
  for (int k = 1; k <= max_layers; ++k)
    for (std::size_t i = 0; i < walls.size(); ++i) {
      const BodyWork& w = work[walls[i].spec];
      if (k > w.N || walls[i].lattice) continue;
      Particle p = walls[i];
      p.raw = walls[i].raw - (k * w.D) * walls[i].normal;
      p.pos = wrapper.wrap(p.raw);
      if (w.query->distance(p.raw) < k * w.D - 1e-6 * dr) {
        ++report.bodies[p.spec].trimmed;
        if (walls[i].border > w.N * w.D + dr) thin[i] = 1;
        p.layer = -1;
        p.volume = walls[i].area * w.D;
        trimmed.push_back(p);
        continue;
      }
      p.layer = k;
      p.wall = static_cast<std::int64_t>(i);
      p.volume = walls[i].area * w.D * (k == 1 ? w.f.first : 1.0);
      fict.push_back(p);
    }

  // Merging: every particle against the earlier kept ones (minimum image on periodic axes).
  PointGrid all(std::max(md, 1e-3 * dr), opt.periodic_axes, opt.domain_min, opt.domain_max);
  std::vector<Particle*> order;
  for (auto& p : walls) order.push_back(&p);
  for (auto& p : fict) order.push_back(&p);
  std::optional<Progress> merging;
  if (log) merging.emplace(*log, "walls: merging", order.size(), "particles");
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (merging && (i & 4095) == 0) merging->update(i);
    std::size_t j;
    double d;
    if (md > 0 && all.nearest(order[i]->pos, md, j, d)) {
      order[j]->volume += order[i]->volume;  // the kept particle represents both volumes
      order[i]->alive = false;
      ++report.bodies[order[i]->spec].merged;
      continue;
    }
    all.insert(order[i]->pos, i);
  }
  if (merging) merging->finish();

  // Edge and corner fill from the patch lattices extended past their borders, in two passes.
  // 1. Right-angle wedges and corners (the nearest surface feature an edge or vertex where
  //    planar patches meet at 90 degrees): ONE patch owns the whole wedge (the lowest index of
  //    those meeting there) and its lattice, continued past its border at depths 0..N D with
  //    the layer volume fractions, fills it. Behind a 90-degree edge the owner's continued
  //    layers are planes parallel to the other face, so the wedge quadrature joins the owner's
  //    own layers seamlessly and meets the other face's layers exactly as the fluid meets a
  //    wall (midpoint nodes against layers at k D, end-corrected); no half-cell interleaving.
  //    A candidate closer than the merge distance to a kept particle gives it its volume.
  // 2. Everything else (other edge angles, curved regions, trimmed face offsets): the greedy
  //    scheme - a candidate is kept at least fill_distance from the body's particles.
  std::vector<PointGrid> body_grid;
  for (std::size_t s = 0; s < specs.size(); ++s)
    body_grid.emplace_back(std::max(fill_min, 1e-3 * dr), opt.periodic_axes, opt.domain_min, opt.domain_max);
  for (std::size_t i = 0; i < order.size(); ++i)
    if (order[i]->alive) body_grid[order[i]->spec].insert(order[i]->pos, i);
  std::vector<Particle> fills;
  auto keep_fill = [&](Particle f) {
    body_grid[f.spec].insert(f.pos, order.size() + fills.size());
    all.insert(f.pos, order.size() + fills.size());
    fills.push_back(f);
  };
  auto outside_periodic = [&](const Vec3& raw) {  // an image of a candidate made in the domain
    for (int a : opt.periodic_axes)
      if (raw[a] < opt.domain_min[a] || raw[a] >= opt.domain_max[a]) return true;
    return false;
  };
  std::vector<std::vector<Particle>> fallback(specs.size());
  for (std::size_t s = 0; s < specs.size(); ++s) {
    const BodyWork& w = work[s];
    if (!w.query || w.N == 0) continue;
    for (std::size_t e = 0; e < w.extension.size(); ++e)
      for (int k = 0; k <= w.N; ++k) {
        const Vec3 raw = w.extension[e].first - (k * w.D) * w.extension[e].second;
        const auto c = w.query->classify(raw);
        // Wedges keep nodes to (N + 1) D from the edge, half a cell past the layers' reach, so
        // the round boundary of the wedge leaves no hole at the depth of the last layer.
        if (c.on_border || !c.behind || c.distance > (w.N + 1.0) * w.D * (1 + 1e-9)) continue;
        const double cell = w.ext_area[e];
        Particle f;
        f.raw = raw;
        f.pos = wrapper.wrap(raw);
        f.spec = static_cast<int>(s);
        f.layer = -1;
        const int owner = wedge_owner(w.mesh, w.patches, c);
        if (owner < 0) {  // not a right-angle wedge or corner: greedy pass
          if (c.distance > (w.N + 0.5) * w.D * (1 + 1e-9)) continue;
          f.volume = cell * w.D;
          fallback[s].push_back(f);
          continue;
        }
        if (owner != w.ext_patch[e] || outside_periodic(raw)) continue;
        f.volume = cell * w.D * (k == 0 ? w.f.wall : k == 1 ? w.f.first : 1.0);
        std::size_t j;
        double d;
        if (md > 0 && all.nearest(f.pos, md, j, d)) {
          (j < order.size() ? order[j]->volume : fills[j - order.size()].volume) += f.volume;
          ++report.bodies[s].merged;
          continue;
        }
        keep_fill(f);
      }
  }
  for (std::size_t s = 0; s < specs.size(); ++s) {
    for (const Particle& t : trimmed)
      if (t.spec == static_cast<int>(s)) fallback[s].push_back(t);
    for (Particle f : fallback[s]) {
      if (body_grid[s].any_within(f.pos, fill_min) || all.any_within(f.pos, md)) continue;
      f.wall = -1;
      keep_fill(f);
    }
  }

  // Ids: kept wall particles first, then fictitious (face offsets by layer, then fill).
  std::vector<std::int64_t> wall_id(walls.size(), -1);
  std::vector<PointGrid> wall_grid;
  for (std::size_t s = 0; s < specs.size(); ++s) wall_grid.emplace_back(dr, opt.periodic_axes, opt.domain_min, opt.domain_max);
  std::int64_t next = 0;
  for (std::size_t i = 0; i < walls.size(); ++i)
    if (walls[i].alive) {
      wall_id[i] = next++;
      wall_grid[walls[i].spec].insert(walls[i].pos, i);
    }
  auto nearest_wall = [&](const Particle& p) -> std::int64_t {
    std::size_t j;
    double d;
    for (double r = 2 * dr;; r *= 2) {
      if (wall_grid[p.spec].nearest(p.pos, r, j, d)) return static_cast<std::int64_t>(j);
      if (r > 1e6 * dr) throw Error("wall generation: a fictitious particle has no wall particle in its body");
    }
  };
  ParticleSet out;
  std::vector<const Particle*> kept_f;
  for (const auto& p : fict)
    if (p.alive) kept_f.push_back(&p);
  for (const auto& p : fills) kept_f.push_back(&p);
  out.resize(static_cast<std::size_t>(next) + kept_f.size());
  report.wall_border_distance.resize(static_cast<std::size_t>(next));
  report.wall_area.assign(static_cast<std::size_t>(next), 0.0);
  for (std::size_t i = 0; i < walls.size(); ++i) {
    if (wall_id[i] < 0) continue;
    const auto o = static_cast<std::size_t>(wall_id[i]);
    out.id[o] = o;
    out.kind[o] = Kind::Wall;
    out.flags[o] = walls[i].lattice ? flag::kBehindSurface : 0;
    out.body[o] = specs[walls[i].spec].body_index;
    out.parent[o] = -1;
    out.position[o] = walls[i].pos;
    out.normal[o] = walls[i].normal;
    out.volume[o] = walls[i].volume;
    report.wall_border_distance[o] = walls[i].border;
    report.wall_area[o] = walls[i].area;
    ++report.bodies[walls[i].spec].wall;
  }
  for (std::size_t q = 0; q < kept_f.size(); ++q) {
    const Particle& p = *kept_f[q];
    const auto o = static_cast<std::size_t>(next) + q;
    std::int64_t w = p.wall;
    bool fill = p.layer < 0;
    if (w < 0 || wall_id[w] < 0) {  // fill, or a face offset whose wall particle merged away
      w = nearest_wall(p);
      fill = true;
    }
    out.id[o] = o;
    out.kind[o] = Kind::Fictitious;
    out.flags[o] = fill ? flag::kFill : 0;
    out.body[o] = specs[p.spec].body_index;
    out.parent[o] = wall_id[w];
    out.position[o] = p.pos;
    out.normal[o] = walls[w].normal;
    out.volume[o] = p.volume;
    ++report.bodies[p.spec].fictitious;
    if (fill) ++report.bodies[p.spec].fill;
  }
  out.set_owned(out.size());

  std::vector<std::size_t> thin_count(specs.size(), 0);
  for (std::size_t i = 0; i < walls.size(); ++i) thin_count[walls[i].spec] += thin[i];
  for (std::size_t s = 0; s < specs.size(); ++s) {
    auto& br = report.bodies[s];
    report.merged_total += br.merged;
    if (thin_count[s] > 0) {
      std::ostringstream m;
      m << "body '" << specs[s].name << "' is thinner than its " << work[s].N << " layers x "
        << work[s].D << " m at " << thin_count[s]
        << " wall particles away from its edges: the layers were trimmed at its mid-surface";
      br.warnings.push_back(m.str());
    }
    if (log) {
      log->info("walls: body '", br.name, "': ", br.wall, " wall + ", br.fictitious, " fictitious (",
                br.fill, " fill), ", br.planar_patches, " planar patches, ", br.curved_regions,
                " curved regions, ", br.trimmed, " trimmed, ", br.merged, " merged");
      for (const auto& wmsg : br.warnings) log->warn(wmsg);
    }
  }
  return out;
}

}  // namespace sphworks::geometry
