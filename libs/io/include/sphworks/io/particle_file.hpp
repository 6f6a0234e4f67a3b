#pragma once
// The particle-set HDF5 file (docs/file-format.md): one dataset per field of the ParticleSet
// registry, SI units, plus attributes. Versioned: a reader refuses a newer major version.
// Writers write to "<path>.tmp-<pid>" and rename, so a crash never leaves a torn file under
// the final name.
#include "sphworks/core/particle_set.hpp"

#include <cstdint>
#include <filesystem>
#include <string>

namespace sphworks::io {

/// Format version written by this build; readers accept any minor of the same major.
inline constexpr int kParticleFormatMajor = 1;
inline constexpr int kParticleFormatMinor = 0;

/// File-level attributes of a particle set.
struct ParticleMetadata {
  double dr = 0.0;                 ///< lattice spacing, m
  double time = 0.0;               ///< physical time, s
  std::int64_t step = 0;           ///< time step counter
  std::string case_name;
  std::string creator;             ///< e.g. "sph-mesh2particles 0.1.0 (abc123)"
  Vec3 local_origin = Vec3::Zero();///< positions are relative to this point (georeferenced data)
  std::string crs;                 ///< coordinate reference system of local_origin, "" if none
  std::uint64_t next_id = 0;       ///< first id not used yet (ids are never reused)
};

struct ParticleFile {
  ParticleSet particles;
  ParticleMetadata meta;
};

/// Writes all fields of `p` (owned particles only) with optional gzip `compression` 0..9.
void write_particle_file(const std::filesystem::path& path, const ParticleSet& p,
                         const ParticleMetadata& meta, int compression = 0);

/// Reads a particle file; throws InputError naming the file and the dataset on a missing
/// dataset, unequal lengths, a newer major version, or an unreadable/truncated file.
ParticleFile read_particle_file(const std::filesystem::path& path);

}  // namespace sphworks::io
