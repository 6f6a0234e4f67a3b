// The ISPH pressure solve's exchanges across ranks (isph_ranks.hpp).
#include "isph_ranks.hpp"

#include "sphworks/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace sphworks::solver::detail {

namespace {

// Counts to displacements (MPI_Alltoallv's and MPI_Allgatherv's int offsets).
std::vector<int> displacements(const std::vector<int>& counts) {
  std::vector<int> d(counts.size() + 1, 0);
  for (std::size_t k = 0; k < counts.size(); ++k) d[k + 1] = d[k] + counts[k];
  return d;
}

}  // namespace

RowBlocks::RowBlocks(MPI_Comm comm, std::int64_t rows) : comm_(comm) {
  MPI_Comm_rank(comm, &rank_);
  MPI_Comm_size(comm, &size_);
  std::vector<std::int64_t> counts(static_cast<std::size_t>(size_), 0);
  MPI_Allgather(&rows, 1, MPI_INT64_T, counts.data(), 1, MPI_INT64_T, comm);
  begin_.assign(static_cast<std::size_t>(size_) + 1, 0);
  for (int k = 0; k < size_; ++k) begin_[k + 1] = begin_[k] + counts[k];
}

int RowBlocks::owner(std::int64_t row) const {
  // The last block that starts at or before row (empty blocks start where the next one does).
  const auto it = std::upper_bound(begin_.begin(), begin_.end() - 1, row);
  return static_cast<int>(it - begin_.begin()) - 1;
}

void RowBlocks::values_at(std::span<const double> x, std::span<const std::int64_t> rows,
                          std::vector<double>& out) const {
  if (static_cast<std::int64_t>(x.size()) != end() - first())
    throw Error("RowBlocks::values_at: the block has " + std::to_string(x.size()) +
                " values for " + std::to_string(end() - first()) + " rows");
  out.assign(rows.size(), 0.0);
  // Requests grouped by owner, in the order of `rows` within each group.
  std::vector<int> send_count(static_cast<std::size_t>(size_), 0);
  std::vector<int> owner_of(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (rows[k] < 0 || rows[k] >= total())
      throw Error("RowBlocks::values_at: row " + std::to_string(rows[k]) + " outside [0, " +
                  std::to_string(total()) + ")");
    owner_of[k] = owner(rows[k]);
    ++send_count[static_cast<std::size_t>(owner_of[k])];
  }
  const std::vector<int> sd = displacements(send_count);
  std::vector<std::int64_t> ask(rows.size());
  std::vector<int> at(sd.begin(), sd.end() - 1), slot(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    slot[k] = at[static_cast<std::size_t>(owner_of[k])]++;
    ask[static_cast<std::size_t>(slot[k])] = rows[k];
  }
  std::vector<int> recv_count(static_cast<std::size_t>(size_), 0);
  MPI_Alltoall(send_count.data(), 1, MPI_INT, recv_count.data(), 1, MPI_INT, comm_);
  const std::vector<int> rd = displacements(recv_count);
  std::vector<std::int64_t> asked(static_cast<std::size_t>(rd.back()));
  MPI_Alltoallv(ask.data(), send_count.data(), sd.data(), MPI_INT64_T, asked.data(),
                recv_count.data(), rd.data(), MPI_INT64_T, comm_);
  std::vector<double> answer(asked.size());
  for (std::size_t k = 0; k < asked.size(); ++k)
    answer[k] = x[static_cast<std::size_t>(asked[k] - first())];
  std::vector<double> got(rows.size());
  MPI_Alltoallv(answer.data(), recv_count.data(), rd.data(), MPI_DOUBLE, got.data(),
                send_count.data(), sd.data(), MPI_DOUBLE, comm_);
  for (std::size_t k = 0; k < rows.size(); ++k) out[k] = got[static_cast<std::size_t>(slot[k])];
}

