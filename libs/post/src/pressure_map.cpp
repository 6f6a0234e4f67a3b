// Pressure maps: mesh refinement, the Shepard map of wall pressure, extremes, the command.
#include "sphworks/post/pressure_map.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/io/surface_file.hpp"
#include "sphworks/spatial/cell_grid.hpp"
#include "sphworks/spatial/pair_loop.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_map>

namespace sphworks::post {
namespace fs = std::filesystem;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

// ---- refinement --------------------------------------------------------------------------------

TriangleMesh refine_mesh(const TriangleMesh& in, double max_edge) {
  if (!(max_edge > 0) || !std::isfinite(max_edge))
    throw Error("refine_mesh: max_edge " + std::to_string(max_edge) + " must be positive");
  TriangleMesh m = in;
  const double L2 = max_edge * max_edge;
  // Each pass at least halves every edge longer than max_edge; the new edges inside a triangle
  // are no longer than its longest old edge. 200 passes would halve a length 2^200 times.
  for (int pass = 0; pass < 200; ++pass) {
    std::unordered_map<std::uint64_t, std::uint32_t> mid;  // edge (lo << 32 | hi) -> midpoint
    auto key = [](std::uint32_t a, std::uint32_t b) {
      return a < b ? (std::uint64_t{a} << 32) | b : (std::uint64_t{b} << 32) | a;
    };
    for (const auto& t : m.triangles)
      for (int e = 0; e < 3; ++e) {
        const std::uint32_t a = t[e], b = t[(e + 1) % 3];
        if ((m.vertices[a] - m.vertices[b]).squaredNorm() <= L2) continue;
        if (mid.emplace(key(a, b), 0).second) {
          if (m.vertices.size() >= std::numeric_limits<std::uint32_t>::max())
            throw Error("refine_mesh: more than 2^32 vertices");
          mid[key(a, b)] = static_cast<std::uint32_t>(m.vertices.size());
          m.vertices.push_back(0.5 * (m.vertices[a] + m.vertices[b]));
        }
      }
    if (mid.empty()) return m;
    std::vector<std::array<std::uint32_t, 3>> out;
    out.reserve(m.triangles.size() * 3);
    for (const auto& t : m.triangles) {
      std::array<long, 3> ms{};  // midpoint of edge (t[e], t[e+1]), or -1
      int k = 0;
      for (int e = 0; e < 3; ++e) {
        const auto it = mid.find(key(t[e], t[(e + 1) % 3]));
        ms[e] = it == mid.end() ? -1 : static_cast<long>(it->second);
        k += ms[e] >= 0;
      }
      if (k == 0) {
        out.push_back(t);
        continue;
      }
      if (k == 3) {
        const auto m0 = static_cast<std::uint32_t>(ms[0]), m1 = static_cast<std::uint32_t>(ms[1]),
                   m2 = static_cast<std::uint32_t>(ms[2]);
        out.push_back({t[0], m0, m2});
        out.push_back({m0, t[1], m1});
        out.push_back({m2, m1, t[2]});
        out.push_back({m0, m1, m2});
        continue;
      }
      // Rotate (a, b, c) so that edge (a, b) is split and, with two splits, (c, a) is not.
      int r = 0;
      if (k == 1)
        while (ms[r] < 0) ++r;
      else
        while (!(ms[r] >= 0 && ms[(r + 1) % 3] >= 0)) ++r;
      const std::uint32_t a = t[r], b = t[(r + 1) % 3], c = t[(r + 2) % 3];
      const auto m0 = static_cast<std::uint32_t>(ms[r]);
      if (k == 1) {
        out.push_back({a, m0, c});
        out.push_back({m0, b, c});
      } else {
        const auto m1 = static_cast<std::uint32_t>(ms[(r + 1) % 3]);
        out.push_back({m0, b, m1});
        // The quad (a, m0, m1, c), cut along its shorter diagonal.
        if ((m.vertices[a] - m.vertices[m1]).squaredNorm() <=
            (m.vertices[m0] - m.vertices[c]).squaredNorm()) {
          out.push_back({a, m0, m1});
          out.push_back({a, m1, c});
        } else {
          out.push_back({a, m0, c});
          out.push_back({m0, m1, c});
        }
      }
    }
    m.triangles = std::move(out);
  }
  throw Error("refine_mesh: no convergence after 200 passes (a non-finite vertex?)");
}

// ---- the Shepard map ---------------------------------------------------------------------------

std::vector<Vec3> vertex_normals(const TriangleMesh& m) {
  std::vector<Vec3> n(m.num_vertices(), Vec3::Zero());
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    const Vec3 fn = m.face_normal(t);
    const auto& tri = m.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = m.vertices[tri[(k + 1) % 3]] - m.vertices[tri[k]];
      const Vec3 b = m.vertices[tri[(k + 2) % 3]] - m.vertices[tri[k]];
      const double na = a.norm(), nb = b.norm();
      if (na > 0 && nb > 0) n[tri[k]] += std::acos(std::clamp(a.dot(b) / (na * nb), -1.0, 1.0)) * fn;
    }
  }
  for (Vec3& v : n)
    if (v.norm() > 0) v.normalize();
  return n;
}

