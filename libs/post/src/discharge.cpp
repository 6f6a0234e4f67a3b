// Discharge through sections: polygon parsing, the section's cells, the flux, the command.
#include "sphworks/post/discharge.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/io/atomic_file.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/solver/probes.hpp"
#include "sphworks/spatial/cell_grid.hpp"

#include <Eigen/Geometry>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace sphworks::post {
namespace fs = std::filesystem;

std::vector<Section> sections_from_case(const io::CaseConfig& cfg) {
  std::vector<Section> out;
  for (const auto& name : cfg.instances("post.section")) {
    const std::string key = "post.section." + name + ".polygon";
    out.push_back({name, parse_points(cfg.string(key), cfg.where(key) + " " + key)});
  }
  return out;
}

namespace {

using Vec2 = Eigen::Vector2d;

double signed_area(const std::vector<Vec2>& p, Vec2* centroid = nullptr) {
  double a = 0;
  Vec2 c = Vec2::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& u = p[i];
    const Vec2& v = p[(i + 1) % p.size()];
    const double cr = u.x() * v.y() - v.x() * u.y();
    a += cr;
    c += cr * (u + v);
  }
  if (centroid && a != 0) *centroid = c / (3.0 * a);
  return 0.5 * a;
}

// Sutherland-Hodgman: the part of `poly` with (x[axis] - value) * side >= 0. Clipping a
// non-convex polygon by a convex window this way can leave zero-width bridges, which carry no
// area: the area and centroid of the result are exact.
std::vector<Vec2> clip(const std::vector<Vec2>& poly, int axis, double value, double side) {
  std::vector<Vec2> out;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % n];
    const double da = (a[axis] - value) * side, db = (b[axis] - value) * side;
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

}  // namespace

SectionGrid section_grid(const std::vector<Vec3>& polygon, double spacing,
                         const std::string& where) {
  if (polygon.size() < 3)
    throw InputError(where + ": a section needs at least 3 vertices");
  if (!(spacing > 0)) throw Error("section_grid: spacing must be positive");
  // Newell's vector area: exact for any plane polygon, and the winding gives its direction.
  Vec3 va = Vec3::Zero(), centre = Vec3::Zero();
  double size = 0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    va += 0.5 * polygon[i].cross(polygon[(i + 1) % polygon.size()]);
    centre += polygon[i] / static_cast<double>(polygon.size());
    size = std::max(size, (polygon[i] - polygon.front()).norm());
  }
  const double A = va.norm();
  if (!(A > 1e-12 * size * size) || !(size > 0))
    throw InputError(where + ": the polygon has no area; give its vertices in order around it");
  SectionGrid g;
  g.normal = va / A;
  for (const Vec3& v : polygon)
    if (std::abs((v - centre).dot(g.normal)) > 1e-6 * size)
      throw InputError(where + ": the polygon is not plane (a vertex " +
                       std::to_string((v - centre).dot(g.normal)) +
                       " m off its plane); give the vertices of a plane section");
  // In-plane axes: e1 along the first edge, e2 = n x e1; 2-D coordinates relative to vertex 0.
  const Vec3 e1 = (polygon[1] - polygon[0] - (polygon[1] - polygon[0]).dot(g.normal) * g.normal)
                      .normalized();
  const Vec3 e2 = g.normal.cross(e1);
  const Vec3 o = polygon.front();
  std::vector<Vec2> p2;
  Vec2 lo = Vec2::Constant(1e300), hi = -lo;
  for (const Vec3& v : polygon) {
    p2.emplace_back((v - o).dot(e1), (v - o).dot(e2));
    lo = lo.cwiseMin(p2.back());
    hi = hi.cwiseMax(p2.back());
  }
  const int nx = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / spacing)));
  const int ny = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / spacing)));
  const double sx = (hi.x() - lo.x()) / nx, sy = (hi.y() - lo.y()) / ny;
  g.spacing = std::max(sx, sy);
  g.area = A;
  for (int j = 0; j < ny; ++j) {
    // The row strip first (cheaper), then each cell of it.
    auto row = clip(clip(p2, 1, lo.y() + j * sy, 1.0), 1, lo.y() + (j + 1) * sy, -1.0);
    if (row.size() < 3) continue;
    for (int i = 0; i < nx; ++i) {
      auto cell = clip(clip(row, 0, lo.x() + i * sx, 1.0), 0, lo.x() + (i + 1) * sx, -1.0);
      if (cell.size() < 3) continue;
      Vec2 c = Vec2::Zero();
      const double a = std::abs(signed_area(cell, &c));
      if (!(a > 1e-14 * sx * sy)) continue;
      g.points.push_back(o + c.x() * e1 + c.y() * e2);
      g.areas.push_back(a);
    }
  }
  return g;
}

