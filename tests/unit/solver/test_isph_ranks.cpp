// The ISPH pressure solve's exchanges across ranks (libs/solver/src/isph_ranks.hpp), checked
// against what one rank computes from the whole data: the solution at any global rows, the
// recomputed residual of a distributed matrix, and the parent links of fictitious particles
// whose wall particle lies on another rank. Run on 1 and on 3 ranks (tests/unit/CMakeLists.txt).
#include "isph_ranks.hpp"

#include "sphworks/solver/mpi_session.hpp"
#include "sphworks/sph/csr_matrix.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

using namespace sphworks;
using solver::detail::RowBlocks;

namespace {

class MpiEnvironment : public testing::Environment {
 public:
  void SetUp() override { session_ = std::make_unique<solver::MpiSession>(); }
  void TearDown() override { session_.reset(); }

 private:
  std::unique_ptr<solver::MpiSession> session_;
};
[[maybe_unused]] testing::Environment* const kMpiEnvironment =
    testing::AddGlobalTestEnvironment(new MpiEnvironment);

int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int ranks() {
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

// Rank k holds 2k + 3 rows, except rank 1, which holds none (an empty block in the middle).
std::int64_t rows_of(int k) { return k == 1 ? 0 : 2 * k + 3; }

double value_at(std::int64_t row) { return 10.0 * row + 0.5; }

}  // namespace

TEST(IsphRanks, BlocksAndValuesAtAnyRow) {
  const RowBlocks blocks(MPI_COMM_WORLD, rows_of(rank()));
  std::int64_t first = 0, total = 0;
  for (int k = 0; k < ranks(); ++k) {
    if (k < rank()) first += rows_of(k);
    total += rows_of(k);
  }
  EXPECT_EQ(blocks.first(), first);
  EXPECT_EQ(blocks.end(), first + rows_of(rank()));
  EXPECT_EQ(blocks.total(), total);
  for (std::int64_t r = 0, k = 0; k < ranks(); r += rows_of(static_cast<int>(k)), ++k)
    for (std::int64_t j = 0; j < rows_of(static_cast<int>(k)); ++j)
      EXPECT_EQ(blocks.owner(r + j), k) << "row " << r + j;
  std::vector<double> x;
  for (std::int64_t r = blocks.first(); r < blocks.end(); ++r) x.push_back(value_at(r));
  // Every row, backwards, each twice, and a different list on each rank.
  std::vector<std::int64_t> ask;
  for (std::int64_t r = total - 1; r >= 0; --r)
    if ((r + rank()) % 2 == 0) ask.insert(ask.end(), {r, r});
  std::vector<double> got;
  blocks.values_at(x, ask, got);
  ASSERT_EQ(got.size(), ask.size());
  for (std::size_t k = 0; k < ask.size(); ++k) EXPECT_EQ(got[k], value_at(ask[k])) << ask[k];
}

TEST(IsphRanks, ResidualAcrossRanksIsTheWholeMatrixResidual) {
  // A nonsymmetric tridiagonal matrix over all ranks' rows; each rank builds the whole one
  // for the reference and keeps its block.
  const RowBlocks blocks(MPI_COMM_WORLD, rows_of(rank()));
  const std::int64_t n = blocks.total();
  const auto entry = [&](std::int64_t r, std::int64_t c) {
    return c == r ? 4.0 + 0.1 * r : (c == r - 1 ? -1.0 - 0.01 * r : -0.7);
  };
  sph::CsrMatrix whole, mine;
  whole.global_rows = mine.global_rows = n;
  whole.row_ptr.push_back(0);
  mine.row_ptr.push_back(0);
  mine.row_begin = blocks.first();
  std::vector<double> b_whole, x_whole, b_mine, x_mine;
  for (std::int64_t r = 0; r < n; ++r) {
    for (std::int64_t c = std::max<std::int64_t>(r - 1, 0); c <= std::min(r + 1, n - 1); ++c) {
      whole.col.push_back(c);
      whole.value.push_back(entry(r, c));
      if (blocks.mine(r)) {
        mine.col.push_back(c);
        mine.value.push_back(entry(r, c));
      }
    }
    whole.row_ptr.push_back(static_cast<std::int64_t>(whole.col.size()));
    b_whole.push_back(1.0 + 0.3 * r);
    x_whole.push_back(0.25 + 0.01 * r * r);
    if (blocks.mine(r)) {
      mine.row_ptr.push_back(static_cast<std::int64_t>(mine.col.size()));
      b_mine.push_back(b_whole.back());
      x_mine.push_back(x_whole.back());
    }
  }
  const double expected = sph::relative_residual(whole, b_whole, x_whole);
  const double got = solver::detail::relative_residual_across(blocks, mine, b_mine, x_mine);
  EXPECT_GT(expected, 0.01);
  EXPECT_NEAR(got, expected, 1e-14 * expected);
}

TEST(IsphRanks, ParentsOnOtherRanksAreLinked) {
  // Each rank owns one wall particle (id 100 + rank, its row, an unknown on even ranks and a
  // Dirichlet particle at 7 + rank Pa on odd ones) and two fictitious particles: one whose
  // parent is the next rank's wall particle, not in this storage, and one whose parent no
  // rank holds (an orphan, as on one rank).
  const int me = rank(), next = (rank() + 1) % ranks();
  const RowBlocks blocks(MPI_COMM_WORLD, 1);
  const auto wall_position = [](int k) { return Vec3(0.1 * k, 0.2, -0.05 * k); };
  ParticleSet ps;
  ps.resize(3);
  ps.kind = {Kind::Wall, Kind::Fictitious, Kind::Fictitious};
  ps.id = {100u + static_cast<std::uint64_t>(me), 500u + static_cast<std::uint64_t>(me),
           600u + static_cast<std::uint64_t>(me)};
  ps.parent = {-1, 100 + next, 999};
  ps.position = {wall_position(me), Vec3(0.3, -0.1, 0.4 + me), Vec3(0, 0, 0)};
  sph::PpeSystem sys;
  sys.row_of = {blocks.first(), -1, -1};
  sys.role = {me % 2 == 0 ? sph::PpeRole::Unknown : sph::PpeRole::Dirichlet,
              sph::PpeRole::Derived, sph::PpeRole::Derived};
  sys.link.assign(3, sph::PpeLink{});
  const std::vector<std::uint8_t> ghost(3, 0);
  const std::vector<std::int64_t> parent(3, -1);  // neither parent is in the storage
  const std::vector<double> dirichlet{7.0 + me, 0.0, 0.0};
  const sph::PpeParams pp{1000, 1e-3, Vec3(0, 0, -9.81), false};
  const std::int64_t linked =
      solver::detail::link_remote_parents(MPI_COMM_WORLD, ps, ghost, parent, dirichlet, pp, sys);
  EXPECT_EQ(linked, 1);
  const sph::PpeLink& l = sys.link[1];
  EXPECT_EQ(l.row, next);  // one row per rank
  EXPECT_EQ(l.unknown, next % 2 == 0 ? 1 : 0);
  EXPECT_EQ(l.value, 7.0 + next);
  EXPECT_EQ(l.lift, pp.gravity.dot(ps.position[1] - wall_position(next)));
  EXPECT_EQ(sys.link[2].row, -1);  // the orphan
  EXPECT_EQ(sys.link[0].row, -1);  // walls have no link
}