MapValues shepard_map(const std::vector<Vec3>& points, const WallSamples& walls,
                      sph::KernelName kernel, double h, const std::vector<Vec3>* point_normals) {
  if (!(h > 0) || !std::isfinite(h)) throw Error("shepard_map: h must be positive");
  const bool facing = point_normals && walls.normal.size() == walls.position.size();
  if (point_normals && point_normals->size() != points.size())
    throw Error("shepard_map: one normal per point");
  MapValues out;
  out.p.assign(points.size(), kNaN);
  out.samples.assign(points.size(), 0);
  if (walls.position.empty() || points.empty()) return out;

  return sph::with_kernel(kernel, h, [&](const auto& K) {
    const double radius = K.support();
    // A cell grid over the wall particles, one support per cell; the box is padded so that a
    // planar wall (zero thickness) still makes a valid box.
    spatial::Box box;
    box.lo = box.hi = walls.position.front();
    for (const Vec3& x : walls.position) {
      box.lo = box.lo.cwiseMin(x);
      box.hi = box.hi.cwiseMax(x);
    }
    box.lo.array() -= radius;
    box.hi.array() += radius;
    spatial::CellGrid grid(box, radius);
    std::vector<std::uint64_t> ids(walls.position.size());
    for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = i;
    grid.build(walls.position, ids);
    const auto order = grid.order();
    std::vector<Vec3> pos(order.size());
    std::vector<double> vp(order.size()), v(order.size());
    std::vector<Vec3> nw(facing ? order.size() : 0);
    for (std::size_t i = 0; i < order.size(); ++i) {
      pos[i] = walls.position[order[i]];
      if (facing) nw[i] = walls.normal[order[i]];
      v[i] = walls.volume[order[i]];
      vp[i] = v[i] * walls.pressure[order[i]];
    }
    const long long n = static_cast<long long>(points.size());
#pragma omp parallel for schedule(static)
    for (long long i = 0; i < n; ++i) {
      double num = 0, den = 0;
      int count = 0;
      const Vec3 nv = facing ? (*point_normals)[i] : Vec3::Zero();
      spatial::for_each_near(grid, pos, points[i], radius, [&](std::size_t b, const Vec3&, double r2) {
        const double w = K.W(std::sqrt(r2));
        if (w <= 0) return;
        if (facing && nw[b].dot(nv) <= -0.5) return;  // the other side of a thin body
        num += vp[b] * w;
        den += v[b] * w;
        ++count;
      });
      out.samples[i] = count;
      if (den > 0) out.p[i] = num / den;
    }
    return out;
  });
}