Flux section_flux(const SectionGrid& sg, const ParticleSet& ps, sph::KernelName kernel, double h) {
  Flux f;
  if (sg.points.empty()) return f;
  const double support = sph::with_kernel(kernel, h, [](const auto& k) { return k.support(); });
  // Only the fluid within a support of the section matters.
  Vec3 lo = sg.points.front(), hi = lo;
  for (const Vec3& x : sg.points) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  lo.array() -= support;
  hi.array() += support;
  std::vector<std::size_t> near;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == Kind::Fluid && (ps.position[i].array() >= lo.array()).all() &&
        (ps.position[i].array() <= hi.array()).all())
      near.push_back(i);
  if (near.empty()) return f;
  ParticleSet fluid = ps;
  fluid.permute(near);
  spatial::Box box{lo, hi, {false, false, false}};
  spatial::CellGrid grid(box, support);
  grid.build(fluid.position, fluid.id);
  fluid.permute(grid.order());
  const long long n = static_cast<long long>(sg.points.size());
  std::vector<double> q(sg.points.size(), 0.0), wet(sg.points.size(), 0.0),
      qf(sg.points.size(), 0.0);
#pragma omp parallel for schedule(static)
  for (long long i = 0; i < n; ++i) {
    const auto s = solver::fluid_sample(fluid, grid, kernel, h, sg.points[i]);
    qf[i] = sg.areas[i] * s.weight * s.velocity.dot(sg.normal);
    if (s.weight < solver::kSurfaceFraction) continue;
    q[i] = sg.areas[i] * s.velocity.dot(sg.normal);
    wet[i] = sg.areas[i];
  }
  // Summed in a fixed order: the result does not depend on the thread count.
  for (std::size_t i = 0; i < q.size(); ++i) {
    f.q += q[i];
    f.wet_area += wet[i];
    f.q_fraction += qf[i];
  }
  return f;
}

double crossed_volume(const PlanePolygon& section,
                      const std::unordered_map<std::uint64_t, Vec3>& before,
                      const ParticleSet& now) {
  double v = 0;
  for (std::size_t i = 0; i < now.size(); ++i) {
    if (now.kind[i] != Kind::Fluid) continue;
    const auto it = before.find(now.id[i]);
    if (it == before.end()) continue;
    const double d0 = section.signed_distance(it->second), d1 = section.signed_distance(now.position[i]);
    if ((d0 < 0) == (d1 < 0)) continue;
    const Vec3 cut = it->second + (d0 / (d0 - d1)) * (now.position[i] - it->second);
    if (!section.contains(cut)) continue;
    const double volume = now.mass[i] / now.density[i];
    v += d1 >= 0 ? volume : -volume;
  }
  return v;
}

