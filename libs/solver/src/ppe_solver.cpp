// The ISPH pressure Poisson solve through hypre: IJ matrix and vectors (HYPRE_PARCSR objects),
// BiCGSTAB, and one BoomerAMG V-cycle or Jacobi as preconditioner (ppe_solver.hpp).
#include "sphworks/solver/ppe_solver.hpp"

#include "sphworks/core/error.hpp"

#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <HYPRE_utilities.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace sphworks::solver {
namespace {

// BoomerAMG as a preconditioner: one V-cycle per application (MaxIter 1, Tol 0). Chosen by
// measuring BiCGSTAB iterations to 1e-8 (one rank, hypre 2.26) on the matrices of
// tests/unit/solver/test_ppe_solver.cpp: 7-point Poisson n^3, and an SPH matrix of eq. 23 on a
// jittered lattice (Wendland, h = 1.3 dr, ~72 entries a row, wall masses, Dirichlet top):
//
//                                       Poisson 16^3 / 32^3   SPH 16^3 / 32^3 (setup s, SPH 32^3)
//   PMIS, ext+i, PMax 4, 0.5, l1-GS        4 / 4                4 / 4   (0.25)   <- chosen
//   same with l1-Jacobi (18)               7 / 7                6 / 7   (0.26)
//   same with strong threshold 0.25        4 / 4                4 / 4   (0.31)
//   same with l1-symmetric GS (8)          3 / 3                3 / 3   (0.25-0.32; solve slower)
//   HMIS (10) instead of PMIS              4 / 5                4 / 4   (0.32)
//   Falgout (6) instead of PMIS            4 / 5                4 / 4   (0.62)
//   PMax 0 (no interpolation truncation)   4 / 4                4 / 4   (0.49)
//   classical interpolation (0), PMax 0    5 / 8                7 / 9
//
// - PMIS coarsening (8), ext+i interpolation (6) truncated to 4 entries a row: flat counts at
//   the lowest setup cost; classical interpolation with PMIS grows with n, Falgout and untruncated
//   interpolation double the setup on the 72-entry SPH rows.
// - strong threshold 0.5 (hypre's advice for 3-D): the same iterations as 0.25 with a smaller
//   hierarchy (setup 0.25 s against 0.31 s at 32^3).
// - l1-Gauss-Seidel, forward on the way down (13) and backward up (14): about half the
//   iterations of l1-Jacobi (18) for the same time per solve on one rank, so half the global
//   reductions on many; the symmetric sweep (8) saves one iteration but costs two sweeps a
//   level (its solves measured 30-50 % slower). Gauss-Seidel inside a rank, Jacobi across
//   ranks, l1-scaled so that it stays convergent whatever the rank count (on 2 and 3 ranks the
//   counts stayed 4-5). Coarsest level: hypre's default (Gaussian elimination). All of this
//   works for the nonsymmetric PPE (rows carry the neighbours' masses) and its negative
//   diagonal.
//
// Aggressive coarsening on the first level (hypre's multipass interpolation there) for dense
// rows: with the recommended Wendland alpha 2 a row has about 270 entries, and the first
// level's interpolation and Galerkin product dominated the setup. Measured on the SPHERIC dam
// break at the paper's spacing (144,000 rows, 2 ranks, steps 1-4, tolerance 1e-8):
//
//                                      setup s   solve s   BiCGSTAB iterations
//   as above                             1.60      1.08      6-7
//   + aggressive coarsening, 1 level     0.65      0.93      6-7      <- chosen
//   + aggressive coarsening, 2 levels    0.70      1.22      8-9
//   + 1 level, strong threshold 0.25     0.74      0.95      6-7
//   strong threshold 0.7 (no aggressive) 1.42      1.28      6-7
//   PMax 2 (no aggressive)               1.47      1.17      7-8
constexpr HYPRE_Int kCoarsenPmis = 8;
//
// On sparse rows it does not pay: the SPH matrix of the unit tests (72 entries a row) took 7
// iterations instead of 4 and a longer setup, the 7-point Poisson 7-8 instead of 4. So it is
// used when the rows hold more than kAggressiveAbove entries on average (alpha 2: ~270, the
// unit tests' alpha 1.3: ~72, the seed preset's cubic alpha 1: ~33).
constexpr HYPRE_Int kAggressiveLevels = 1;
constexpr double kAggressiveAbove = 150;
constexpr HYPRE_Int kInterpExtI = 6;
constexpr HYPRE_Int kPMaxElmts = 4;
constexpr double kStrongThreshold = 0.5;
constexpr HYPRE_Int kRelaxDown = 13;  // l1-Gauss-Seidel, forward
constexpr HYPRE_Int kRelaxUp = 14;    // l1-Gauss-Seidel, backward
constexpr HYPRE_Int kCycleDown = 1, kCycleUp = 2;

// Global row numbers are HYPRE_BigInt, a rank's nonzeros are counted in HYPRE_Int: both are
// 32-bit in Debian's hypre (HYPRE_BIGINT undefined in HYPRE_config.h).
constexpr std::int64_t kMaxHypreIndex = std::numeric_limits<HYPRE_BigInt>::max();
constexpr std::int64_t kMaxHypreLocal = std::numeric_limits<HYPRE_Int>::max();

// hypre keeps one error flag per process that every later call returns, so it is cleared
// before throwing (and after an accepted HYPRE_ERROR_CONV) to keep the next solve clean.
void check(HYPRE_Int code, const char* function) {
  if (code == 0) return;
  char described[256] = {};
  HYPRE_DescribeError(code, described);
  HYPRE_ClearAllErrors();
  throw Error(std::string("hypre: ") + function + " returned error code " + std::to_string(code) +
              " " + described);
}

// HYPRE_Init once per process (hypre 2.26 requires it before any object is created). Its
// handle is never finalised: it is a few bytes of host state, and HYPRE_Finalize would have to
// run after the last solver of any thread and before MPI_Finalize, which no library can know.
void init_hypre_once() {
  static std::once_flag once;
  std::call_once(once, [] { check(HYPRE_Init(), "HYPRE_Init"); });
}

// Every hypre object of one solve, destroyed in reverse order on every path (also on throw).
struct HypreObjects {
  HYPRE_IJMatrix A = nullptr;
  HYPRE_IJVector b = nullptr, x = nullptr;
  HYPRE_Solver bicgstab = nullptr, amg = nullptr;
  HypreObjects() = default;
  HypreObjects(const HypreObjects&) = delete;
  HypreObjects& operator=(const HypreObjects&) = delete;
  ~HypreObjects() {
    if (amg) HYPRE_BoomerAMGDestroy(amg);
    if (bicgstab) HYPRE_ParCSRBiCGSTABDestroy(bicgstab);
    if (x) HYPRE_IJVectorDestroy(x);
    if (b) HYPRE_IJVectorDestroy(b);
    if (A) HYPRE_IJMatrixDestroy(A);
    HYPRE_ClearAllErrors();
  }
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// What is wrong with this rank's block, or "" (checked before any hypre call so that a bad
// block is reported on every rank instead of hanging the others in a collective call).
std::string block_problem(const sph::CsrMatrix& A, std::span<const double> b,
                          std::span<const double> x, std::int64_t first_row,
                          std::int64_t total_rows) {
  const std::size_t n = A.rows();
  if (A.row_ptr.empty() && !(A.col.empty() && A.value.empty()))
    return "row_ptr is empty but the block has entries";
  if (!A.row_ptr.empty() && A.row_ptr.front() != 0) return "row_ptr[0] is not 0";
  for (std::size_t i = 0; i < n; ++i)
    if (A.row_ptr[i + 1] < A.row_ptr[i])
      return "row_ptr decreases at row " + std::to_string(A.row_begin + std::int64_t(i));
  const auto nnz = A.row_ptr.empty() ? std::int64_t{0} : A.row_ptr.back();
  if (nnz != std::int64_t(A.col.size()) || nnz != std::int64_t(A.value.size()))
    return "row_ptr's last offset (" + std::to_string(nnz) + "), col (" +
           std::to_string(A.col.size()) + ") and value (" + std::to_string(A.value.size()) +
           ") disagree";
  if (b.size() != n || x.size() != n)
    return "b has " + std::to_string(b.size()) + " and x " + std::to_string(x.size()) +
           " entries for " + std::to_string(n) + " rows";
  if (A.row_begin != first_row)
    return "row_begin is " + std::to_string(A.row_begin) +
           " but the blocks of the lower ranks end at " + std::to_string(first_row);
  if (total_rows != A.global_rows)
    return "global_rows is " + std::to_string(A.global_rows) + " but the ranks' blocks hold " +
           std::to_string(total_rows) + " rows";
  for (std::size_t k = 0; k < A.col.size(); ++k)
    if (A.col[k] < 0 || A.col[k] >= A.global_rows)
      return "column " + std::to_string(A.col[k]) + " outside [0, " +
             std::to_string(A.global_rows) + ")";
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!std::all_of(A.value.begin(), A.value.end(), finite)) return "a matrix value is not finite";
  if (!std::all_of(b.begin(), b.end(), finite)) return "a right-hand side value is not finite";
  if (!std::all_of(x.begin(), x.end(), finite)) return "an initial-guess value is not finite";
  return {};
}

// The block in hypre's form: per row the columns sorted with repeated columns added, and the
// counts inside (diag) and outside (offd) this rank's column range for preallocation. Kept from
// solve to solve (the PPE's matrix is hundreds of MB: fresh pages each step cost their
// clearing). Rows already strictly ascending (sph::ppe_entries writes them so) are passed with
// the block's own values; only the columns are narrowed to hypre's 32-bit numbers.
struct HypreRows {
  std::vector<HYPRE_BigInt> rows, cols;
  std::vector<HYPRE_Int> ncols, diag_sizes, offd_sizes;
  std::vector<double> values;
  const double* value_data = nullptr;  // values.data() or the block's own values
};

void to_hypre(const sph::CsrMatrix& A, HypreRows& h) {
  const std::size_t n = A.rows();
  const std::int64_t first = A.row_begin, last = A.row_begin + std::int64_t(n);
  h.rows.resize(n);
  h.ncols.resize(n);
  h.diag_sizes.resize(n);
  h.offd_sizes.resize(n);
  bool ascending = true;
  for (std::size_t i = 0; i < n && ascending; ++i)
    for (std::int64_t k = A.row_ptr[i] + 1; k < A.row_ptr[i + 1]; ++k)
      if (A.col[k] <= A.col[k - 1]) {
        ascending = false;
        break;
      }
  // The range was checked (0 <= col < global_rows <= kMaxHypreIndex): the casts are exact.
  if (ascending) {
    h.cols.resize(A.col.size());
    for (std::size_t k = 0; k < A.col.size(); ++k) h.cols[k] = static_cast<HYPRE_BigInt>(A.col[k]);
    for (std::size_t i = 0; i < n; ++i) {
      HYPRE_Int diag = 0;
      for (std::int64_t k = A.row_ptr[i]; k < A.row_ptr[i + 1]; ++k)
        diag += A.col[k] >= first && A.col[k] < last;
      h.rows[i] = static_cast<HYPRE_BigInt>(first + std::int64_t(i));
      h.ncols[i] = static_cast<HYPRE_Int>(A.row_ptr[i + 1] - A.row_ptr[i]);
      h.diag_sizes[i] = diag;
      h.offd_sizes[i] = h.ncols[i] - diag;
    }
    h.values.clear();
    h.value_data = A.value.data();
    return;
  }
  h.cols.clear();
  h.values.clear();
  std::vector<std::pair<std::int64_t, double>> row;
  for (std::size_t i = 0; i < n; ++i) {
    row.clear();
    for (std::int64_t k = A.row_ptr[i]; k < A.row_ptr[i + 1]; ++k)
      row.emplace_back(A.col[k], A.value[k]);
    std::sort(row.begin(), row.end(),
              [](const auto& p, const auto& q) { return p.first < q.first; });
    HYPRE_Int count = 0, diag = 0;
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (k > 0 && row[k].first == row[k - 1].first) {
        h.values.back() += row[k].second;
        continue;
      }
      h.cols.push_back(static_cast<HYPRE_BigInt>(row[k].first));
      h.values.push_back(row[k].second);
      ++count;
      if (row[k].first >= first && row[k].first < last) ++diag;
    }
    h.rows[i] = static_cast<HYPRE_BigInt>(first + std::int64_t(i));
    h.ncols[i] = count;
    h.diag_sizes[i] = diag;
    h.offd_sizes[i] = count - diag;
  }
  h.value_data = h.values.data();
}

