#include "mpi_agree.hpp"

#include "sphworks/core/error.hpp"

#include <climits>

namespace sphworks::io::mpi {

int rank_of(MPI_Comm comm) {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}

int size_of(MPI_Comm comm) {
  int s = 1;
  MPI_Comm_size(comm, &s);
  return s;
}

void Failure::agree(MPI_Comm comm) const {
  const int me = rank_of(comm);
  const int mine = failed() ? me : INT_MAX;
  int first = INT_MAX;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == INT_MAX) return;
  // The lowest failing rank's exception, so that every rank reports the same thing.
  std::vector<char> bytes;
  int kind = kind_;
  if (me == first) bytes.assign(message_.begin(), message_.end());
  MPI_Bcast(&kind, 1, MPI_INT, first, comm);
  std::uint64_t n = bytes.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, first, comm);
  bytes.resize(static_cast<std::size_t>(n));
  if (n > 0) MPI_Bcast(bytes.data(), static_cast<int>(n), MPI_CHAR, first, comm);
  const std::string message(bytes.begin(), bytes.end());
  if (kind == kInput) throw Collective<InputError>(message);
  throw Collective<Error>(message);
}

RowSlice concatenated_rows(MPI_Comm comm, std::uint64_t count) {
  RowSlice s;
  s.count = count;
  std::uint64_t offset = 0;
  MPI_Exscan(&count, &offset, 1, MPI_UINT64_T, MPI_SUM, comm);
  // MPI_Exscan leaves rank 0's result undefined.
  s.offset = rank_of(comm) == 0 ? 0 : offset;
  MPI_Allreduce(&count, &s.total, 1, MPI_UINT64_T, MPI_SUM, comm);
  return s;
}

void broadcast(MPI_Comm comm, std::vector<char>& bytes) {
  std::uint64_t n = bytes.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, 0, comm);
  if (n > static_cast<std::uint64_t>(INT_MAX))
    throw Error("collective file: settings of " + std::to_string(n) + " bytes exceed one broadcast");
  bytes.resize(static_cast<std::size_t>(n));
  if (n > 0) MPI_Bcast(bytes.data(), static_cast<int>(n), MPI_CHAR, 0, comm);
}

const char* Unpacker::take(std::size_t n) {
  if (at_ + n > bytes_.size()) throw Error("collective file: truncated settings broadcast");
  const char* p = bytes_.data() + at_;
  at_ += n;
  return p;
}

}  // namespace sphworks::io::mpi
