// The ISPH pressure Poisson solve through hypre (solver/ppe_solver.hpp) and the MPI session
// (solver/mpi_session.hpp). Every test builds the whole matrix on every rank and hands the
// solver this rank's block of rows, so the file runs as it is under mpiexec -n 1, 2, 4; the
// solution is gathered and checked with sph::relative_residual, computed in plain loops
// independently of hypre.
#include "sphworks/core/error.hpp"
#include "sphworks/solver/mpi_session.hpp"
#include "sphworks/solver/ppe_solver.hpp"
#include "sphworks/sph/csr_matrix.hpp"

#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace {

using sphworks::Error;
using sphworks::InputError;
using sphworks::sph::CsrMatrix;
using sphworks::solver::MpiSession;
using sphworks::solver::PpePreconditioner;
using sphworks::solver::PpeSolver;
using sphworks::solver::PpeSolverSettings;
using sphworks::solver::PpeSolveReport;

// MPI for the whole test program, so that gtest_main's main still works.
class MpiEnvironment : public testing::Environment {
 public:
  void SetUp() override { session_ = std::make_unique<MpiSession>(); }
  void TearDown() override { session_.reset(); }

 private:
  std::unique_ptr<MpiSession> session_;
};
[[maybe_unused]] testing::Environment* const kMpiEnvironment =
    testing::AddGlobalTestEnvironment(new MpiEnvironment);

int world_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
int world_size() {
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

// Rows of a whole matrix as a map per row (column -> value), then compressed.
using Rows = std::vector<std::map<std::int64_t, double>>;

CsrMatrix compress(const Rows& rows) {
  CsrMatrix A;
  A.clear();
  A.global_rows = static_cast<std::int64_t>(rows.size());
  for (const auto& row : rows) {
    for (const auto& [c, v] : row) {
      A.col.push_back(c);
      A.value.push_back(v);
    }
    A.row_ptr.push_back(static_cast<std::int64_t>(A.col.size()));
  }
  return A;
}

std::int64_t grid_index(int n, int i, int j, int k) {
  return i + std::int64_t(n) * (j + std::int64_t(n) * k);
}

// 3-D 7-point Laplacian on n^3 interior nodes, Dirichlet boundary eliminated: 6 on the
// diagonal, -1 to each neighbour inside the grid. Symmetric positive definite, condition
// number 4 (n+1)^2 / pi^2 (< 450 at n = 32).
Rows poisson7(int n) {
  Rows rows(std::size_t(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        auto& row = rows[grid_index(n, i, j, k)];
        row[grid_index(n, i, j, k)] = 6;
        if (i > 0) row[grid_index(n, i - 1, j, k)] = -1;
        if (i < n - 1) row[grid_index(n, i + 1, j, k)] = -1;
        if (j > 0) row[grid_index(n, i, j - 1, k)] = -1;
        if (j < n - 1) row[grid_index(n, i, j + 1, k)] = -1;
        if (k > 0) row[grid_index(n, i, j, k - 1)] = -1;
        if (k < n - 1) row[grid_index(n, i, j, k + 1)] = -1;
      }
  return rows;
}

// The PPE's traits on the 7-point operator: the sign of eq. 23 (negative diagonal), every row
// multiplied by its own factor in [0.5, 2] (rows carry the neighbours' masses and densities),
// and the top layer k = n - 1 as Dirichlet unknowns (identity rows, the free surface) that the
// rows below still reference. Nonsymmetric.
Rows scaled_with_dirichlet_top(int n, unsigned seed) {
  Rows rows = poisson7(n);
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> factor(0.5, 2.0);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const auto a = grid_index(n, i, j, k);
        const double f = factor(gen);
        if (k == n - 1) {
          rows[a] = {{a, 1.0}};
        } else {
          for (auto& [c, v] : rows[a]) v *= -f;
        }
      }
  return rows;
}

// An SPH pressure Poisson matrix (eq. 23) on a jittered lattice: n^3 particles at
// (i + 1/2 + e) dr with |e| <= 0.1 per axis, Wendland C2 kernel, h = 1.3 dr (support 2.6 dr,
// ~70 neighbours), row a: sum_b m_b (p_a - p_b) F_ab with F_ab = r dW/dr / (r^2 + 0.01 h^2) < 0;
// the two bottom layers have m = 0.6 (wall particles with a smaller sampled volume), which makes
// the matrix nonsymmetric; the top layer is Dirichlet (p = 0 rows, identity).
Rows sph_like(int n, unsigned seed) {
  const double h = 1.3, support = 2 * h, eta2 = 0.01 * h * h;
  const double alpha = 21.0 / (16.0 * std::numbers::pi * h * h * h);
  const std::size_t count = std::size_t(n) * n * n;
  std::vector<double> px(count), py(count), pz(count), mass(count);
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> jitter(-0.1, 0.1);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const auto a = grid_index(n, i, j, k);
        px[a] = i + 0.5 + jitter(gen);
        py[a] = j + 0.5 + jitter(gen);
        pz[a] = k + 0.5 + jitter(gen);
        mass[a] = k < 2 ? 0.6 : 1.0;
      }
  Rows rows(count);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const auto a = grid_index(n, i, j, k);
        if (k == n - 1) {
          rows[a] = {{a, 1.0}};
          continue;
        }
        double diag = 0;
        // |offset| = 3 is at least 2.8 dr away: outside the support.
        for (int dk = -2; dk <= 2; ++dk)
          for (int dj = -2; dj <= 2; ++dj)
            for (int di = -2; di <= 2; ++di) {
              const int ib = i + di, jb = j + dj, kb = k + dk;
              if (ib < 0 || jb < 0 || kb < 0 || ib >= n || jb >= n || kb >= n) continue;
              const auto b = grid_index(n, ib, jb, kb);
              if (b == a) continue;
              const double dx = px[a] - px[b], dy = py[a] - py[b], dz = pz[a] - pz[b];
              const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
              if (r >= support) continue;
              const double q = r / h, t = 1 - q / 2;
              const double dwdr = -5 * q * alpha * t * t * t / h;
              const double c = mass[b] * r * dwdr / (r * r + eta2);
              rows[a][b] = -c;
              diag += c;
            }
        rows[a][a] = diag;
      }
  return rows;
}

