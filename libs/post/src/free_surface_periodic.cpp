// Periodic images for the free surface (free_surface.hpp, with_periodic_images).
#include "sphworks/core/error.hpp"
#include "sphworks/post/free_surface.hpp"

#include <string>

namespace sphworks::post {

ParticleSet with_periodic_images(const ParticleSet& ps, const PeriodicDomain& d, double reach) {
  ParticleSet out;
  std::size_t n = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) n += ps.kind[i] == Kind::Fluid;
  out.reserve(n);
  const auto copy = [&out](const ParticleSet& from, std::size_t i, const Vec3& x) {
    const std::size_t k = out.size();
    out.resize(k + 1);
    out.id[k] = from.id[i];
    out.kind[k] = Kind::Fluid;
    out.position[k] = x;
    out.velocity[k] = from.velocity[i];
    out.density[k] = from.density[i];
    out.pressure[k] = from.pressure[i];
    out.mass[k] = from.mass[i];
  };
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind[i] == Kind::Fluid) copy(ps, i, ps.position[i]);
  for (int a = 0; a < 3; ++a) {
    if (!d.axes[a]) continue;
    const double period = d.hi[a] - d.lo[a];
    if (!(period > 0))
      throw Error("free surface: periodic axis " + std::to_string(a) + " has the period " +
                  std::to_string(period) + " m; it must be positive");
    const std::size_t m = out.size();  // the images of this axis are not imaged again along it
    for (std::size_t i = 0; i < m; ++i) {
      const Vec3 x = out.position[i];
      if (x[a] < d.lo[a] + reach) {
        Vec3 y = x;
        y[a] += period;
        copy(out, i, y);
      }
      if (x[a] > d.hi[a] - reach) {
        Vec3 y = x;
        y[a] -= period;
        copy(out, i, y);
      }
    }
  }
  return out;
}

}  // namespace sphworks::post
