#pragma once
// The smallest sph-solve run folder of the app tests: a free block of fluid in a box.
#include "sphworks/io/particle_file.hpp"
#include "test_support.hpp"

#include <filesystem>
#include <limits>
#include <string>

namespace sphworks::test {

// A free block of 6^3 fluid particles (dr = 1 cm) in a 10 cm box without gravity or walls,
// moving at `u`: the smallest run that reaches a face.
inline std::filesystem::path block_run(const std::filesystem::path& dir, const Vec3& u,
                                       const std::string& extra_toml,
                                       double nan_velocity_of_one = 0) {
  const double dr = 0.01;
  ParticleSet ps;
  ps.resize(216);
  std::size_t i = 0;
  for (int z = 0; z < 6; ++z)
    for (int y = 0; y < 6; ++y)
      for (int x = 0; x < 6; ++x, ++i) {
        ps.id[i] = i;
        ps.position[i] = Vec3(0.02 + (x + 0.5) * dr, 0.02 + (y + 0.5) * dr, 0.03 + (z + 0.5) * dr);
        ps.velocity[i] = u;
        ps.volume[i] = dr * dr * dr;
        ps.density[i] = 1000;
        ps.mass[i] = 1000 * ps.volume[i];
      }
  if (nan_velocity_of_one != 0) ps.velocity[100].x() = std::numeric_limits<double>::quiet_NaN();
  io::ParticleMetadata meta;
  meta.dr = dr;
  meta.next_id = i;
  io::write_particle_file(dir / "fluid.h5", ps, meta);
  sphworks::test::write_text(dir / "case.toml",
                             "[lattice]\ndr = 0.01\n[fluid]\ngravity = [0, 0, 0]\n"
                             "[domain]\nmin = [0, 0, 0]\nmax = [0.1, 0.1, 0.1]\n" +
                                 extra_toml +
                                 "\n[solver]\npreset = \"none\"\nc0 = 10\nt_end = 0.05\n"
                                 "[output]\ninterval = 0.01\n");
  return dir / "case.toml";
}


}  // namespace sphworks::test