bool is_symmetric(const Rows& rows) {
  for (std::size_t a = 0; a < rows.size(); ++a)
    for (const auto& [b, v] : rows[a]) {
      const auto it = rows[b].find(std::int64_t(a));
      if (it == rows[b].end() || it->second != v) return false;
    }
  return true;
}

std::vector<double> random_vector(std::size_t n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(n);
  for (auto& x : v) x = u(gen);
  return v;
}

std::vector<double> times(const CsrMatrix& A, const std::vector<double>& x) {
  std::vector<double> y(A.rows());
  sphworks::sph::multiply(A, x, y);
  return y;
}

double relative_difference(const std::vector<double>& x, const std::vector<double>& y) {
  double d = 0, s = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    d += (x[i] - y[i]) * (x[i] - y[i]);
    s += y[i] * y[i];
  }
  return std::sqrt(d / s);
}

// This rank's rows of a whole matrix: [N r / size, N (r + 1) / size).
std::int64_t block_begin(std::int64_t n, int r) { return n * r / world_size(); }

CsrMatrix block_of(const CsrMatrix& full, int r) {
  const std::int64_t begin = block_begin(full.global_rows, r);
  const std::int64_t end = block_begin(full.global_rows, r + 1);
  CsrMatrix A;
  A.clear();
  A.row_begin = begin;
  A.global_rows = full.global_rows;
  for (std::int64_t i = begin; i < end; ++i) {
    for (std::int64_t k = full.row_ptr[i]; k < full.row_ptr[i + 1]; ++k) {
      A.col.push_back(full.col[k]);
      A.value.push_back(full.value[k]);
    }
    A.row_ptr.push_back(static_cast<std::int64_t>(A.col.size()));
  }
  return A;
}