void PressureExtremes::add(const std::vector<double>& p, double time) {
  if (p_max.empty()) {
    p_max.assign(p.size(), kNaN);
    p_min = t_max = t_min = p_max;
  }
  if (p.size() != p_max.size()) throw Error("PressureExtremes: maps of different sizes");
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::isnan(p[i])) continue;
    // First value, or a strictly higher (lower) one: ties keep the earliest time.
    if (std::isnan(p_max[i]) || p[i] > p_max[i]) {
      p_max[i] = p[i];
      t_max[i] = time;
    }
    if (std::isnan(p_min[i]) || p[i] < p_min[i]) {
      p_min[i] = p[i];
      t_min[i] = time;
    }
  }
}

// ---- the command -------------------------------------------------------------------------------

PressureMapReport pressure_maps(const fs::path& run_dir, const PressureMapOptions& opt, Log& log) {
  const fs::path surfaces_path = run_dir / "surfaces.h5";
  if (!fs::exists(surfaces_path))
    throw InputError(input_message(surfaces_path.string(), "", "not found",
                                   "give a run folder made by sph-mesh2particles (it writes "
                                   "surfaces.h5)"));
  const auto surfaces = io::read_surface_file(surfaces_path);
  const auto snaps = select_snapshots(list_snapshots(run_dir), opt.selection);
  const fs::path out = opt.out_dir.empty() ? run_dir / "post" : opt.out_dir;

  SnapshotReader reader(run_dir, surfaces.local_origin,
                        {.pressure = true, .wall_body = true, .command = "pressure-map"});
  const std::size_t nb = surfaces.bodies.size();
  PressureMapReport rep;
  std::vector<TriangleMesh> meshes(nb);
  std::vector<std::vector<Vec3>> normals(nb);
  std::vector<PressureExtremes> extremes(nb);
  std::vector<std::vector<std::pair<double, std::string>>> series(nb);
  std::vector<bool> active(nb, false);
  double dr = 0;

  for (std::size_t s = 0; s < snaps.size(); ++s) {
    const auto snap = reader.read(snaps[s].path);
    const auto& ps = snap.file.particles;
    const double time = snap.file.meta.time;
    if (s == 0) {
      dr = snap.file.meta.dr > 0 ? snap.file.meta.dr : surfaces.dr;
      if (!(dr > 0))
        throw InputError(input_message(snaps[s].path.string(), "attribute 'dr'",
                                       "is not positive", "regenerate the run's files"));
      std::size_t walls = 0;
      for (std::size_t i = 0; i < ps.size(); ++i) walls += ps.kind[i] == Kind::Wall;
      if (walls == 0)
        throw InputError(input_message(snaps[s].path.string(), "",
                                       "holds no wall particle to map",
                                       "run sph-wall before sph-solve (walls.h5)"));
      if (!snap.has_volume)
        log.warn("no wall volumes (snapshot or walls.h5): plain kernel-weighted means");
      if (!snap.has_normal)
        log.warn("no wall normals (snapshot or walls.h5): a vertex may read wall particles of "
                 "the far side of a body thinner than the kernel support");
    }
    // This snapshot's wall particles, by body.
    std::vector<WallSamples> by_body(nb);
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.kind[i] != Kind::Wall) continue;
      const int b = ps.body[i];
      if (b < 0 || static_cast<std::size_t>(b) >= nb) continue;
      auto& w = by_body[static_cast<std::size_t>(b)];
      w.position.push_back(ps.position[i]);
      w.pressure.push_back(ps.pressure[i]);
      w.volume.push_back(snap.has_volume ? ps.volume[i] : 1.0);
      if (snap.has_normal) w.normal.push_back(ps.normal[i]);
    }
    for (std::size_t b = 0; b < nb; ++b) {
      const auto& body = surfaces.bodies[b];
      if (s == 0) {
        active[b] = !by_body[b].position.empty();
        if (!active[b]) {
          log.warn("body '", body.name, "' has no wall particle: no map");
          continue;
        }
        meshes[b] = refine_mesh(body.mesh, dr);
        normals[b] = vertex_normals(meshes[b]);
        PressureMapBodyReport br;
        br.name = body.name;
        br.input_triangles = body.mesh.num_triangles();
        br.vertices = meshes[b].num_vertices();
        br.triangles = meshes[b].num_triangles();
        br.wall_particles = by_body[b].position.size();
        rep.bodies.push_back(br);
        const fs::path mesh_file = out / ("pressure_" + file_name_part(body.name) + "_mesh.vtp");
        write_surface_map_vtp(mesh_file, meshes[b], {}, body.name, surfaces.local_origin, dr, kNaN);
        rep.files.push_back(mesh_file);
        log.info("body '", body.name, "': ", br.input_triangles, " triangles refined to ",
                 br.triangles, " (edges <= dr = ", dr, " m), ", br.vertices, " vertices, ",
                 br.wall_particles, " wall particles");
      }
      if (!active[b]) continue;
      const auto map = shepard_map(meshes[b].vertices, by_body[b], opt.interpolation.kernel,
                                   opt.interpolation.alpha * dr, &normals[b]);
      std::vector<double> samples(map.samples.begin(), map.samples.end());
      const std::string name =
          "pressure_" + file_name_part(body.name) + "_" + snapshot_tag(snaps[s].path) + ".vtp";
      write_surface_map_vtp(out / name, meshes[b],
                            {{"p", &map.p}, {"samples", &samples}}, body.name,
                            surfaces.local_origin, dr, time);
      rep.files.push_back(out / name);
      series[b].emplace_back(time, name);
      extremes[b].add(map.p, time);
      if (s + 1 == snaps.size()) {
        std::size_t dry = 0;
        for (double v : map.p) dry += std::isnan(v);
        for (auto& br : rep.bodies)
          if (br.name == body.name) br.dry_vertices = dry;
      }
    }
    log.info("t = ", time, " s: ", snaps[s].path.filename().string(), " mapped (", s + 1, "/",
             snaps.size(), ")");
  }

  for (std::size_t b = 0, r = 0; b < nb; ++b) {
    if (!active[b]) continue;
    const auto& body = surfaces.bodies[b];
    const auto& e = extremes[b];
    const fs::path pvd = out / ("pressure_" + file_name_part(body.name) + ".pvd");
    write_pvd(pvd, series[b]);
    rep.files.push_back(pvd);
    const fs::path summary = out / ("pressure_" + file_name_part(body.name) + "_summary.vtp");
    write_surface_map_vtp(summary, meshes[b],
                          {{"p_max", &e.p_max}, {"p_min", &e.p_min}, {"t_p_max", &e.t_max},
                           {"t_p_min", &e.t_min}},
                          body.name, surfaces.local_origin, dr, kNaN);
    rep.files.push_back(summary);
    auto& br = rep.bodies[r++];
    br.summary = summary;
    br.p_max = -std::numeric_limits<double>::infinity();
    br.p_min = std::numeric_limits<double>::infinity();
    br.t_max = br.t_min = kNaN;
    for (std::size_t i = 0; i < e.p_max.size(); ++i) {
      if (!std::isnan(e.p_max[i]) && e.p_max[i] > br.p_max) {
        br.p_max = e.p_max[i];
        br.t_max = e.t_max[i];
      }
      if (!std::isnan(e.p_min[i]) && e.p_min[i] < br.p_min) {
        br.p_min = e.p_min[i];
        br.t_min = e.t_min[i];
      }
    }
    log.info("body '", body.name, "': p_max ", br.p_max, " Pa at t = ", br.t_max, " s, p_min ",
             br.p_min, " Pa at t = ", br.t_min, " s; ", br.dry_vertices,
             " vertices without wall particle in the last snapshot -> ", summary.string());
  }
  rep.snapshots = snaps.size();
  return rep;
}

}  // namespace sphworks::post
