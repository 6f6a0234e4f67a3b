#pragma once
// The layout of the /checkpoint group (docs/file-format.md, "Checkpoint files"), shared by the
// serial writer and reader (checkpoint_file.cpp) and the collective ones (collective_file.cpp).
// Private to libs/io.
#include "hdf5_util.hpp"
#include "sphworks/io/checkpoint_file.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace sphworks::io::layout {

inline constexpr const char* kCheckpointGroup = "checkpoint";
inline constexpr const char* kCheckpointFormat = "sphworks-checkpoint";

/// Refuses (Error naming `file`) a state name that is empty, "." or holds '/' or NUL; `kind`
/// names the table ("real", "array", ...).
void check_state_name(const std::string& key, const std::string& file, const char* kind);

/// The scalar tables of a state in file order (the maps' order), names and strings checked.
struct StateTables {
  std::vector<std::string> real_names, int_names, string_names;
  std::vector<double> reals;
  std::vector<std::int64_t> ints;
  std::vector<std::string> strings;
};
StateTables tabulate_state(const CheckpointState& s, const std::string& file);

/// Writes a whole 1-D dataset of `n` values (float64 or int64) under `loc`: serially one call,
/// collectively every process calls it and one of them writes the values.
using PutValues = std::function<h5::Id(hid_t loc, const std::string& name, h5::Scalar type,
                                       std::size_t n, const void* data)>;

/// Writes the group /checkpoint under `root`: its format attributes, reals, integers, strings,
/// and the group `arrays` with its attribute `names` = `array_names`; returns `arrays`, where
/// the caller writes one float64 dataset per name.
h5::Id write_state_group(hid_t root, const StateTables& t,
                         const std::vector<std::string>& array_names, const PutValues& put,
                         const std::string& file);

/// Checks the particle format and opens /checkpoint with its layout version checked: the
/// refusals of read_checkpoint for a plain particle file or another layout.
h5::Id open_state_group(hid_t root, const h5::Reader& r);

/// Reads reals, integers and strings of /checkpoint into `s`, then hands each array of
/// /checkpoint/arrays, opened and checked (float64, 1-D), to `array(name, dataset, place)`.
using ArrayReader =
    std::function<void(const std::string& name, h5::Dataset& d, const std::string& place)>;
void read_state_group(hid_t cp, const h5::Reader& r, CheckpointState& s, const ArrayReader& array);

/// The message's fix for a damaged checkpoint.
extern const char* const kCheckpointFix;

}  // namespace sphworks::io::layout
