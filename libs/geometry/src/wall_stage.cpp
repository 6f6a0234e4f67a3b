#include "sphworks/geometry/wall_stage.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/core/version.hpp"
#include "sphworks/geometry/dem_import.hpp"
#include "sphworks/geometry/mesh_import.hpp"
#include "sphworks/geometry/mesh_repair.hpp"
#include "sphworks/geometry/primitives.hpp"
#include "sphworks/geometry/transform.hpp"
#include "sphworks/io/file_info.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <unordered_map>

namespace sphworks::geometry {

WallStageInput wall_input_from_case(const io::CaseConfig& c, io::SurfaceSet surfaces,
                                    std::optional<io::ParticleFile> fluid,
                                    const std::string& fluid_file) {
  WallStageInput in;
  const double dr = c.real("lattice.dr");
  if (surfaces.dr > 0 && std::abs(surfaces.dr - dr) > 1e-12 * dr)
    throw InputError(input_message(c.where("lattice.dr"), "lattice.dr",
                                   "the surfaces were made with dr = " + std::to_string(surfaces.dr) +
                                       " m, the case asks for " + std::to_string(dr) + " m",
                                   "run sph-mesh2particles again with the same case and variant"));
  in.options.dr = dr;
  in.options.lattice_origin = c.vec3("lattice.origin") - surfaces.local_origin;
  for (const auto& ax : c.strings("domain.periodic"))
    in.options.periodic_axes.push_back(ax == "x" ? 0 : ax == "y" ? 1 : 2);
  if (c.has("domain.min")) in.options.domain_min = c.vec3("domain.min") - surfaces.local_origin;
  if (c.has("domain.max")) in.options.domain_max = c.vec3("domain.max") - surfaces.local_origin;
  in.clearance = c.real("lattice.clearance") * dr;
  in.options.fluid_clearance_dr = c.real("lattice.clearance");

  for (std::size_t b = 0; b < surfaces.bodies.size(); ++b) {
    const auto& body = surfaces.bodies[b];
    WallBodySpec s;
    s.name = body.name;
    s.body_index = static_cast<int>(b);
    s.side = body.fluid_side;
    const std::string k = "geometry." + body.name + ".";
    // A body the case no longer declares keeps the defaults (the surfaces file is the input).
    const bool declared = c.has(k + "type");
    s.layers = declared ? static_cast<int>(c.integer(k + "layers")) : 3;
    s.layer_spacing = declared && c.has(k + "layer_spacing") ? c.real(k + "layer_spacing") : dr;
    if (declared && c.string(k + "wall_layout") == "lattice") s.layout = WallLayout::Lattice;
    in.specs.push_back(s);
  }
  in.surfaces = std::move(surfaces);
  in.fluid = std::move(fluid);
  in.fluid_file = fluid_file;
  return in;
}

io::SurfaceSet surfaces_from_file(const std::filesystem::path& file, const std::string& side,
                                  double scale, double dr, double weld) {
  auto ext = file.extension().string();
  for (auto& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == ".h5") {
    if (io::detect_file_kind(file) != io::FileKind::Surfaces)
      throw InputError(input_message(file.string(), "", "a particle file, not a surface set",
                                     "give surfaces.h5 from sph-mesh2particles"));
    auto set = io::read_surface_file(file);
    if (set.dr <= 0) set.dr = dr;
    return set;
  }
  const bool dem = ext == ".asc" || ext == ".tif" || ext == ".tiff";
  const std::string s = side.empty() ? (dem ? "up" : "outside") : side;
  if (s != "inside" && s != "outside" && s != "up")
    throw InputError(input_message("--fluid-side", "", "unknown side '" + s + "'",
                                   "use inside, outside or up"));
  io::SurfaceSet set;
  set.dr = dr;
  set.creator = "sph-wall " + std::string(version());
  io::SurfaceBody body;
  body.name = file.stem().string();
  if (dem) {
    if (s != "up")
      throw InputError(input_message(file.string(), "", "a DEM is terrain: its fluid side is up",
                                     "use --fluid-side up (the default for DEMs)"));
    DemSurface d = read_dem(file);
    body.mesh = std::move(d.mesh);
    set.local_origin = d.local_origin;
    set.crs = d.crs;
  } else {
    ImportOptions opt;
    opt.scale = scale;
    opt.cad_mesh_size = 0.5 * dr;
    body.mesh = read_mesh(file, opt);
  }
  if (s == "up") {
    body.fluid_side = io::FluidSide::Up;
    body.closed = false;
    // Terrain: every triangle turned to face upwards (its normal's z component positive).
    for (std::size_t t = 0; t < body.mesh.num_triangles(); ++t)
      if (body.mesh.face_normal(t).z() < 0) std::swap(body.mesh.triangles[t][1], body.mesh.triangles[t][2]);
  } else {
    RepairOptions opt;
    opt.weld_tolerance = weld;
    opt.place = "--surface";
    prepare_closed_mesh(body.mesh, opt, file.string());  // outward normals
    body.closed = true;
    body.fluid_side = s == "inside" ? io::FluidSide::Inside : io::FluidSide::Outside;
    if (s == "inside") flip_winding(body.mesh);  // a vessel: normals into the water inside
  }
  set.bodies.push_back(std::move(body));
  return set;
}

namespace {

/// Counts fluid particles closer than `d` to any wall particle, with a hash grid of cell d.
std::size_t clearance_violations(const ParticleSet& walls, const ParticleSet& fluid, double d,
                                 std::uint64_t& first_id) {
  if (d <= 0 || walls.empty() || fluid.empty()) return 0;
  auto cell = [d](const Vec3& p) {
    return std::array<std::int64_t, 3>{static_cast<std::int64_t>(std::floor(p.x() / d)),
                                       static_cast<std::int64_t>(std::floor(p.y() / d)),
                                       static_cast<std::int64_t>(std::floor(p.z() / d))};
  };
  auto key = [](const std::array<std::int64_t, 3>& c) {
    return (static_cast<std::uint64_t>(c[0]) * 73856093u) ^
           (static_cast<std::uint64_t>(c[1]) * 19349663u) ^
           (static_cast<std::uint64_t>(c[2]) * 83492791u);
  };
  std::unordered_multimap<std::uint64_t, std::size_t> grid;
  grid.reserve(walls.size());
  for (std::size_t i = 0; i < walls.size(); ++i)
    if (walls.kind[i] == Kind::Wall) grid.emplace(key(cell(walls.position[i])), i);
  std::size_t n = 0;
  for (std::size_t f = 0; f < fluid.size(); ++f) {
    const auto c = cell(fluid.position[f]);
    bool hit = false;
    for (int dx = -1; dx <= 1 && !hit; ++dx)
      for (int dy = -1; dy <= 1 && !hit; ++dy)
        for (int dz = -1; dz <= 1 && !hit; ++dz) {
          const auto range = grid.equal_range(key({c[0] + dx, c[1] + dy, c[2] + dz}));
          for (auto it = range.first; it != range.second && !hit; ++it)
            hit = (walls.position[it->second] - fluid.position[f]).squaredNorm() < d * d;
        }
    if (hit && n++ == 0) first_id = fluid.id[f];
  }
  return n;
}

}  // namespace

WallStageResult make_walls(const WallStageInput& in, Log& log) {
  const auto t0 = std::chrono::steady_clock::now();
  WallStageResult r;
  auto& p = r.walls.particles;
  p = generate_walls(in.surfaces, in.specs, in.options, r.report, &log);
  if (in.fluid) {
    // The fluid's gap next to surfaces off its lattice goes into the wall volumes (docs/walls.md).
    const GapReport gap = compensate_fluid_gap(p, in.fluid->particles, in.specs, in.options, {},
                                                 r.report.wall_area);
    log.info("walls: fluid gap compensated on ", gap.compensated, " of ", gap.walls,
             " wall particles (", gap.on_lattice, " on the lattice, ", gap.no_fluid,
             " without fluid nearby, ", gap.clamped, " clamped, ", gap.edge_rows,
             " edge rows), first fluid node ", gap.gap_min_dr,
             "..", gap.gap_max_dr, " dr from the wall");
  }

  // Ids continue after the fluid's, so a run's particles have unique ids across its files.
  const std::uint64_t base = in.fluid ? in.fluid->meta.next_id : 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.id[i] += base;
    if (p.parent[i] >= 0) p.parent[i] += static_cast<std::int64_t>(base);
  }