struct Outcome {
  PpeSolveReport report;
  std::vector<double> x;  ///< the whole solution, gathered from every rank
};

// Solves the whole system through this rank's block; x0 is the whole initial guess.
Outcome solve(PpeSolver& solver, const CsrMatrix& full, const std::vector<double>& b,
              const std::vector<double>& x0) {
  const int r = world_rank(), size = world_size();
  const CsrMatrix A = block_of(full, r);
  const auto begin = static_cast<std::size_t>(A.row_begin);
  std::vector<double> b_local(b.begin() + begin, b.begin() + begin + A.rows());
  std::vector<double> x_local(x0.begin() + begin, x0.begin() + begin + A.rows());
  Outcome out;
  out.report = solver.solve(A, b_local, x_local);
  std::vector<int> counts(size), offsets(size);
  for (int q = 0; q < size; ++q) {
    offsets[q] = static_cast<int>(block_begin(full.global_rows, q));
    counts[q] = static_cast<int>(block_begin(full.global_rows, q + 1)) - offsets[q];
  }
  out.x.resize(x0.size());
  MPI_Allgatherv(x_local.data(), static_cast<int>(x_local.size()), MPI_DOUBLE, out.x.data(),
                 counts.data(), offsets.data(), MPI_DOUBLE, MPI_COMM_WORLD);
  return out;
}

PpeSolverSettings settings(PpePreconditioner p, double tolerance = 1e-8, int max_iterations = 500) {
  PpeSolverSettings s;
  s.preconditioner = p;
  s.tolerance = tolerance;
  s.max_iterations = max_iterations;
  return s;
}

// (a) the returned x meets the tolerance by an independent residual, and is close to x*:
// ||x - x*|| / ||x*|| <= cond(A) * tolerance, cond < 450 for n <= 32.
TEST(PpeSolver, SolvesPoisson7PointToTolerance) {
  for (const int n : {16, 32}) {
    const CsrMatrix A = compress(poisson7(n));
    const auto x_star = random_vector(A.rows(), 1);
    const auto b = times(A, x_star);
    for (const double tol : {1e-8, 1e-12}) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", tolerance " + std::to_string(tol));
      PpeSolver solver(settings(PpePreconditioner::BoomerAmg, tol));
      const Outcome o = solve(solver, A, b, std::vector<double>(A.rows(), 0.0));
      EXPECT_TRUE(o.report.converged);
      EXPECT_LE(o.report.relative_residual, tol);
      EXPECT_GT(o.report.iterations, 0);
      EXPECT_LE(sphworks::sph::relative_residual(A, b, o.x), tol);
      EXPECT_LE(relative_difference(o.x, x_star), 450 * tol);
      EXPECT_GT(o.report.setup_seconds, 0);
      EXPECT_GT(o.report.solve_seconds, 0);
    }
  }
}

// (b) one BoomerAMG V-cycle keeps BiCGSTAB's iterations nearly flat from 16^3 to 32^3 unknowns;
// Jacobi needs many more, and more as the grid is refined. The same solver object serves
// matrices of different sizes (as the SPH sparsity changes every step).
TEST(PpeSolver, BoomerAmgIterationsStayFlatJacobiGrows) {
  PpeSolver amg(settings(PpePreconditioner::BoomerAmg));
  PpeSolver jacobi(settings(PpePreconditioner::Jacobi));
  std::map<int, int> amg_its, jacobi_its;
  for (const int n : {16, 32}) {
    const CsrMatrix A = compress(poisson7(n));
    const auto b = times(A, random_vector(A.rows(), 2));
    const std::vector<double> zero(A.rows(), 0.0);
    const Outcome a = solve(amg, A, b, zero);
    const Outcome j = solve(jacobi, A, b, zero);
    ASSERT_TRUE(a.report.converged);
    ASSERT_TRUE(j.report.converged);
    EXPECT_LE(sphworks::sph::relative_residual(A, b, a.x), 1e-8);
    EXPECT_LE(sphworks::sph::relative_residual(A, b, j.x), 1e-8);
    amg_its[n] = a.report.iterations;
    jacobi_its[n] = j.report.iterations;
    if (world_rank() == 0)
      std::cout << "7-point Poisson n = " << n << " (" << A.rows()
                << " unknowns): BiCGSTAB iterations to 1e-8, BoomerAMG " << amg_its[n]
                << " (setup " << a.report.setup_seconds << " s, solve " << a.report.solve_seconds
                << " s), Jacobi " << jacobi_its[n] << " (solve " << j.report.solve_seconds
                << " s)\n";
  }
  EXPECT_LE(amg_its[16], 20);
  EXPECT_LE(amg_its[32], 20);
  EXPECT_LE(double(amg_its[32]) / amg_its[16], 1.5);
  EXPECT_GE(jacobi_its[16], 2 * amg_its[16]);
  EXPECT_GE(jacobi_its[32], 2 * amg_its[32]);
  EXPECT_GT(jacobi_its[32], jacobi_its[16]);
}