namespace {

std::string number(const char* format, double v) {
  if (std::isnan(v)) return "nan";
  char b[40];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

}  // namespace

DischargeReport discharge(const fs::path& run_dir, const DischargeOptions& opt, Log& log) {
  if (opt.sections.empty())
    throw InputError("sph-post discharge: no section; give --section NAME with a case that has "
                     "[post.section.NAME] polygon = \"x,y,z; ...\", or --polygon \"x,y,z; ...\"");
  if (!(opt.spacing_dr > 0 && opt.spacing_dr <= 0.5))
    throw InputError("sph-post discharge: --spacing must be in (0, 0.5] (cells of at most dr/2)");
  const auto snaps = select_snapshots(list_snapshots(run_dir), opt.selection);
  const fs::path out = opt.out_dir.empty() ? run_dir / "post" : opt.out_dir;
  const auto meta0 = io::read_particle_metadata(snaps.front().path);
  const double dr = meta0.dr;
  if (!(dr > 0))
    throw InputError(input_message(snaps.front().path.string(), "attribute 'dr'",
                                   "is not positive", "regenerate the run's files"));
  // The frame of the first snapshot; the sections' absolute coordinates are moved into it.
  const Vec3 frame = meta0.local_origin;
  SnapshotReader reader(run_dir, frame,
                        {.velocity = true, .density = true, .fluid_mass = true,
                         .command = "discharge"});
  std::vector<SectionGrid> grids;
  std::vector<PlanePolygon> planes;
  for (const auto& s : opt.sections) {
    std::vector<Vec3> local = s.polygon;
    for (auto& v : local) v -= frame;
    grids.push_back(section_grid(local, opt.spacing_dr * dr, "section '" + s.name + "'"));
    planes.push_back(PlanePolygon::from(local));
    log.info("section '", s.name, "': area ", grids.back().area, " m^2, normal (",
             grids.back().normal.transpose(), "), ", grids.back().points.size(), " cells of ",
             grids.back().spacing, " m");
  }
  std::vector<std::string> rows(opt.sections.size());
  DischargeReport rep;
  rep.last_q.assign(opt.sections.size(), 0.0);
  const double h = opt.interpolation.alpha * dr;
  // The previous snapshot's fluid positions, by id, for the particles' own flux.
  std::unordered_map<std::uint64_t, Vec3> before;
  double time_before = 0;
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    const auto snap = reader.read(snaps[k].path);
    const ParticleSet& ps = snap.file.particles;
    const double time = snap.file.meta.time;
    for (std::size_t s = 0; s < grids.size(); ++s) {
      const Flux f = section_flux(grids[s], ps, opt.interpolation.kernel, h);
      const double q_particles = k == 0 || !(time > time_before)
                                     ? std::nan("")
                                     : crossed_volume(planes[s], before, ps) / (time - time_before);
      rows[s] += std::to_string(snap.file.meta.step) + "," + number("%.15g", time) + "," +
                 number("%.10g", f.q) + "," + number("%.10g", f.wet_area) + "," +
                 number("%.10g", f.mean_velocity()) + "," + number("%.10g", f.q_fraction) + "," +
                 number("%.10g", q_particles) + "\n";
      rep.last_q[s] = f.q;
    }
    before.clear();
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.kind[i] == Kind::Fluid) before[ps.id[i]] = ps.position[i];
    time_before = time;
    log.info("t = ", snap.file.meta.time, " s: ", snaps[k].path.filename().string(), " (", k + 1,
             "/", snaps.size(), ")");
  }
  for (std::size_t s = 0; s < grids.size(); ++s) {
    const fs::path csv = out / ("discharge_" + file_name_part(opt.sections[s].name) + ".csv");
    io::AtomicFile file(csv);
    {
      std::ofstream o(file.temp_path());
      o << "step,time [s],Q [m^3/s],wet area [m^2],mean velocity [m/s],Q fluid fraction "
           "[m^3/s],Q particles [m^3/s]\n"
        << rows[s];
      if (!o) throw Error(csv.string() + ": cannot write");
    }
    file.commit();
    rep.files.push_back(csv);
    log.info("section '", opt.sections[s].name, "': Q = ", rep.last_q[s],
             " m^3/s in the last snapshot -> ", csv.string());
  }
  rep.snapshots = snaps.size();
  return rep;
}

}  // namespace sphworks::post
