#pragma once
// What a sphworks file holds, for `--info` and for stages that accept either kind of file.
#include <filesystem>
#include <string>

namespace sphworks::io {

enum class FileKind { Particles, Surfaces };

/// Reads the file's "format" attribute; InputError if it is no sphworks HDF5 file.
FileKind detect_file_kind(const std::filesystem::path& path);

/// A human-readable summary: format version, creator, counts per particle kind or per body,
/// bounds in absolute coordinates. Reads (and so validates) the whole file.
std::string describe_file(const std::filesystem::path& path);

}  // namespace sphworks::io
