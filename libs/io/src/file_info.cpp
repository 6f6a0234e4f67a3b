#include "sphworks/io/file_info.hpp"

#include "hdf5_util.hpp"
#include "sphworks/io/particle_file.hpp"
#include "sphworks/io/surface_file.hpp"

#include <array>
#include <sstream>

namespace sphworks::io {

FileKind detect_file_kind(const std::filesystem::path& path) {
  const h5::Reader r{path.string()};
  std::string format;
  {
    h5::ErrorSilence quiet;
    h5::Id file = h5::open_file(path, r);
    format = h5::read_string_attr(file.get(), "format", r, "attribute 'format'");
  }
  if (format == "sphworks-particles") return FileKind::Particles;
  if (format == "sphworks-surfaces") return FileKind::Surfaces;
  r.refuse("attribute 'format'", "unknown format '" + format + "'",
           "expected a sphworks particle or surface file");
}

namespace {

void bounds_line(std::ostringstream& s, bool any, const Vec3& lo, const Vec3& hi) {
  if (!any) {
    s << "  bounds: (empty)\n";
    return;
  }
  s << "  bounds (absolute, m): [" << lo.x() << ", " << lo.y() << ", " << lo.z() << "] to ["
    << hi.x() << ", " << hi.y() << ", " << hi.z() << "]\n";
}

}  // namespace

std::string describe_file(const std::filesystem::path& path) {
  std::ostringstream s;
  s.precision(10);
  if (detect_file_kind(path) == FileKind::Particles) {
    const auto f = read_particle_file(path);
    const auto& p = f.particles;
    s << path.string() << ": sphworks particle set, format " << kParticleFormatMajor << ".x\n";
    s << "  case: " << f.meta.case_name << ", creator: " << f.meta.creator << "\n";
    s << "  dr = " << f.meta.dr << " m, time = " << f.meta.time << " s, step = " << f.meta.step
      << ", next id = " << f.meta.next_id << "\n";
    std::array<std::size_t, 3> per_kind{};
    Vec3 lo = Vec3::Constant(0), hi = Vec3::Constant(0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto k = static_cast<std::size_t>(p.kind[i]);
      if (k < per_kind.size()) ++per_kind[k];
      lo = i ? lo.cwiseMin(p.position[i]) : p.position[i];
      hi = i ? hi.cwiseMax(p.position[i]) : p.position[i];
    }
    s << "  particles: " << p.size() << " (fluid " << per_kind[0] << ", wall " << per_kind[1]
      << ", fictitious " << per_kind[2] << ")\n";
    bounds_line(s, !p.empty(), lo + f.meta.local_origin, hi + f.meta.local_origin);
    s << "  local origin: [" << f.meta.local_origin.x() << ", " << f.meta.local_origin.y() << ", "
      << f.meta.local_origin.z() << "]" << (f.meta.crs.empty() ? "" : ", CRS " + f.meta.crs)
      << "\n";
  } else {
    const auto f = read_surface_file(path);
    s << path.string() << ": sphworks surface set, format " << kSurfaceFormatMajor << ".x\n";
    s << "  case: " << f.case_name << ", creator: " << f.creator << ", dr = " << f.dr << " m\n";
    for (const auto& b : f.bodies) {
      Vec3 lo, hi;
      const bool any = b.mesh.bounds(lo, hi);
      s << "  body " << b.name << ": " << b.mesh.num_triangles() << " triangles, fluid "
        << fluid_side_name(b.fluid_side) << (b.closed ? ", closed" : ", open") << "\n  ";
      bounds_line(s, any, lo + f.local_origin, hi + f.local_origin);
    }
  }
  return s.str();
}

}  // namespace sphworks::io
