#include "sphworks/io/atomic_file.hpp"

#include "sphworks/core/error.hpp"

#include <string>
#include <system_error>
#include <unistd.h>

namespace sphworks::io {

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  const auto dir = target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw InputError(input_message(target_.string(), "", "cannot create directory '" +
                                   dir.string() + "': " + ec.message(),
                                   "choose a writable output location"));
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on a chain of string operator+.
  std::string name = ".";
  name += target_.filename().string();
  name += ".tmp-";
  name += std::to_string(::getpid());
  temp_ = dir / name;
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) throw Error(target_.string() + ": cannot rename the finished file into place: " + ec.message());
  committed_ = true;
}

}  // namespace sphworks::io
