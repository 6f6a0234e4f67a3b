#pragma once
// Checkpoint files (docs/file-format.md, "Checkpoint files"): a complete particle file (every
// registry field, uncompressed) plus a group /checkpoint with the solver's resume state. Any
// reader of particle files also reads a checkpoint as a snapshot. Doubles round-trip bit for
// bit (a restart is tested to be bit-identical). Written atomically: temporary name, rename.
#include "sphworks/io/particle_file.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace sphworks::io {

/// Layout version of the /checkpoint group (its own attributes; the particle part has its own).
inline constexpr int kCheckpointFormatMajor = 1;
inline constexpr int kCheckpointFormatMinor = 0;

/// The solver's resume state, by name. Names: non-empty, no '/', not "." (Error otherwise);
/// strings: no NUL character.
struct CheckpointState {
  std::map<std::string, double> reals;
  std::map<std::string, std::int64_t> integers;
  std::map<std::string, std::string> strings;
  std::map<std::string, std::vector<double>> arrays;

  bool operator==(const CheckpointState&) const = default;
};

struct CheckpointFile {
  ParticleFile particles;
  CheckpointState state;
};

/// Writes every field of `p` (owned particles) and `state` to `path`, atomically. `borrowed`:
/// more arrays of the state, written from the caller's memory without a copy (the solver's
/// per-particle arrays would otherwise double at the peak); they read back into state.arrays.
void write_checkpoint(const std::filesystem::path& path, const ParticleSet& p,
                      const ParticleMetadata& meta, const CheckpointState& state,
                      const std::map<std::string, std::span<const double>>& borrowed = {});

/// Reads a checkpoint. Refuses (InputError, one line naming the file) a plain particle file
/// without the /checkpoint group, a checkpoint that lacks a particle field, a newer major
/// layout, and damaged or truncated files (as read_particle_file does).
CheckpointFile read_checkpoint(const std::filesystem::path& path);

}  // namespace sphworks::io