void make_vector(MPI_Comm comm, HYPRE_BigInt lower, HYPRE_BigInt upper,
                 const std::vector<HYPRE_BigInt>& rows, std::span<const double> values,
                 HYPRE_IJVector& out) {
  check(HYPRE_IJVectorCreate(comm, lower, upper, &out), "HYPRE_IJVectorCreate");
  check(HYPRE_IJVectorSetObjectType(out, HYPRE_PARCSR), "HYPRE_IJVectorSetObjectType");
  check(HYPRE_IJVectorInitialize(out), "HYPRE_IJVectorInitialize");
  check(HYPRE_IJVectorSetValues(out, static_cast<HYPRE_Int>(rows.size()), rows.data(),
                                values.data()),
        "HYPRE_IJVectorSetValues");
  check(HYPRE_IJVectorAssemble(out), "HYPRE_IJVectorAssemble");
}

}  // namespace

struct PpeSolver::Work {
  HypreRows rows;
};

PpeSolver::PpeSolver(const PpeSolverSettings& settings, MPI_Comm comm)
    : settings_(settings), work_(std::make_unique<Work>()) {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (!initialised || finalised)
    throw Error("PpeSolver: MPI is not initialised (hold a solver::MpiSession in main)");
  if (!(settings.tolerance > 0 && settings.tolerance < 1))
    throw InputError("pressure solver: tolerance " + std::to_string(settings.tolerance) +
                     " outside (0, 1); give a relative residual such as 1e-8");
  if (settings.max_iterations < 1)
    throw InputError("pressure solver: max_iterations " + std::to_string(settings.max_iterations) +
                     " below 1; give e.g. 500");
  init_hypre_once();
  // A duplicate keeps hypre's messages apart from whatever else the caller sends on comm.
  if (MPI_Comm_dup(comm, &comm_) != MPI_SUCCESS)
    throw Error("PpeSolver: MPI_Comm_dup failed");
}

