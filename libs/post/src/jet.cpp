// The jet: lip, frame, centreline, landing zone, the command.
#include "sphworks/post/jet.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/geometry/convex_hull.hpp"
#include "sphworks/geometry/solid.hpp"
#include "sphworks/geometry/spillway.hpp"
#include "sphworks/io/atomic_file.hpp"
#include "sphworks/io/case_file.hpp"
#include "sphworks/io/surface_file.hpp"
#include "sphworks/post/discharge.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>

namespace sphworks::post {
namespace fs = std::filesystem;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A landing particle moves into the terrain at more than this angle (water that has landed and
// runs along the terrain moves at ~0°), and falls at more than this angle below the horizontal:
// water that has landed and runs down a valley meets the outer bank of each bend head-on, into
// the terrain but level or climbing (it pulled the spillway's landing point 2-3 m downstream,
// docs/post.md "jet").
const double kArrivalSine = std::sin(10.0 * std::numbers::pi / 180.0);
// A landing particle also carries at least the lip's elevation as energy head z + |u|^2 / 2g:
// in free flight the jet keeps the lip's z + U^2 / 2g, while water thrown up where the jet lands
// and falling back further downstream has lost most of it (the spillway's design flood: jet
// particles at 493+ m against a lip at 488 m, the splash at 482-488 m, which pulled the landing
// point 5-10 m downstream, docs/post.md "jet").
}  // namespace

Lip lip_from_case(const io::CaseConfig& cfg, const std::string& name) {
  const auto names = cfg.instances("post.jet");
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw InputError(input_message(cfg.file().string(), "post.jet." + name,
                                   "no such lip (the case has: " +
                                       (known.empty() ? std::string("none") : known) + ")",
                                   "add [post.jet." + name +
                                       "] lip = \"x,y,z\" and direction = [dx, dy, dz]"));
  }
  const std::string k = "post.jet." + name + ".";
  Lip lip;
  lip.name = name;
  if (cfg.has(k + "spillway")) {
    if (cfg.has(k + "lip") || cfg.has(k + "direction"))
      throw InputError(input_message(cfg.where(k + "spillway"), k + "spillway",
                                     "the lip is given twice (spillway, and lip or direction)",
                                     "keep spillway, or lip with direction"));
    const std::string piece = cfg.string(k + "spillway");
    const auto pieces = cfg.instances("geometry");
    if (std::find(pieces.begin(), pieces.end(), piece) == pieces.end())
      throw InputError(input_message(cfg.where(k + "spillway"), k + "spillway",
                                     "no [geometry." + piece + "] in the case",
                                     "name the spillway's geometry piece"));
    const auto marks = geometry::spillway_landmarks(cfg, piece);
    lip.points = marks.lip;
    lip.direction = marks.launch;
  } else {
    if (!cfg.has(k + "lip") || !cfg.has(k + "direction"))
      throw InputError(input_message(cfg.file().string(), "post.jet." + name,
                                     "no lip: " + k + (cfg.has(k + "lip") ? "direction" : "lip") +
                                         " is missing",
                                     "give lip = \"x,y,z; ...\" and direction = [dx, dy, dz], "
                                     "or spillway = \"NAME\" of a spillway piece"));
    lip.points = parse_points(cfg.string(k + "lip"), cfg.where(k + "lip") + " " + k + "lip", 1);
    lip.direction = cfg.vec3(k + "direction");
  }
  lip.terrain = cfg.string(k + "terrain");
  lip.bin_dr = cfg.real(k + "bin");
  lip.band_dr = cfg.real(k + "band");
  return lip;
}

Vec3 launch_point(const std::vector<Vec3>& p) {
  if (p.empty()) throw Error("launch_point: no point");
  double total = 0;
  for (std::size_t i = 1; i < p.size(); ++i) total += (p[i] - p[i - 1]).norm();
  double left = 0.5 * total;
  for (std::size_t i = 1; i < p.size(); ++i) {
    const double l = (p[i] - p[i - 1]).norm();
    if (left <= l && l > 0) return p[i - 1] + (left / l) * (p[i] - p[i - 1]);
    left -= l;
  }
  return p.front();
}

JetFrame jet_frame(const Vec3& lip, const Vec3& direction, const Vec3& gravity, double bin,
                   double band) {
  if (!(gravity.norm() > 0))
    throw InputError("sph-post jet: gravity is zero; the jet needs a vertical (fluid.gravity)");
  JetFrame f;
  f.lip = lip;
  f.up = -gravity.normalized();
  const Vec3 a = direction - direction.dot(f.up) * f.up;
  if (!(a.norm() > 1e-6 * direction.norm()))
    throw InputError("sph-post jet: the launch direction has no horizontal part; give the "
                     "direction the jet leaves the lip in, downstream");
  f.axis = a.normalized();
  f.bin = bin;
  f.band = band;
  f.g = gravity.norm();
  return f;
}

