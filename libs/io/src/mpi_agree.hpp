#pragma once
// Agreement among the ranks of a collective file operation (collective_file.cpp): a failure on
// one rank must become the same exception on every rank, never a rank waiting forever in a
// collective call that the failed one skipped; and rank 0's settings reach every rank as bytes.
// Private to libs/io.
#include "sphworks/core/error.hpp"
#include "sphworks/io/collective_file.hpp"

#include <mpi.h>

#include <cstdint>
#include <cstring>
#include <exception>
#include <string>
#include <type_traits>
#include <vector>

namespace sphworks::io::mpi {

int rank_of(MPI_Comm comm);
int size_of(MPI_Comm comm);

/// The first exception that this rank met during a collective operation, kept instead of
/// thrown so that the rank still makes every collective call the others make.
class Failure {
 public:
  /// Runs f; an exception it throws is kept (only the first one is) and not rethrown.
  template <class F>
  void attempt(F&& f) noexcept {
    try {
      f();
    } catch (const InputError& e) {
      note(kInput, e.what());
    } catch (const std::exception& e) {
      note(kRuntime, e.what());
    }
  }
  bool failed() const { return kind_ != kNone; }
  /// Collective: when any rank failed, every rank throws the failure of the lowest failing
  /// rank (InputError or Error, its message). Also a barrier.
  void agree(MPI_Comm comm) const;

 private:
  enum Kind : int { kNone = 0, kRuntime = 1, kInput = 2 };
  void note(Kind k, const char* what) {
    if (kind_ != kNone) return;
    kind_ = k;
    message_ = what;
  }
  Kind kind_ = kNone;
  std::string message_;
};

/// The rows of each rank when rank r holds `count` rows: offset = sum of lower ranks' counts.
RowSlice concatenated_rows(MPI_Comm comm, std::uint64_t count);

/// Rank 0's `bytes` on every rank (resized there).
void broadcast(MPI_Comm comm, std::vector<char>& bytes);

/// Serialises values into bytes for broadcast; Unpacker reads them back in the same order.
class Packer {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof v);
  }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  template <class T>
  void put(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    for (const T& x : v) put(x);
  }
  std::vector<char>& bytes() { return bytes_; }

 private:
  std::vector<char> bytes_;
};

class Unpacker {
 public:
  explicit Unpacker(const std::vector<char>& bytes) : bytes_(bytes) {}
  template <class T>
  void get(T& v) {
    if constexpr (std::is_same_v<T, std::string>) {
      const auto n = size();
      v.assign(take(n), n);
    } else if constexpr (requires { typename T::value_type; v.resize(0); }) {
      v.resize(size());
      for (auto& x : v) get(x);
    } else {
      static_assert(std::is_trivially_copyable_v<T>);
      std::memcpy(&v, take(sizeof v), sizeof v);
    }
  }

 private:
  std::size_t size() {
    std::uint64_t n = 0;
    get(n);
    return static_cast<std::size_t>(n);
  }
  const char* take(std::size_t n);
  const std::vector<char>& bytes_;
  std::size_t at_ = 0;
};

}  // namespace sphworks::io::mpi
