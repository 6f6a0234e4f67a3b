#pragma once
// What the ISPH pressure solve needs across MPI ranks beyond the halo (docs/isph.md "Across
// ranks"): each rank holds the rows of its own particles, numbered globally in rank order, and
// a few values live on other ranks than the halo brings:
//   - the solution at rows of other ranks (the ghosts' rows, the parents of fictitious
//     particles), for the pressure of the storage and for the recomputed residual;
//   - the parent wall particle of a fictitious particle, which may lie farther from the rank's
//     box than the halo reaches (layers deeper than the kernel support).
// All of these are collective over comm and exchange only what is asked for.
#include "sphworks/core/particle_set.hpp"
#include "sphworks/sph/csr_matrix.hpp"
#include "sphworks/sph/ppe.hpp"

#include <mpi.h>

#include <cstdint>
#include <span>
#include <vector>

namespace sphworks::solver::detail {

/// The blocks of rows of every rank: rank k holds [begin[k], begin[k + 1]).
class RowBlocks {
 public:
  /// Collective: this rank's row count; the blocks follow in rank order.
  RowBlocks(MPI_Comm comm, std::int64_t rows);
  MPI_Comm comm() const { return comm_; }
  std::int64_t first() const { return begin_[rank_]; }
  std::int64_t end() const { return begin_[rank_ + 1]; }
  std::int64_t total() const { return begin_.back(); }
  bool mine(std::int64_t row) const { return row >= first() && row < end(); }
  int owner(std::int64_t row) const;

  /// Collective: out[k] = x_global[rows[k]], x being this rank's block of the vector.
  void values_at(std::span<const double> x, std::span<const std::int64_t> rows,
                 std::vector<double>& out) const;

 private:
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  std::vector<std::int64_t> begin_;  // size_ + 1 entries
};

/// Collective: ||b - A x||_2 / ||b||_2 over all ranks' blocks (A's columns global), computed
/// from the assembled blocks, independently of the linear solver. 0 when b = 0 and A x = 0.
double relative_residual_across(const RowBlocks& blocks, const sph::CsrMatrix& A,
                                std::span<const double> b, std::span<const double> x);

/// Collective: the links (sph::ppe_links) of this rank's own fictitious particles whose parent
/// (ps.parent, an id) is not in the storage (parent[i] < 0), from the rank that owns that wall
/// particle: its row, role and Dirichlet value (dirichlet: per particle, empty: 0). A parent
/// that no rank holds leaves an orphan, as on one rank. Returns how many were linked.
std::int64_t link_remote_parents(MPI_Comm comm, const ParticleSet& ps,
                                 std::span<const std::uint8_t> ghost,
                                 std::span<const std::int64_t> parent,
                                 std::span<const double> dirichlet, const sph::PpeParams& pp,
                                 sph::PpeSystem& sys);

}  // namespace sphworks::solver::detail