  if (in.fluid) {
    std::uint64_t first = 0;
    const std::size_t bad = clearance_violations(p, in.fluid->particles, in.clearance, first);
    if (bad > 0) {
      char what[200];
      std::snprintf(what, sizeof what,
                    "%zu fluid particles lie closer than the clearance %.4g m to a wall particle "
                    "(the first: id %llu)",
                    bad, in.clearance, static_cast<unsigned long long>(first));
      throw InputError(input_message(in.fluid_file, "", what,
                                     "make the fluid with sph-mesh2particles from the same "
                                     "case and variant (sph-wall never edits the fluid)"));
    }
  }

  auto& m = r.walls.meta;
  m.dr = in.options.dr;
  m.case_name = in.surfaces.case_name;
  m.creator = "sph-wall " + std::string(version()) + " (" + std::string(revision()) + ")";
  m.local_origin = in.surfaces.local_origin;
  m.crs = in.surfaces.crs;
  m.next_id = base + p.size();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::string wall_summary_text(const WallStageResult& r, const io::SurfaceSet& surfaces) {
  std::ostringstream s;
  std::size_t wall = 0, fict = 0, fill = 0;
  s << "summary:\n";
  for (const auto& b : r.report.bodies) {
    s << "  " << b.name << ": " << b.wall << " wall + " << b.fictitious << " fictitious ("
      << b.fill << " of them edge/corner fill), " << b.merged << " merged, " << b.trimmed
      << " trimmed\n";
    wall += b.wall;
    fict += b.fictitious;
    fill += b.fill;
  }
  s << "  total: " << wall << " wall + " << fict << " fictitious = " << wall + fict
    << " particles on " << surfaces.bodies.size() << " bodies (dr = " << r.walls.meta.dr
    << " m)\n";
  s << "  time: " << format_duration(r.seconds);
  return s.str();
}

}  // namespace sphworks::geometry
