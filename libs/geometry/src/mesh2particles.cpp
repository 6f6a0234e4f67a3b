#include "sphworks/geometry/mesh2particles.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/core/version.hpp"
#include "sphworks/geometry/dem_import.hpp"
#include "sphworks/geometry/fill.hpp"
#include "sphworks/geometry/lattice.hpp"
#include "sphworks/geometry/mesh_import.hpp"
#include "sphworks/geometry/mesh_repair.hpp"
#include "sphworks/geometry/primitives.hpp"
#include "sphworks/geometry/solid.hpp"
#include "sphworks/geometry/spillway.hpp"
#include "sphworks/geometry/transform.hpp"
#include "sphworks/io/vtk_writer.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>

namespace sphworks::geometry {

namespace {

/// One geometry entry of the case, turned into a mesh with its role.
struct Body {
  std::string name, type, role;
  TriangleMesh mesh;                   // outward winding for closed meshes
  std::vector<std::string> open_faces;
  std::optional<double> fill_level;
  bool closed = false;
  std::unique_ptr<Solid> solid;        // for fluid volumes and closed obstacles
  GeometrySummary summary;
};

std::string key(const std::string& name, const char* k) { return "geometry." + name + "." + k; }

Transform transform_of(const io::CaseConfig& c, const std::string& name) {
  Transform t;
  t.scale = c.real(key(name, "scale"));
  t.rotate_deg = c.vec3(key(name, "rotate"));
  t.translate = c.vec3(key(name, "translate"));
  return t;
}

void check_finite_size(const io::CaseConfig& c, const std::string& k, const Vec3& lo, const Vec3& hi) {
  for (int a = 0; a < 3; ++a)
    if (!(hi[a] > lo[a]))
      throw InputError(input_message(c.where(k), k, "the box's max must exceed its min on every axis",
                                     "swap or correct the corners"));
}

/// Reads or builds the mesh of one geometry entry; DEMs also set the georeference.
Body load_body(const io::CaseConfig& c, const std::string& name, double dr,
               std::optional<DemSurface>& dem_out, const std::filesystem::path& export_dir) {
  Body b;
  b.name = name;
  b.type = c.string(key(name, "type"));
  b.role = c.string(key(name, "role"));
  if (c.has(key(name, "fill_level"))) b.fill_level = c.real(key(name, "fill_level"));
  if (c.has(key(name, "open_faces"))) b.open_faces = c.strings(key(name, "open_faces"));

  if (b.type == "box") {
    const Vec3 lo = c.vec3(key(name, "min")), hi = c.vec3(key(name, "max"));
    check_finite_size(c, key(name, "max"), lo, hi);
    b.mesh = box_mesh(lo, hi, b.open_faces);
  } else if (b.type == "cylinder") {
    b.mesh = cylinder_mesh(c.vec3(key(name, "center")), c.vec3(key(name, "axis")),
                           c.real(key(name, "radius")), c.real(key(name, "height")),
                           static_cast<int>(c.integer(key(name, "segments"))));
  } else if (b.type == "mesh") {
    ImportOptions opt;
    opt.cad_mesh_size = c.real(key(name, "cad_mesh_size")) * dr;
    b.mesh = read_mesh(c.path(key(name, "file")), opt);
  } else if (b.type == "spillway") {
    if (b.role != "solid")
      throw InputError(input_message(c.where(key(name, "role")), key(name, "role"),
                                     "a spillway is a closed solid with the water outside",
                                     "set role = \"solid\""));
    // gmsh meshes in the own frame, before the scale: the size is given there.
    const double size = c.real(key(name, "cad_mesh_size")) * dr / c.real(key(name, "scale"));
    b.mesh = spillway_mesh(spillway_shape_from_case(c, name), size,
                           "geometry." + name, export_dir.empty() ? export_dir : export_dir / name);
  } else if (b.type == "dem") {
    if (b.role != "terrain")
      throw InputError(input_message(c.where(key(name, "role")), key(name, "role"),
                                     "a DEM is an open surface and can only have role \"terrain\"",
                                     "set role = \"terrain\""));
    DemOptions opt;
    const std::string nodata = c.string(key(name, "nodata"));
    opt.nodata = nodata == "fill"          ? DemOptions::NoData::Fill
                 : nodata == "interpolate" ? DemOptions::NoData::Interpolate
                                           : DemOptions::NoData::Error;
    if (opt.nodata == DemOptions::NoData::Fill) {
      if (!c.has(key(name, "nodata_fill")))
        throw InputError(input_message(c.where(key(name, "nodata")), key(name, "nodata"),
                                       "nodata = \"fill\" needs the elevation to fill with",
                                       "set " + key(name, "nodata_fill") + " = <elevation m>"));
      opt.fill_value = c.real(key(name, "nodata_fill"));
    }
    opt.place = "geometry." + name;
    if (c.has(key(name, "project_to"))) opt.project_to = c.string(key(name, "project_to"));
    DemSurface dem = read_dem(c.path(key(name, "file")), opt);
    b.mesh = dem.mesh;
    dem_out = std::move(dem);
  }
  // DEM vertices are already local; a transform on them acts in local coordinates.
  apply(transform_of(c, name), b.mesh);
  b.summary = {name, b.type, b.role, b.mesh.num_triangles(), 0.0, ""};
  return b;
}

std::string file_of(const io::CaseConfig& c, const std::string& name) {
  return c.has(key(name, "file")) ? c.path(key(name, "file")).string() : c.where(key(name, "type"));
}

/// Closed bodies are repaired, oriented outwards and given an exact inside test.
void make_solid(const io::CaseConfig& c, Body& b) {
  RepairOptions opt;
  opt.weld_tolerance = c.real(key(b.name, "weld"));
  opt.place = "geometry." + b.name;
  const RepairReport rep = prepare_closed_mesh(b.mesh, opt, file_of(c, b.name));
  b.summary.repairs = rep.summary();
  b.summary.triangles = b.mesh.num_triangles();
  b.summary.volume = mesh_volume(b.mesh);
  b.closed = true;
  b.solid = std::make_unique<Solid>(b.mesh);
}

/// A periodic axis must hold a whole number of lattice spacings (design §5).
void check_periodic(const io::CaseConfig& c, double dr) {
  const auto axes = c.strings("domain.periodic");
  if (axes.empty()) return;
  if (!c.has("domain.min") || !c.has("domain.max"))
    throw InputError(input_message(c.where("domain.periodic"), "domain.periodic",
                                   "periodic axes need the domain box",
                                   "set domain.min and domain.max"));
  const Vec3 lo = c.vec3("domain.min"), hi = c.vec3("domain.max");
  for (const auto& ax : axes) {
    const int a = ax == "x" ? 0 : ax == "y" ? 1 : 2;
    const double period = hi[a] - lo[a];
    const double cells = period / dr;
    const double whole = std::round(cells);
    if (whole < 1 || std::abs(cells - whole) > 1e-6 * std::max(1.0, cells)) {
      char buf[256];
      const double fl = std::max(1.0, std::floor(cells));
      std::snprintf(buf, sizeof buf,
                    "the period along %s is %.6g m = %.4f dr, not a whole number of dr",
                    ax.c_str(), period, cells);
      char fix[256];
      std::snprintf(fix, sizeof fix, "use %.0f dr = %.6g m (domain.max[%d] = %.9g) or dr = %.9g m",
                    fl, fl * dr, a, lo[a] + fl * dr, period / fl);
      throw InputError(input_message(c.where("domain.periodic"), "domain.periodic", buf, fix));
    }
  }
}

}  // namespace

Mesh2ParticlesResult mesh_to_particles(const io::CaseConfig& c, Log& log,
                                       const std::filesystem::path& export_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  const double dr = c.real("lattice.dr");
  check_periodic(c, dr);

  Mesh2ParticlesResult r;
  std::vector<Body> bodies;
  std::optional<DemSurface> dem;
  for (const auto& name : c.instances("geometry")) {
    std::optional<DemSurface> this_dem;
    bodies.push_back(load_body(c, name, dr, this_dem, export_dir));
    if (this_dem) {
      if (dem && dem->local_origin != this_dem->local_origin)
        throw InputError(input_message(c.where(key(name, "file")), key(name, "file"),
                                       "a second DEM with another local origin",
                                       "merge the DEMs into one raster"));
      dem = std::move(this_dem);
    }
    log.info("geometry ", name, ": ", bodies.back().type, ", role ", bodies.back().role, ", ",
             bodies.back().mesh.num_triangles(), " triangles");
  }
  if (bodies.empty())
    throw InputError(input_message(c.file().string(), "", "the case defines no geometry",
                                   "add a [geometry.NAME] table with a fluid volume"));

  // Georeferenced cases: everything in the files is relative to the DEM's local origin, so
  // that float fields keep their precision at UTM northings (design §5b).
  // At another Froude scale (case.scale) every absolute point of the case is scaled about the
  // origin, and so is the DEM's corner (its local vertices scale with geometry.NAME.scale).
  const Vec3 local_origin = dem ? Vec3(dem->local_origin * c.real("case.scale")) : Vec3::Zero();
  if (dem) {
    for (auto& b : bodies)
      if (b.type != "dem")
        for (auto& v : b.mesh.vertices) v -= local_origin;
  }

  FillRequest req;
  req.lattice.origin = c.vec3("lattice.origin") - local_origin;
  req.lattice.dr = dr;
  req.clearance = c.real("lattice.clearance") * dr;
  TriangleMesh clearance_mesh;
  bool have_box = false;
  for (auto& b : bodies) {
    if (b.role == "fluid" || b.role == "solid" || (b.role == "container" && b.open_faces.empty()))
      make_solid(c, b);
    if (b.role == "fluid") {
      if (b.fill_level) {
        if (req.fill_level && *req.fill_level != *b.fill_level)
          throw InputError(input_message(c.where(key(b.name, "fill_level")), key(b.name, "fill_level"),
                                         "fluid volumes with different fill levels",
                                         "use one fill_level for all fluid volumes"));
        req.fill_level = *b.fill_level - local_origin.z();
      }
      req.fluid_volumes.push_back(b.solid.get());
      r.fluid_mesh_volume += b.summary.volume;
      Vec3 lo, hi;
      b.mesh.bounds(lo, hi);
      if (!have_box) {
        req.box_min = lo;
        req.box_max = hi;
        have_box = true;
      } else {
        req.box_min = req.box_min.cwiseMin(lo);
        req.box_max = req.box_max.cwiseMax(hi);
      }
    } else {
      if (b.role == "solid") req.excluded_solids.push_back(b.solid.get());
      clearance_mesh.append(b.mesh);
    }
  }
  if (req.fluid_volumes.empty())
    log.warn("the case has no fluid volume (no geometry with role \"fluid\"): the fluid set is empty");

  std::unique_ptr<SurfaceDistance> distance;
  if (!clearance_mesh.empty()) {
    distance = std::make_unique<SurfaceDistance>(clearance_mesh);
    req.clearance_surfaces = distance.get();
  }

  FillResult fill;
  if (have_box) fill = fill_lattice(req, &log);
  r.removed_by_clearance = fill.removed_by_clearance;
  r.removed_by_solids = fill.removed_by_solids;

  // The fluid set: mass rho0 dr^3, density rho0, velocity as given (hydrostatic density is the
  // solver's job, from the depth below the free surface it sees).
  const double rho0 = c.real("fluid.rho0");
  const Vec3 u0 = c.vec3("fluid.initial_velocity");
  auto& p = r.fluid.particles;
  p.resize(fill.positions.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.id[i] = i;
    p.kind[i] = Kind::Fluid;
    p.position[i] = fill.positions[i];
    p.velocity[i] = u0;
    p.density[i] = rho0;
    p.mass[i] = rho0 * dr * dr * dr;
    p.volume[i] = dr * dr * dr;
  }
  const std::string creator = "sph-mesh2particles " + std::string(version()) + " (" +
                              std::string(revision()) + ")";
  auto& m = r.fluid.meta;
  m.dr = dr;
  m.case_name = c.string("case.name");
  m.creator = creator;
  m.local_origin = local_origin;
  m.crs = dem ? dem->crs : "";
  m.next_id = p.size();

  // Solid surfaces for sph-wall, wound with normals into the fluid.
  auto& s = r.surfaces;
  s.dr = dr;
  s.case_name = m.case_name;
  s.creator = creator;
  s.local_origin = local_origin;
  s.crs = m.crs;
  for (auto& b : bodies) {
    if (b.role == "fluid") {
      r.geometry.push_back(b.summary);
      continue;
    }
    io::SurfaceBody sb;
    sb.name = b.name;
    sb.mesh = b.mesh;
    sb.closed = b.closed;
    sb.open_faces = b.open_faces;
    if (b.role == "solid") {
      sb.fluid_side = io::FluidSide::Outside;
    } else if (b.role == "container") {
      sb.fluid_side = io::FluidSide::Inside;
      flip_winding(sb.mesh);  // outward-wound tank -> normals into the water inside
    } else {
      sb.fluid_side = io::FluidSide::Up;
    }
    s.bodies.push_back(std::move(sb));
    r.geometry.push_back(b.summary);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

Mesh2ParticlesOutputs output_paths(const std::filesystem::path& dir) {
  return {dir / "fluid.h5", dir / "surfaces.h5", dir / "fluid.vtu", dir / "surfaces.vtp"};
}

void write_outputs(const Mesh2ParticlesResult& r, const Mesh2ParticlesOutputs& out, bool vtk,
                   int compression) {
  io::write_particle_file(out.fluid_h5, r.fluid.particles, r.fluid.meta, compression);
  io::write_surface_file(out.surfaces_h5, r.surfaces);
  if (vtk) {
    io::write_particles_vtu(out.fluid_vtu, r.fluid.particles, r.fluid.meta);
    io::write_surfaces_vtp(out.surfaces_vtp, r.surfaces);
  }
}

std::string summary_text(const Mesh2ParticlesResult& r) {
  std::ostringstream s;
  const double dr = r.fluid.meta.dr;
  const auto n = r.fluid.particles.size();
  s << "summary:\n";
  for (const auto& g : r.geometry) {
    s << "  " << g.name << " (" << g.type << ", " << g.role << "): " << g.triangles << " triangles";
    if (g.volume > 0) s << ", volume " << g.volume << " m^3";
    if (!g.repairs.empty()) s << "; repaired: " << g.repairs;
    s << "\n";
  }
  s << "  fluid particles: " << n << " (dr = " << dr << " m)\n";
  const double filled = static_cast<double>(n) * dr * dr * dr;
  s << "  filled volume: " << filled << " m^3";
  if (r.fluid_mesh_volume > 0)
    s << " = " << 100.0 * filled / r.fluid_mesh_volume << "% of the fluid meshes' "
      << r.fluid_mesh_volume << " m^3 (before fill level and clearance)";
  s << "\n";
  s << "  removed: " << r.removed_by_clearance << " within the clearance of a solid surface, "
    << r.removed_by_solids << " inside solids\n";
  s << "  solid surfaces: " << r.surfaces.bodies.size() << "\n";
  s << "  time: " << format_duration(r.seconds) << "\n";
  return s.str();
}

}  // namespace sphworks::geometry
