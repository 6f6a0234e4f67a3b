// sph-post surface over a run: every selected snapshot to a .vtp, and the .pvd of the series
// (free_surface.hpp; docs/post.md "surface").
#include "sphworks/post/free_surface.hpp"

#include "sphworks/core/error.hpp"
#include "sphworks/core/log.hpp"
#include "sphworks/io/atomic_file.hpp"
#include "sphworks/post/pressure_map.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace sphworks::post {
namespace fs = std::filesystem;

namespace {

void check_options(const SurfaceRunOptions& o) {
  if (!(o.level > 0 && o.level < 1))
    throw InputError("sph-post surface: --level must lie strictly between 0 and 1 (the fluid "
                     "fraction is 0 in air, about 1 in water; 0.5 is the free surface)");
  if (!(o.alpha > 0) || !std::isfinite(o.alpha))
    throw InputError("sph-post surface: --alpha must be a positive number (h = alpha dr)");
  if (!(o.spacing >= 0) || !std::isfinite(o.spacing))
    throw InputError("sph-post surface: --spacing must be a positive length in m (default dr/2)");
}

// "snap_000120.h5" -> "surface_000120.vtp".
std::string surface_name(const fs::path& snapshot) {
  std::string stem = snapshot.stem().string();
  if (stem.rfind("snap_", 0) == 0) stem = stem.substr(5);
  return "surface_" + stem + ".vtp";
}

bool absent(const io::ParticleFile& f, const std::string& field) {
  return std::find(f.absent_fields.begin(), f.absent_fields.end(), field) != f.absent_fields.end();
}

}  // namespace

std::vector<fs::path> write_surface_series(const fs::path& run_dir, const SurfaceRunOptions& o,
                                           Log& log) {
  check_options(o);
  const auto selected = select_snapshots(list_snapshots(run_dir), o.selection);
  const fs::path out = o.out_dir.empty() ? run_dir / "post" / "surface" : o.out_dir;
  log.info("surface: ", selected.size(), selected.size() == 1 ? " snapshot" : " snapshots",
           ", ", sph::kernel_name(o.kernel), " kernel, h = ", o.alpha, " dr, level ", o.level,
           " -> ", out.string());
  std::vector<fs::path> written;
  std::vector<std::pair<double, std::string>> series;
  FieldNeeds needs;
  needs.density = true;
  needs.fluid_mass = true;
  needs.command = "surface";
  const Vec3 frame = io::read_particle_metadata(selected.front().path).local_origin;
  SnapshotReader reader(run_dir, frame, needs);
  for (std::size_t i = 0; i < selected.size(); ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const SnapshotEntry& s = selected[i];
    const SnapshotData data = reader.read(s.path);
    const io::ParticleFile& file = data.file;
    const double dr = file.meta.dr;
    if (!(dr > 0) || !std::isfinite(dr))
      throw InputError(input_message(s.path.string(), "attribute 'dr'",
                                     "is not a positive length",
                                     "regenerate the run with this sphworks"));
    const double h = o.alpha * dr;
    const double spacing = o.spacing > 0 ? o.spacing : dr / 2;
    // Along periodic axes the field sees the water beyond each face through its images, and
    // the grid spans the domain: the surface continues across the faces instead of closing.
    PeriodicDomain periodic = o.periodic;
    periodic.lo += o.periodic_frame - frame;
    periodic.hi += o.periodic_frame - frame;
    const double support = sph::with_kernel(o.kernel, h, [](const auto& k) { return k.support(); });
    ParticleSet images;
    if (periodic.any()) images = with_periodic_images(file.particles, periodic, support + 2 * dr);
    const FluidFraction field(periodic.any() ? images : file.particles, o.kernel, h,
                              !absent(file, "velocity"));
    if (spacing < dr / 16 * (1 - 1e-12) || spacing > field.support() * (1 + 1e-12)) {
      std::ostringstream m;
      m << "sph-post surface: --spacing " << spacing << " m is outside [dr/16, kernel support] = ["
        << dr / 16 << ", " << field.support() << "] m for " << s.path.filename().string()
        << " (dr = " << dr << " m); the default is dr/2";
      throw InputError(m.str());
    }
    GridOptions g;
    g.spacing = spacing;
    g.coarse = dr;
    g.level = o.level;
    g.periodic = periodic;
    SurfaceStats st;
    const SurfaceMesh mesh = extract_free_surface(field, g, &st);
    SurfaceInfo info;
    info.meta = file.meta;
    info.meta.local_origin = frame;
    info.kernel = o.kernel;
    info.h = h;
    info.spacing = spacing;
    info.level = o.level;
    const std::string name = surface_name(s.path);
    write_surface_vtp(out / name, mesh, info);
    written.push_back(out / name);
    series.emplace_back(file.meta.time, name);
    if (field.skipped() > 0)
      log.warn(s.path.string(), ": ", field.skipped(),
               " fluid particles with a non-finite position, velocity or volume left out");
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    char line[64];
    std::snprintf(line, sizeof line, "%.3g s", secs);
    log.info("surface ", i + 1, "/", selected.size(), ": ", s.path.filename().string(), " t=",
             file.meta.time, " s: ", field.used(), " fluid particles, ", mesh.triangles.size(),
             " triangles (", line, ") -> ", name);
  }
  write_pvd(out / "surface.pvd", series);  // pressure_map.hpp
  written.push_back(out / "surface.pvd");
  return written;
}

}  // namespace sphworks::post