// (c) the PPE's traits: negative diagonal, rows scaled by [0.5, 2], Dirichlet identity rows.
TEST(PpeSolver, ConvergesOnNonsymmetricScaledRowsWithDirichletRows) {
  const int n = 16;
  const Rows rows = scaled_with_dirichlet_top(n, 3);
  ASSERT_FALSE(is_symmetric(rows));
  const CsrMatrix A = compress(rows);
  const auto x_star = random_vector(A.rows(), 4);
  const auto b = times(A, x_star);
  for (const auto p : {PpePreconditioner::BoomerAmg, PpePreconditioner::Jacobi}) {
    const std::string name = p == PpePreconditioner::BoomerAmg ? "BoomerAMG" : "Jacobi";
    SCOPED_TRACE(name);
    PpeSolver solver(settings(p, 1e-10));
    const Outcome o = solve(solver, A, b, std::vector<double>(A.rows(), 0.0));
    EXPECT_TRUE(o.report.converged);
    EXPECT_LE(sphworks::sph::relative_residual(A, b, o.x), 1e-10);
    EXPECT_LE(relative_difference(o.x, x_star), 1e-6);
    if (world_rank() == 0)
      std::cout << "scaled 7-point with Dirichlet top, n = " << n << ": " << name << " "
                << o.report.iterations << " iterations\n";
  }
}

// (c) an SPH matrix of eq. 23 (jittered lattice, ~70 neighbours, wall masses, Dirichlet top):
// BoomerAMG converges in few iterations that grow little from 16^3 to 32^3 particles.
TEST(PpeSolver, ConvergesOnSphLikeMatrix) {
  PpeSolver solver(settings(PpePreconditioner::BoomerAmg));
  std::map<int, int> its;
  for (const int n : {16, 32}) {
    const Rows rows = sph_like(n, 5);
    ASSERT_FALSE(is_symmetric(rows));
    const CsrMatrix A = compress(rows);
    const auto b = times(A, random_vector(A.rows(), 6));
    const Outcome o = solve(solver, A, b, std::vector<double>(A.rows(), 0.0));
    EXPECT_TRUE(o.report.converged);
    EXPECT_LE(sphworks::sph::relative_residual(A, b, o.x), 1e-8);
    its[n] = o.report.iterations;
    if (world_rank() == 0)
      std::cout << "SPH-like PPE n = " << n << " (" << A.rows() << " unknowns, "
                << A.nonzeros() << " nonzeros): BoomerAMG " << its[n] << " iterations (setup "
                << o.report.setup_seconds << " s, solve " << o.report.solve_seconds << " s)\n";
  }
  EXPECT_LE(its[32], 25);
  EXPECT_LE(double(its[32]) / its[16], 1.6);
}