Terrain::Terrain(TriangleMesh mesh) : mesh_(std::move(mesh)) {
  if (!mesh_.empty()) distance_ = std::make_unique<geometry::SurfaceDistance>(mesh_);
}
Terrain::~Terrain() = default;
Terrain::Terrain(Terrain&&) noexcept = default;

double Terrain::height(const Vec3& x, Vec3& normal) const {
  if (!distance_) {
    normal = Vec3::UnitZ();
    return std::numeric_limits<double>::infinity();
  }
  const auto c = distance_->closest(x);
  normal = mesh_.face_normal(c.triangle);
  const Vec3 d = x - c.point;
  return d.dot(normal) < 0 ? -d.norm() : d.norm();
}

JetResult analyse_jet(const ParticleSet& ps, const JetFrame& f, const Terrain& terrain,
                      int terrain_body, bool has_pressure) {
  JetResult r;
  const Vec3 lateral = f.up.cross(f.axis);
  const double lip_head = f.lip.dot(f.up);
  const auto spent = [&](std::size_t i) {
    return ps.position[i].dot(f.up) + ps.velocity[i].squaredNorm() / (2 * f.g) < lip_head;
  };
  const auto column = [&](const Vec3& x) {
    return std::pair{static_cast<long>(std::floor((x - f.lip).dot(f.axis) / f.bin)),
                     static_cast<long>(std::floor((x - f.lip).dot(lateral) / f.bin))};
  };
  std::map<std::pair<long, long>, double> depth;  // the spent water's, per column
  if (f.particle_volume > 0)
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.kind[i] == Kind::Fluid && (ps.position[i] - f.lip).dot(f.axis) > 0 && spent(i))
        depth[column(ps.position[i])] += f.particle_volume / (f.bin * f.bin);
  std::map<long, std::vector<std::size_t>> bins;
  std::vector<Vec3> impact;
  std::vector<Eigen::Vector2d> impact2;
  double peak_fluid = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind[i] != Kind::Fluid) continue;
    const Vec3& x = ps.position[i];
    const double s = (x - f.lip).dot(f.axis);
    if (!(s > 0)) continue;
    ++r.downstream;
    Vec3 n;
    double height = terrain.height(x, n);
    if (const auto d = depth.find(column(x)); d != depth.end()) height -= d->second;
    if (height > f.band) {
      // The jet moves away from the lip: splash thrown back from where it lands (in the
      // spillway's flood, at up to 14 m/s under the jet, as far as the lip) is not the jet.
      if (!spent(i) && ps.velocity[i].dot(f.axis) > 0)
        bins[static_cast<long>(std::floor(s / f.bin))].push_back(i);
      continue;
    }
    const Vec3& u = ps.velocity[i];
    const double un = u.dot(n), least = kArrivalSine * u.norm();
    if (!(un < -least) || !(u.dot(f.up) < -least) || spent(i)) continue;
    const Vec3 hit = x + u * (std::max(height, 0.0) / -un);
    impact.push_back(hit);
    impact2.emplace_back((hit - f.lip).dot(f.axis), (hit - f.lip).dot(lateral));
    if (has_pressure) peak_fluid = std::max(peak_fluid, ps.pressure[i]);
  }

  for (const auto& [k, members] : bins) {
    JetBin b;
    b.s = (static_cast<double>(k) + 0.5) * f.bin;
    b.count = members.size();
    for (std::size_t i : members) {
      b.centroid += ps.position[i];
      b.velocity += ps.velocity[i];
    }
    b.centroid /= static_cast<double>(b.count);
    b.velocity /= static_cast<double>(b.count);
    const Vec3 t = b.velocity.norm() > 1e-12 ? b.velocity.normalized() : f.axis;
    Vec3 nv = f.up - f.up.dot(t) * t;  // normal to the path in its vertical plane
    if (nv.norm() < 1e-6) nv = f.axis - f.axis.dot(t) * t;
    nv.normalize();
    const Vec3 lw = t.cross(nv);
    double sn = 0, sl = 0;
    for (std::size_t i : members) {
      const Vec3 d = ps.position[i] - b.centroid;
      sn += d.dot(nv) * d.dot(nv);
      sl += d.dot(lw) * d.dot(lw);
    }
    b.thickness = std::sqrt(12.0 * sn / static_cast<double>(b.count));
    b.width = std::sqrt(12.0 * sl / static_cast<double>(b.count));
    r.centreline.push_back(b);
  }

  Landing& L = r.landing;
  L.count = impact.size();
  L.peak_fluid_pressure = has_pressure && L.count > 0 ? peak_fluid : kNaN;
  L.peak_wall_pressure = kNaN;
  if (L.count == 0) {
    L.point = Vec3::Constant(kNaN);
    L.throw_distance = kNaN;
    return r;
  }
  for (const Vec3& p : impact) L.point += p;
  L.point /= static_cast<double>(L.count);
  const Vec3 d = L.point - f.lip;
  L.throw_distance = (d - d.dot(f.up) * f.up).norm();
  const auto hull = geometry::convex_hull_2d(impact2);
  for (std::size_t k : hull) L.footprint.push_back(impact[k]);
  for (std::size_t k = 0; k < hull.size(); ++k) {
    const auto& a = impact2[hull[k]];
    const auto& b = impact2[hull[(k + 1) % hull.size()]];
    L.area += 0.5 * (a.x() * b.y() - b.x() * a.y());
  }
  L.area = std::abs(L.area);
  if (has_pressure && hull.size() >= 3 && terrain_body >= 0) {
    double peak = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.kind[i] != Kind::Wall || ps.body[i] != terrain_body) continue;
      const Eigen::Vector2d q((ps.position[i] - f.lip).dot(f.axis),
                              (ps.position[i] - f.lip).dot(lateral));
      bool inside = true;  // left of every counter-clockwise edge
      for (std::size_t k = 0; k < hull.size() && inside; ++k) {
        const auto& a = impact2[hull[k]];
        const auto& b = impact2[hull[(k + 1) % hull.size()]];
        inside = (b - a).x() * (q - a).y() - (b - a).y() * (q - a).x() >= 0;
      }
      if (inside) peak = std::max(peak, ps.pressure[i]);
    }
    if (std::isfinite(peak)) L.peak_wall_pressure = peak;
  }
  return r;
}

