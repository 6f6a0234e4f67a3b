#pragma once
// A sparse matrix as the ISPH pressure Poisson equation is assembled (sph/ppe.hpp) and handed
// to the linear solver (solver/ppe_solver.hpp): compressed sparse rows of this rank's block of
// rows, with global column numbers. On one rank the block is the whole matrix (row_begin 0).
//
// residual_norm() recomputes ||b - A x|| from the rows in plain loops, independently of the
// solver library, so that a test (and the log) can check what the solver returned.
#include <cmath>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

namespace sphworks::sph {

struct CsrMatrix {
  std::int64_t row_begin = 0;        ///< global number of this block's first row
  std::int64_t global_rows = 0;      ///< rows over all ranks
  std::vector<std::int64_t> row_ptr; ///< rows() + 1 offsets into col/value
  std::vector<std::int64_t> col;     ///< global column numbers
  std::vector<double> value;

  std::size_t rows() const { return row_ptr.empty() ? 0 : row_ptr.size() - 1; }
  std::size_t nonzeros() const { return value.size(); }
  void clear() {
    row_begin = global_rows = 0;
    row_ptr.assign(1, 0);
    col.clear();
    value.clear();
  }
};

/// y = A x for a matrix whose columns all lie in this block (one rank: the whole matrix).
inline void multiply(const CsrMatrix& A, std::span<const double> x, std::span<double> y) {
  const std::size_t n = A.rows();
  if (x.size() != n || y.size() != n)
    throw std::invalid_argument("sph::multiply: vector length differs from the matrix's rows");
  for (std::size_t i = 0; i < n; ++i) {
    double s = 0;
    for (std::int64_t k = A.row_ptr[i]; k < A.row_ptr[i + 1]; ++k)
      s += A.value[k] * x[static_cast<std::size_t>(A.col[k] - A.row_begin)];
    y[i] = s;
  }
}

/// ||b - A x||_2 / ||b||_2 (||b - A x||_2 when b = 0), computed here, not by the solver.
inline double relative_residual(const CsrMatrix& A, std::span<const double> b,
                                std::span<const double> x) {
  std::vector<double> ax(A.rows());
  multiply(A, x, ax);
  double rr = 0, bb = 0;
  for (std::size_t i = 0; i < ax.size(); ++i) {
    const double r = b[i] - ax[i];
    rr += r * r;
    bb += b[i] * b[i];
  }
  return bb > 0 ? std::sqrt(rr / bb) : std::sqrt(rr);
}

}  // namespace sphworks::sph