// (d) an iteration limit that is reached is a report, not an exception.
TEST(PpeSolver, ReportsNotConvergedAtIterationLimit) {
  const CsrMatrix A = compress(poisson7(16));
  const auto b = times(A, random_vector(A.rows(), 7));
  PpeSolver solver(settings(PpePreconditioner::BoomerAmg, 1e-14, 2));
  Outcome o;
  ASSERT_NO_THROW(o = solve(solver, A, b, std::vector<double>(A.rows(), 0.0)));
  EXPECT_FALSE(o.report.converged);
  EXPECT_EQ(o.report.iterations, 2);
  EXPECT_GT(o.report.relative_residual, 1e-14);
  // The two iterations still improved on x0 = 0 (residual 1), and x holds their result.
  EXPECT_LT(sphworks::sph::relative_residual(A, b, o.x), 0.5);
  // hypre's error flag was cleared: the next solve on the same process converges cleanly.
  PpeSolver next(settings(PpePreconditioner::BoomerAmg));
  EXPECT_TRUE(solve(next, A, b, std::vector<double>(A.rows(), 0.0)).report.converged);
}

// (e) b = 0: x = 0 whatever the initial guess, converged, no iteration.
TEST(PpeSolver, ZeroRightHandSideGivesZero) {
  const CsrMatrix A = compress(poisson7(8));
  PpeSolver solver(settings(PpePreconditioner::BoomerAmg));
  const Outcome o = solve(solver, A, std::vector<double>(A.rows(), 0.0),
                          std::vector<double>(A.rows(), 3.0));
  EXPECT_TRUE(o.report.converged);
  EXPECT_EQ(o.report.iterations, 0);
  EXPECT_EQ(o.report.relative_residual, 0);
  for (const double v : o.x) ASSERT_EQ(v, 0);
}