Takeoff takeoff(const JetResult& r, const JetFrame& f) {
  Takeoff t{kNaN, kNaN, kNaN};
  if (r.centreline.empty() || !(r.centreline.front().s < f.bin)) return t;  // no bin at the lip
  const JetBin& b = r.centreline.front();
  t.speed = b.velocity.norm();
  t.angle = elevation(b.velocity, f.up) * 180 / std::numbers::pi;
  t.height = b.centroid.dot(f.up);
  return t;
}

double elevation(const Vec3& v, const Vec3& up) {
  const double vertical = v.dot(up);
  return std::atan2(vertical, (v - vertical * up).norm());
}

double ballistic_range(double U, double angle, double drop, double g) {
  const double vz = U * std::sin(angle), disc = vz * vz + 2 * g * drop;
  if (!(disc >= 0) || !(g > 0)) return kNaN;
  return U * std::cos(angle) * (vz + std::sqrt(disc)) / g;
}

namespace {

std::string num(double v, const char* format = "%.10g") {
  if (std::isnan(v)) return "nan";
  char b[40];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

void write_text(const fs::path& path, const std::string& text) {
  io::AtomicFile file(path);
  {
    std::ofstream o(file.temp_path());
    o << text;
    if (!o) throw Error(path.string() + ": cannot write");
  }
  file.commit();
}

}  // namespace

JetReport jet(const fs::path& run_dir, const JetOptions& opt, Log& log) {
  const fs::path surfaces_path = run_dir / "surfaces.h5";
  if (!fs::exists(surfaces_path))
    throw InputError(input_message(surfaces_path.string(), "", "not found",
                                   "give a run folder made by sph-mesh2particles (the jet needs "
                                   "the terrain)"));
  const auto surfaces = io::read_surface_file(surfaces_path);
  int body = -1;
  std::string names;
  for (std::size_t b = 0; b < surfaces.bodies.size(); ++b) {
    const auto& sb = surfaces.bodies[b];
    names += (names.empty() ? "" : ", ") + sb.name + " (" +
             std::string(io::fluid_side_name(sb.fluid_side)) + ")";
    const bool pick = opt.lip.terrain.empty() ? sb.fluid_side == io::FluidSide::Up
                                              : sb.name == opt.lip.terrain;
    if (!pick) continue;
    if (body >= 0)
      throw InputError(input_message(surfaces_path.string(), "", "has more than one terrain body",
                                     "name the one the jet lands on (--terrain or "
                                     "post.jet." + opt.lip.name + ".terrain)"));
    body = static_cast<int>(b);
  }
  if (body < 0)
    throw InputError(input_message(
        surfaces_path.string(), "",
        opt.lip.terrain.empty() ? "has no terrain body (fluid side up)"
                                : "has no body '" + opt.lip.terrain + "'",
        "name the body the jet lands on with --terrain or post.jet." + opt.lip.name +
            ".terrain; the bodies are: " + names));
  const auto snaps = select_snapshots(list_snapshots(run_dir), opt.selection);
  const fs::path out = opt.out_dir.empty() ? run_dir / "post" : opt.out_dir;
  const double dr = io::read_particle_metadata(snaps.front().path).dr;
  if (!(dr > 0))
    throw InputError(input_message(snaps.front().path.string(), "attribute 'dr'",
                                   "is not positive", "regenerate the run's files"));
  const Vec3 origin = surfaces.local_origin;
  JetFrame frame = jet_frame(launch_point(opt.lip.points) - origin, opt.lip.direction,
                             opt.gravity, opt.lip.bin_dr * dr, opt.lip.band_dr * dr);
  frame.particle_volume = dr * dr * dr;
  const Terrain terrain(surfaces.bodies[static_cast<std::size_t>(body)].mesh);
  log.info("jet '", opt.lip.name, "': lip at (", (frame.lip + origin).transpose(), "), axis (",
           frame.axis.transpose(), "), terrain '", surfaces.bodies[static_cast<std::size_t>(body)].name,
           "', bins ", frame.bin, " m, band ", frame.band, " m");
  SnapshotReader reader(run_dir, origin, {.velocity = true, .command = "jet"});

  std::string summary =
      "step,time [s],landing x [m],landing y [m],landing z [m],throw distance [m],footprint "
      "area [m^2],landing particles,peak wall pressure [Pa],peak fluid pressure [Pa],"
      "downstream particles,take-off speed [m/s],take-off angle [deg],take-off z [m],"
      "ballistic range [m]\n";
  // The lip's own launch angle (the spillway's lip angle), for the ballistic range.
  const double launch = elevation(opt.lip.direction, frame.up);
  std::string line =
      "step,time [s],s [m],x [m],y [m],z [m],thickness [m],width [m],u [m/s],v [m/s],w [m/s],"
      "particles\n";
  std::vector<std::pair<double, std::string>> series;
  JetReport rep;
  const std::string base = "jet_" + file_name_part(opt.lip.name);
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    const auto snap = reader.read(snaps[k].path);
    const auto& absent = snap.file.absent_fields;
    const bool has_pressure =
        std::find(absent.begin(), absent.end(), "pressure") == absent.end();
    const auto r = analyse_jet(snap.file.particles, frame, terrain, body, has_pressure);
    const Takeoff t = takeoff(r, frame);
    const double ballistic =
        ballistic_range(t.speed, launch, t.height - r.landing.point.dot(frame.up), frame.g);
    const auto& m = snap.file.meta;
    const std::string head = std::to_string(m.step) + "," + num(m.time, "%.15g") + ",";
    const Vec3 P = r.landing.point + origin;
    summary += head + num(P.x()) + "," + num(P.y()) + "," + num(P.z()) + "," +
               num(r.landing.throw_distance) + "," + num(r.landing.area) + "," +
               std::to_string(r.landing.count) + "," + num(r.landing.peak_wall_pressure) + "," +
               num(r.landing.peak_fluid_pressure) + "," + std::to_string(r.downstream) + "," +
               num(t.speed) + "," + num(t.angle) + "," + num(t.height + origin.dot(frame.up)) +
               "," + num(ballistic) + "\n";
    for (const auto& b : r.centreline) {
      const Vec3 c = b.centroid + origin;
      line += head + num(b.s) + "," + num(c.x()) + "," + num(c.y()) + "," + num(c.z()) + "," +
              num(b.thickness) + "," + num(b.width) + "," + num(b.velocity.x()) + "," +
              num(b.velocity.y()) + "," + num(b.velocity.z()) + "," + std::to_string(b.count) +
              "\n";
    }
    const std::string vtp = base + "_" + snapshot_tag(snaps[k].path) + ".vtp";
    write_jet_vtp(out / vtp, r, origin, m.time);
    rep.files.push_back(out / vtp);
    series.emplace_back(m.time, vtp);
    log.info("t = ", m.time, " s: ", r.centreline.size(), " centreline bins, ", r.landing.count,
             " landing particles, throw ", r.landing.throw_distance, " m, take-off ", t.speed,
             " m/s at ", t.angle, " deg (", k + 1, "/", snaps.size(), ")");
    rep.last = r;
  }
  write_text(out / (base + ".csv"), summary);
  write_text(out / (base + "_centreline.csv"), line);
  write_pvd(out / (base + ".pvd"), series);
  for (const char* f : {".csv", "_centreline.csv", ".pvd"}) rep.files.push_back(out / (base + f));
  rep.snapshots = snaps.size();
  return rep;
}

}  // namespace sphworks::post
