#pragma once
// The linear solver of the ISPH pressure Poisson equation (design §5 ISPH, step 2): hypre's
// BiCGSTAB (the paper's solver) on a ParCSR matrix distributed by rows over the ranks of a
// communicator, preconditioned by one BoomerAMG V-cycle (default: the iteration count stays
// nearly flat as the particle count grows) or by Jacobi (diagonal scaling).
//
// Each rank passes its block of rows as an sph::CsrMatrix (sph/csr_matrix.hpp): rows
// [row_begin, row_begin + rows()) of global_rows, the blocks of the ranks in rank order and
// contiguous, columns global. Entries repeated within a row are added (as sph::multiply does).
// Matrix, vectors and preconditioner are rebuilt on every solve, because the sparsity changes
// every SPH step (only the storage of hypre's input form is kept). BoomerAMG coarsens
// aggressively on its first level when the rows average more than 150 entries (ppe_solver.cpp).
//
// Convergence: BiCGSTAB stops when ||b - A x||_2 <= tolerance ||b||_2 (hypre confirms it on the
// true residual, not only the recursive one) or after max_iterations. The caller logs the report
// and stops the run when converged is false; this class prints nothing (hypre's print level 0).
//
// hypre limits: Debian's hypre is built with 32-bit global row numbers (HYPRE_BigInt = int), so
// global_rows and each rank's nonzeros must stay below 2^31.
#include "sphworks/sph/csr_matrix.hpp"

#include <mpi.h>

#include <memory>
#include <span>

namespace sphworks::solver {

enum class PpePreconditioner { BoomerAmg, Jacobi };

struct PpeSolverSettings {
  double tolerance = 1e-8;   ///< relative residual ||b - A x|| / ||b|| at which BiCGSTAB stops
  int max_iterations = 500;  ///< BiCGSTAB iterations (each: two products with A, two
                             ///< preconditioner applications)
  PpePreconditioner preconditioner = PpePreconditioner::BoomerAmg;
};

struct PpeSolveReport {
  int iterations = 0;
  double relative_residual = 0;  ///< hypre's final relative residual norm ||b - A x|| / ||b||
  bool converged = false;        ///< relative_residual <= tolerance (b = 0: x = 0, converged)
  double setup_seconds = 0;      ///< matrix and vector build + preconditioner setup
  double solve_seconds = 0;      ///< BiCGSTAB iterations
};

class PpeSolver {
 public:
  /// comm: the ranks that share the matrix (MPI_COMM_WORLD in sph-solve); every rank of comm
  /// constructs the solver and calls solve() together (both are collective: the solver works on
  /// its own duplicate of comm).
  /// Throws sphworks::Error if MPI is not initialised, sphworks::InputError for a tolerance
  /// outside (0, 1) or max_iterations < 1.
  explicit PpeSolver(const PpeSolverSettings& settings, MPI_Comm comm = MPI_COMM_WORLD);
  /// Frees the duplicated communicator (hypre objects live only inside solve()).
  ~PpeSolver();
  PpeSolver(const PpeSolver&) = delete;
  PpeSolver& operator=(const PpeSolver&) = delete;

  const PpeSolverSettings& settings() const { return settings_; }

  /// Solves A x = b for this rank's rows; x holds the initial guess on entry (the last step's
  /// pressure) and the solution on return. Collective over comm.
  /// Never throws for non-convergence (report.converged false). Throws sphworks::InputError when
  /// global_rows (or a rank's nonzeros) does not fit hypre's 32-bit numbers, and sphworks::Error
  /// for an inconsistent matrix block or vector length (on every rank, so none is left waiting),
  /// a non-finite value in A, b or x, or a hypre error code (with the function and the code).
  PpeSolveReport solve(const sph::CsrMatrix& A, std::span<const double> b, std::span<double> x);

 private:
  PpeSolverSettings settings_;
  MPI_Comm comm_ = MPI_COMM_NULL;
  struct Work;                  // hypre's form of the block, kept from solve to solve
  std::unique_ptr<Work> work_;
};

}  // namespace sphworks::solver