double relative_residual_across(const RowBlocks& blocks, const sph::CsrMatrix& A,
                                std::span<const double> b, std::span<const double> x) {
  // The other ranks' columns, each fetched once.
  std::vector<std::int64_t> remote;
  for (const std::int64_t c : A.col)
    if (!blocks.mine(c)) remote.push_back(c);
  std::sort(remote.begin(), remote.end());
  remote.erase(std::unique(remote.begin(), remote.end()), remote.end());
  std::vector<double> remote_x;
  blocks.values_at(x, remote, remote_x);
  const auto value = [&](std::int64_t c) {
    if (blocks.mine(c)) return x[static_cast<std::size_t>(c - blocks.first())];
    const auto it = std::lower_bound(remote.begin(), remote.end(), c);
    return remote_x[static_cast<std::size_t>(it - remote.begin())];
  };
  double sums[2] = {0, 0};  // ||b - A x||^2, ||b||^2
  for (std::size_t r = 0; r < A.rows(); ++r) {
    double ax = 0;
    for (std::int64_t k = A.row_ptr[r]; k < A.row_ptr[r + 1]; ++k)
      ax += A.value[static_cast<std::size_t>(k)] * value(A.col[static_cast<std::size_t>(k)]);
    const double d = b[r] - ax;
    sums[0] += d * d;
    sums[1] += b[r] * b[r];
  }
  MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, blocks.comm());
  if (sums[1] == 0) return sums[0] == 0 ? 0.0 : std::numeric_limits<double>::infinity();
  return std::sqrt(sums[0] / sums[1]);
}

std::int64_t link_remote_parents(MPI_Comm comm, const ParticleSet& ps,
                                 std::span<const std::uint8_t> ghost,
                                 std::span<const std::int64_t> parent,
                                 std::span<const double> dirichlet, const sph::PpeParams& pp,
                                 sph::PpeSystem& sys) {
  const std::size_t n = ps.size();
  const auto missing = [&](std::size_t i) {
    return ps.kind[i] == Kind::Fictitious && !ghost[i] && ps.parent[i] >= 0 && parent[i] < 0;
  };
  std::vector<std::int64_t> ask;
  for (std::size_t i = 0; i < n; ++i)
    if (missing(i)) ask.push_back(ps.parent[i]);
  std::sort(ask.begin(), ask.end());
  ask.erase(std::unique(ask.begin(), ask.end()), ask.end());
  int size = 1;
  MPI_Comm_size(comm, &size);
  // Few ids (fictitious particles near a cut whose parent is beyond the halo): every rank
  // sees every request and answers for its own wall particles.
  int count = static_cast<int>(ask.size());
  std::vector<int> counts(static_cast<std::size_t>(size));
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  std::vector<int> disp = displacements(counts);
  if (disp.back() == 0) return 0;
  std::vector<std::int64_t> all(static_cast<std::size_t>(disp.back()));
  MPI_Allgatherv(ask.data(), count, MPI_INT64_T, all.data(), counts.data(), disp.data(),
                 MPI_INT64_T, comm);
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  std::unordered_map<std::int64_t, std::size_t> own_wall;
  for (std::size_t i = 0; i < n; ++i)
    if (ps.kind[i] == Kind::Wall && !ghost[i])
      own_wall.emplace(static_cast<std::int64_t>(ps.id[i]), i);
  // Answer: id, row, unknown, value, x, y, z (ids and rows below 2^53: exact as doubles).
  constexpr int kFields = 7;
  std::vector<double> answer;
  for (const std::int64_t id : all) {
    const auto it = own_wall.find(id);
    if (it == own_wall.end()) continue;
    const std::size_t w = it->second;
    const Vec3& x = ps.position[w];
    answer.insert(answer.end(),
                  {static_cast<double>(id), static_cast<double>(sys.row_of[w]),
                   sys.role[w] == sph::PpeRole::Unknown ? 1.0 : 0.0,
                   dirichlet.empty() ? 0.0 : dirichlet[w], x.x(), x.y(), x.z()});
  }
  count = static_cast<int>(answer.size());
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  disp = displacements(counts);
  std::vector<double> answers(static_cast<std::size_t>(disp.back()));
  MPI_Allgatherv(answer.data(), count, MPI_DOUBLE, answers.data(), counts.data(), disp.data(),
                 MPI_DOUBLE, comm);
  std::unordered_map<std::int64_t, std::size_t> found;  // id -> its record in answers
  for (std::size_t k = 0; k + kFields <= answers.size(); k += kFields)
    found.emplace(static_cast<std::int64_t>(answers[k]), k);
  std::int64_t linked = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!missing(i)) continue;
    const auto it = found.find(ps.parent[i]);
    if (it == found.end()) continue;  // no rank holds it: an orphan, as on one rank
    const double* rec = answers.data() + it->second;
    sph::PpeLink& l = sys.link[i];
    l.row = static_cast<std::int64_t>(rec[1]);
    l.unknown = rec[2] != 0 ? 1 : 0;
    l.value = rec[3];
    l.lift = pp.gravity.dot(ps.position[i] - Vec3(rec[4], rec[5], rec[6]));
    ++linked;
  }
  return linked;
}

}  // namespace sphworks::solver::detail
