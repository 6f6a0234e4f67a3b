#pragma once
// Collective particle files and checkpoints over MPI-IO (parallel HDF5): every rank of a
// communicator holds part of the particles and all write ONE file together, in exactly the
// layout of the serial writers (particle_file.hpp, checkpoint_file.hpp: same datasets, types,
// shapes, attributes and versions), so every serial reader reads the result unchanged. Rows are
// concatenated in rank order. A file may be read back on any number of ranks, each getting an
// even slice of the rows (docs/file-format.md, "Parallel files").
//
// Every function is collective over `comm`: all ranks call it with the same path. A failure on
// any rank (bad input, an HDF5 error, a rename that fails) is thrown on every rank as the same
// exception (InputError stays InputError) with the same message, so no rank waits forever for
// the others. Writers are atomic like the serial ones: a temporary name beside the target
// (decided by rank 0), renamed by rank 0 after the collective close; the final name is never
// touched by a failed write.
#include "sphworks/core/particle_set.hpp"
#include "sphworks/io/checkpoint_file.hpp"
#include "sphworks/io/particle_file.hpp"

#include <mpi.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace sphworks::io {

/// Rows of this rank in a file of `total` rows: [offset, offset + count).
struct RowSlice {
  std::uint64_t offset = 0, count = 0, total = 0;
};

/// The slice that read_particle_file_slice gives rank `rank` of `ranks` in a file of `total`
/// rows: [total·rank/ranks, total·(rank+1)/ranks) in 64-bit integer arithmetic.
RowSlice even_slice(std::uint64_t total, int rank, int ranks);

/// Collective write_particle_file: each rank passes its particles, and its owned ones
/// [0, p.owned()) are written (ghosts belong to another rank, as in the serial writer); ranks
/// with 0 particles are fine. The metadata, compression level and field selection are rank
/// 0's (every rank should pass the same). Compression > 0: chunked, shuffled and deflated,
/// written collectively as the serial writer lays it out. Parent directories are created.
void write_particle_file_collective(MPI_Comm comm, const std::filesystem::path& path,
                                    const ParticleSet& p, const ParticleMetadata& meta,
                                    int compression = 0,
                                    const std::optional<std::vector<std::string>>& fields =
                                        std::nullopt);

/// Collective read_particle_file of this rank's rows (even_slice), every field, with the same
/// refusals (InputError naming the file and the place), thrown on every rank. `slice` gets the
/// rows read.
ParticleFile read_particle_file_slice(MPI_Comm comm, const std::filesystem::path& path,
                                      RowSlice* slice = nullptr);

/// Collective write_checkpoint: every field uncompressed plus /checkpoint. `state` (reals,
/// integers, strings, arrays) is rank 0's and written as the serial writer does.
/// `particle_arrays` are per-particle arrays of this rank's owned rows: name -> values of
/// p.owned() × components doubles, components given per name by `particle_array_components`
/// (the same names and components on every rank; a rank with 0 rows still passes each name,
/// with an empty vector). Each is written as /checkpoint/arrays/<name>, ONE 1-D float64 dataset
/// of total × components values in rank order: exactly what write_checkpoint writes for
/// state.arrays[name] of the concatenated set. A name may not also be a key of state.arrays.
void write_checkpoint_collective(MPI_Comm comm, const std::filesystem::path& path,
                                 const ParticleSet& p, const ParticleMetadata& meta,
                                 const CheckpointState& state,
                                 const std::map<std::string, std::vector<double>>& particle_arrays,
                                 const std::map<std::string, int>& particle_array_components);

/// Collective read_checkpoint of this rank's rows (even_slice), same refusals. The arrays
/// named in `particle_arrays` (name -> components) are per particle: those present in the file
/// come back in `*sliced` holding this rank's rows (count × components values; a dataset whose
/// length is not total × components is refused), absent ones stay absent, and none of them is
/// put in state.arrays. Every other array is read whole into state.arrays on every rank.
CheckpointFile read_checkpoint_slice(MPI_Comm comm, const std::filesystem::path& path,
                                     const std::map<std::string, int>& particle_arrays,
                                     std::map<std::string, std::vector<double>>* sliced,
                                     RowSlice* slice = nullptr);

}  // namespace sphworks::io