// (f) more rows than hypre's 32-bit global row numbers: a one-line InputError with the count
// and the fix, before anything is allocated; one row fewer is not refused for its size.
TEST(PpeSolver, RejectsRowCountBeyond32Bit) {
  PpeSolver solver(settings(PpePreconditioner::BoomerAmg));
  CsrMatrix A;
  A.clear();
  A.global_rows = std::int64_t{1} << 31;
  std::vector<double> none;
  try {
    solver.solve(A, none, none);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("32-bit"), std::string::npos) << what;
    EXPECT_NE(what.find("2147483648"), std::string::npos) << what;
    EXPECT_NE(what.find("coarser dr"), std::string::npos) << what;
    EXPECT_NE(what.find("--enable-bigint"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  // 2^31 - 1 rows fit: this (empty) block is refused as inconsistent, not as too large.
  A.global_rows = (std::int64_t{1} << 31) - 1;
  try {
    solver.solve(A, none, none);
    FAIL() << "no Error";
  } catch (const InputError& e) {
    FAIL() << "refused as too large: " << e.what();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("global_rows"), std::string::npos) << e.what();
  }
}

// (g) the initial guess is used: starting from the solution needs no iteration.
TEST(PpeSolver, UsesInitialGuess) {
  const CsrMatrix A = compress(sph_like(12, 8));
  const auto x_star = random_vector(A.rows(), 9);
  const auto b = times(A, x_star);
  PpeSolver solver(settings(PpePreconditioner::BoomerAmg));
  const Outcome cold = solve(solver, A, b, std::vector<double>(A.rows(), 0.0));
  const Outcome warm = solve(solver, A, b, x_star);
  EXPECT_TRUE(warm.report.converged);
  EXPECT_LE(warm.report.iterations, 1);
  EXPECT_GT(cold.report.iterations, warm.report.iterations);
  EXPECT_LE(relative_difference(warm.x, x_star), 1e-12);
  if (world_rank() == 0)
    std::cout << "from x = 0: " << cold.report.iterations << " iterations, from x*: "
              << warm.report.iterations << "\n";
}

// Repeated (row, column) entries are added, as sph::multiply adds them.
TEST(PpeSolver, AddsRepeatedEntries) {
  const CsrMatrix A = compress(poisson7(8));
  CsrMatrix split;  // every diagonal 6 given as 2 + 4, the 2 first, the 4 at the row's end
  split.clear();
  split.global_rows = A.global_rows;
  for (std::size_t i = 0; i < A.rows(); ++i) {
    split.col.push_back(std::int64_t(i));
    split.value.push_back(2.0);
    for (std::int64_t k = A.row_ptr[i]; k < A.row_ptr[i + 1]; ++k) {
      split.col.push_back(A.col[k]);
      split.value.push_back(A.col[k] == std::int64_t(i) ? 4.0 : A.value[k]);
    }
    split.row_ptr.push_back(std::int64_t(split.col.size()));
  }
  const auto x_star = random_vector(A.rows(), 10);
  const auto b = times(A, x_star);
  ASSERT_LE(sphworks::sph::relative_residual(split, b, x_star), 1e-15);
  PpeSolver solver(settings(PpePreconditioner::Jacobi, 1e-12));
  const Outcome o = solve(solver, split, b, std::vector<double>(A.rows(), 0.0));
  EXPECT_TRUE(o.report.converged);
  EXPECT_LE(sphworks::sph::relative_residual(A, b, o.x), 1e-12);
}

// A 2 x 2 nonsymmetric system with a known exact solution; under mpiexec with 3 or more ranks
// some ranks hold no row at all (an empty block still takes part in the collective solve).
TEST(PpeSolver, SolvesTinySystemWithEmptyBlocks) {
  const CsrMatrix A = compress({{{0, 4.0}, {1, 1.0}}, {{0, 2.0}, {1, 3.0}}});
  const std::vector<double> x_star = {1.0, -2.0};
  const auto b = times(A, x_star);  // (2, -4)
  for (const auto p : {PpePreconditioner::BoomerAmg, PpePreconditioner::Jacobi}) {
    PpeSolver solver(settings(p, 1e-12));
    const Outcome o = solve(solver, A, b, {0.0, 0.0});
    EXPECT_TRUE(o.report.converged);
    EXPECT_NEAR(o.x[0], 1.0, 1e-11);
    EXPECT_NEAR(o.x[1], -2.0, 1e-11);
  }
}

// A block that does not fit its vectors or the matrix's size is a programming error.
TEST(PpeSolver, RejectsInconsistentBlock) {
  const CsrMatrix full = compress(poisson7(4));
  const CsrMatrix A = block_of(full, world_rank());
  PpeSolver solver(settings(PpePreconditioner::BoomerAmg));
  std::vector<double> b(A.rows(), 1.0), x(A.rows(), 0.0), short_x(A.rows() + 1, 0.0);
  EXPECT_THROW(solver.solve(A, b, short_x), Error);
  CsrMatrix bad_column = A;
  if (!bad_column.col.empty()) bad_column.col.back() = full.global_rows;
  try {
    solver.solve(bad_column, b, x);
    FAIL() << "no Error";
  } catch (const InputError& e) {
    FAIL() << "an InputError: " << e.what();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("column"), std::string::npos) << e.what();
  }
  std::vector<double> nan_b = b;
  if (!nan_b.empty()) nan_b[0] = std::nan("");
  EXPECT_THROW(solver.solve(A, nan_b, x), Error);
  // The solver is still usable after the refusals.
  EXPECT_TRUE(solver.solve(A, b, x).converged);
}

TEST(PpeSolver, RejectsBadSettings) {
  EXPECT_THROW(PpeSolver(settings(PpePreconditioner::BoomerAmg, 0.0)), InputError);
  EXPECT_THROW(PpeSolver(settings(PpePreconditioner::BoomerAmg, 1.5)), InputError);
  EXPECT_THROW(PpeSolver(settings(PpePreconditioner::Jacobi, 1e-8, 0)), InputError);
}

// A session inside a running MPI neither initialises nor finalises it.
TEST(MpiSession, NestedSessionLeavesMpiRunning) {
  {
    MpiSession inner;
    EXPECT_FALSE(inner.owns_mpi());
    EXPECT_EQ(inner.rank(), world_rank());
    EXPECT_EQ(inner.size(), world_size());
    EXPECT_GE(inner.rank(), 0);
    EXPECT_LT(inner.rank(), inner.size());
  }
  int finalised = 1;
  MPI_Finalized(&finalised);
  EXPECT_EQ(finalised, 0);
}

}  // namespace
