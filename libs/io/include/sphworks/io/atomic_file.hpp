#pragma once
// Writing a file atomically: write to a temporary name beside the target, then rename over it.
// A crash, an exception or a full disk never leaves a torn file under the final name, and a
// file that was there before stays intact until the new one is complete.
#include <filesystem>

namespace sphworks::io {

class AtomicFile {
 public:
  /// Prepares to write `target`; creates missing parent directories.
  explicit AtomicFile(std::filesystem::path target);
  /// Removes the temporary file if commit() was not reached.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Where the writer writes: "<dir>/.<name>.tmp-<pid>".
  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  /// Renames the temporary file onto the target (atomic on one file system).
  void commit();

 private:
  std::filesystem::path target_, temp_;
  bool committed_ = false;
};

}  // namespace sphworks::io
