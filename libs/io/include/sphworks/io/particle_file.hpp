#pragma once
// The particle-set HDF5 file (docs/file-format.md): one dataset per field of the ParticleSet
// registry, SI units, plus attributes. Versioned: a reader refuses a newer major version.
// Writers write to "<path>.tmp-<pid>" and rename, so a crash never leaves a torn file under
// the final name.
#include "sphworks/core/particle_set.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sphworks::io {

/// Format version written by this build; readers accept any minor of the same major.
inline constexpr int kParticleFormatMajor = 1;
/// 1.1 added the root attribute `fields` (the datasets a file holds; files may omit fields).
inline constexpr int kParticleFormatMinor = 1;

/// Fields every particle file holds, whatever the selection: without them a set is unusable.
inline constexpr const char* kMandatoryParticleFields[] = {"id", "kind", "position"};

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
  /// Registry fields the file deliberately left out (its `fields` attribute does not list
  /// them), in registry order; they hold the neutral values of ParticleSet::resize.
  std::vector<std::string> absent_fields;
};

/// The field selection a writer uses: `requested` checked against the ParticleSet registry
/// (Error naming an unknown name and listing the valid ones), duplicates dropped, the
/// mandatory fields (id, kind, position) added; returned in registry order.
std::vector<std::string> resolve_particle_fields(const std::vector<std::string>& requested);

/// Writes `p` (owned particles only) with optional gzip `compression` 0..9. `fields` selects
/// the datasets written (see resolve_particle_fields); std::nullopt writes every registry
/// field. The file's `fields` attribute records the selection.
void write_particle_file(const std::filesystem::path& path, const ParticleSet& p,
                         const ParticleMetadata& meta, int compression = 0,
                         const std::optional<std::vector<std::string>>& fields = std::nullopt);

/// Reads a particle file; throws InputError naming the file and the dataset on a missing
/// dataset, unequal lengths, a newer major version, or an unreadable/truncated file. A
/// dataset missing because the file's `fields` attribute leaves it out is no error: the
/// field gets neutral values and is named in `absent_fields`.
ParticleFile read_particle_file(const std::filesystem::path& path);

/// Reads only the file-level attributes (cheap: no dataset is read), with the same refusals
/// as read_particle_file for a file that is no particle file; `count` gets the particle count.
ParticleMetadata read_particle_metadata(const std::filesystem::path& path,
                                        std::uint64_t* count = nullptr);

}  // namespace sphworks::io
