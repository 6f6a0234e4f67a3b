#pragma once
// The fluid count check of sph-post check-walls --run (docs/post.md "check-walls"): in every
// snapshot, the fluid particles counted in the file equal those of the run's first snapshot
// plus what the solver counted in through inflow zones and out through outflow zones and open
// faces in between (out/mass.csv, docs/open-boundaries.md). The particles are counted from the
// files, independently of the solver's own count; a particle lost any other way (a NaN, a bug in
// a migration, a wall it slipped through and the box it left) shows as a difference.
#include "sphworks/io/particle_file.hpp"
#include "sphworks/post/wall_crossing.hpp"

#include <filesystem>
#include <optional>
#include <vector>

namespace sphworks::post {

/// Fluid particles of a file without the inflow buffers (flag::kBuffer); InputError naming
/// `file` when buffers cannot be told apart (the file has no flags and `buffers` > 0).
std::size_t fluid_without_buffers(const io::ParticleFile& f, const std::string& file,
                                  double buffers);

class FluidBalance {
 public:
  /// The run's out/mass.csv and its first snapshot `first` (the reference of the counts).
  /// Without mass.csv (a run written before open boundaries) enabled() is false.
  FluidBalance(const std::filesystem::path& run_dir, const std::filesystem::path& first);
  bool enabled() const { return !time_.empty(); }
  /// The check of one snapshot (its mass.csv row matched by time); InputError naming
  /// mass.csv when it has no row at the snapshot's time.
  CountCheck check(const io::ParticleFile& snapshot, const std::string& file) const;

 private:
  std::size_t row_of(double time, const std::string& file) const;
  std::filesystem::path csv_;
  std::vector<double> time_, entered_, left_, buffer_;
  std::int64_t initial_ = 0;
  std::size_t first_row_ = 0;
};

}  // namespace sphworks::post