PpeSolver::~PpeSolver() {
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (!finalised && comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
}

PpeSolveReport PpeSolver::solve(const sph::CsrMatrix& A, std::span<const double> b,
                                std::span<double> x) {
  // Before anything is allocated or communicated: the whole matrix must fit 32-bit rows.
  if (A.global_rows > kMaxHypreIndex)
    throw InputError("pressure Poisson equation: " + std::to_string(A.global_rows) +
                     " unknowns (fluid and wall particles) exceed the 2147483647 rows of "
                     "Debian's hypre, which uses 32-bit global row numbers; use a coarser dr, "
                     "or a hypre built with --enable-bigint");
  const auto t_setup = std::chrono::steady_clock::now();

  // Consistency of the blocks over the ranks, decided together so that all ranks throw alike.
  long long rows = static_cast<long long>(A.rows()), first = 0, total = 0;
  int rank = 0;
  MPI_Comm_rank(comm_, &rank);
  MPI_Exscan(&rows, &first, 1, MPI_LONG_LONG, MPI_SUM, comm_);
  if (rank == 0) first = 0;  // MPI_Exscan leaves rank 0's result undefined
  MPI_Allreduce(&rows, &total, 1, MPI_LONG_LONG, MPI_SUM, comm_);
  std::string problem = block_problem(A, b, x, first, total);
  const auto nnz = static_cast<std::int64_t>(A.value.size());
  const bool too_many_nonzeros = problem.empty() && nnz > kMaxHypreLocal;
  int local_bad = problem.empty() ? (too_many_nonzeros ? 1 : 0) : 2, bad = 0;
  MPI_Allreduce(&local_bad, &bad, 1, MPI_INT, MPI_MAX, comm_);
  if (bad == 1)
    throw InputError("pressure Poisson equation: a rank holds more than 2147483647 nonzeros, "
                     "beyond Debian's hypre, which uses 32-bit numbers; run on more ranks, use "
                     "a coarser dr, or a hypre built with --enable-bigint");
  if (bad == 2)
    throw Error("PpeSolver::solve: invalid matrix block on " +
                (problem.empty() ? std::string("another rank") : "rank " + std::to_string(rank) +
                                                                     ": " + problem));

  // ||b||^2 and the nonzeros over all ranks, in one reduction.
  double sums[2] = {0, static_cast<double>(nnz)};
  for (double v : b) sums[0] += v * v;
  MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, comm_);
  const double bb = sums[0], nonzeros = sums[1];
  PpeSolveReport report;
  if (bb == 0) {  // A x = 0 has the solution x = 0 (A regular); hypre would measure against r0
    std::fill(x.begin(), x.end(), 0.0);
    report.converged = true;
    report.setup_seconds = seconds_since(t_setup);
    return report;
  }

  HypreRows& h = work_->rows;
  to_hypre(A, h);
  const auto lower = static_cast<HYPRE_BigInt>(A.row_begin);
  const auto upper = static_cast<HYPRE_BigInt>(A.row_begin + std::int64_t(A.rows()) - 1);
  const auto local_rows = static_cast<HYPRE_Int>(A.rows());
  HypreObjects o;
  check(HYPRE_IJMatrixCreate(comm_, lower, upper, lower, upper, &o.A), "HYPRE_IJMatrixCreate");
  check(HYPRE_IJMatrixSetObjectType(o.A, HYPRE_PARCSR), "HYPRE_IJMatrixSetObjectType");
  check(HYPRE_IJMatrixSetDiagOffdSizes(o.A, h.diag_sizes.data(), h.offd_sizes.data()),
        "HYPRE_IJMatrixSetDiagOffdSizes");
  check(HYPRE_IJMatrixInitialize(o.A), "HYPRE_IJMatrixInitialize");
  check(HYPRE_IJMatrixSetValues(o.A, local_rows, h.ncols.data(), h.rows.data(), h.cols.data(),
                                h.value_data),
        "HYPRE_IJMatrixSetValues");
  check(HYPRE_IJMatrixAssemble(o.A), "HYPRE_IJMatrixAssemble");
  make_vector(comm_, lower, upper, h.rows, b, o.b);
  make_vector(comm_, lower, upper, h.rows, x, o.x);
  HYPRE_ParCSRMatrix par_A = nullptr;
  HYPRE_ParVector par_b = nullptr, par_x = nullptr;
  check(HYPRE_IJMatrixGetObject(o.A, reinterpret_cast<void**>(&par_A)), "HYPRE_IJMatrixGetObject");
  check(HYPRE_IJVectorGetObject(o.b, reinterpret_cast<void**>(&par_b)), "HYPRE_IJVectorGetObject");
  check(HYPRE_IJVectorGetObject(o.x, reinterpret_cast<void**>(&par_x)), "HYPRE_IJVectorGetObject");

  check(HYPRE_ParCSRBiCGSTABCreate(comm_, &o.bicgstab), "HYPRE_ParCSRBiCGSTABCreate");
  check(HYPRE_ParCSRBiCGSTABSetTol(o.bicgstab, settings_.tolerance), "HYPRE_ParCSRBiCGSTABSetTol");
  check(HYPRE_ParCSRBiCGSTABSetAbsoluteTol(o.bicgstab, 0.0), "HYPRE_ParCSRBiCGSTABSetAbsoluteTol");
  check(HYPRE_ParCSRBiCGSTABSetStopCrit(o.bicgstab, 0), "HYPRE_ParCSRBiCGSTABSetStopCrit");
  check(HYPRE_ParCSRBiCGSTABSetMaxIter(o.bicgstab, settings_.max_iterations),
        "HYPRE_ParCSRBiCGSTABSetMaxIter");
  check(HYPRE_ParCSRBiCGSTABSetPrintLevel(o.bicgstab, 0), "HYPRE_ParCSRBiCGSTABSetPrintLevel");
  check(HYPRE_ParCSRBiCGSTABSetLogging(o.bicgstab, 0), "HYPRE_ParCSRBiCGSTABSetLogging");
  if (settings_.preconditioner == PpePreconditioner::BoomerAmg) {
    check(HYPRE_BoomerAMGCreate(&o.amg), "HYPRE_BoomerAMGCreate");
    check(HYPRE_BoomerAMGSetPrintLevel(o.amg, 0), "HYPRE_BoomerAMGSetPrintLevel");
    check(HYPRE_BoomerAMGSetMaxIter(o.amg, 1), "HYPRE_BoomerAMGSetMaxIter");
    check(HYPRE_BoomerAMGSetTol(o.amg, 0.0), "HYPRE_BoomerAMGSetTol");
    check(HYPRE_BoomerAMGSetCoarsenType(o.amg, kCoarsenPmis), "HYPRE_BoomerAMGSetCoarsenType");
    check(HYPRE_BoomerAMGSetInterpType(o.amg, kInterpExtI), "HYPRE_BoomerAMGSetInterpType");
    check(HYPRE_BoomerAMGSetPMaxElmts(o.amg, kPMaxElmts), "HYPRE_BoomerAMGSetPMaxElmts");
    check(HYPRE_BoomerAMGSetStrongThreshold(o.amg, kStrongThreshold),
          "HYPRE_BoomerAMGSetStrongThreshold");
    check(HYPRE_BoomerAMGSetCycleRelaxType(o.amg, kRelaxDown, kCycleDown),
          "HYPRE_BoomerAMGSetCycleRelaxType");
    check(HYPRE_BoomerAMGSetCycleRelaxType(o.amg, kRelaxUp, kCycleUp),
          "HYPRE_BoomerAMGSetCycleRelaxType");
    if (nonzeros > kAggressiveAbove * static_cast<double>(A.global_rows))
      check(HYPRE_BoomerAMGSetAggNumLevels(o.amg, kAggressiveLevels),
            "HYPRE_BoomerAMGSetAggNumLevels");
    check(HYPRE_ParCSRBiCGSTABSetPrecond(o.bicgstab, HYPRE_BoomerAMGSolve, HYPRE_BoomerAMGSetup,
                                         o.amg),
          "HYPRE_ParCSRBiCGSTABSetPrecond");
  } else {
    check(HYPRE_ParCSRBiCGSTABSetPrecond(o.bicgstab, HYPRE_ParCSRDiagScale,
                                         HYPRE_ParCSRDiagScaleSetup, nullptr),
          "HYPRE_ParCSRBiCGSTABSetPrecond");
  }
  check(HYPRE_ParCSRBiCGSTABSetup(o.bicgstab, par_A, par_b, par_x), "HYPRE_ParCSRBiCGSTABSetup");
  report.setup_seconds = seconds_since(t_setup);

  const auto t_solve = std::chrono::steady_clock::now();
  HYPRE_Int code = HYPRE_ParCSRBiCGSTABSolve(o.bicgstab, par_A, par_b, par_x);
  // Reaching max_iterations is a result, not an error (the report says converged = false).
  if (code & HYPRE_ERROR_CONV) {
    code &= ~HYPRE_ERROR_CONV;
    HYPRE_ClearAllErrors();
  }
  // What remains is a real failure; for BiCGSTAB with finite input (checked above) it is a
  // breakdown: an inner product became exactly zero.
  check(code, "HYPRE_ParCSRBiCGSTABSolve");
  report.solve_seconds = seconds_since(t_solve);

  HYPRE_Int iterations = 0;
  double relative = 0;
  check(HYPRE_ParCSRBiCGSTABGetNumIterations(o.bicgstab, &iterations),
        "HYPRE_ParCSRBiCGSTABGetNumIterations");
  check(HYPRE_ParCSRBiCGSTABGetFinalRelativeResidualNorm(o.bicgstab, &relative),
        "HYPRE_ParCSRBiCGSTABGetFinalRelativeResidualNorm");
  check(HYPRE_IJVectorGetValues(o.x, local_rows, h.rows.data(), x.data()),
        "HYPRE_IJVectorGetValues");
  report.iterations = iterations;
  report.relative_residual = relative;
  report.converged = relative <= settings_.tolerance;
  return report;
}

}  // namespace sphworks::solver
