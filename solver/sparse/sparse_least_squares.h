#pragma once
// A sparse linear least-squares problem  min |J dx + r|^2 + lambda |D dx|^2  (D^2 = diag(J^T J)),
// assembled block by block and solved on SuiteSparse: CHOLMOD Cholesky of the normal equations, or
// SPQR's sparse QR of J itself (better conditioned, slower). Used by the reference smoother.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "solver/core/estimator_options.h"
#include "solver/core/linear_solve_status.h"

namespace canyon {

class SparseLeastSquares {
 public:
  explicit SparseLeastSquares(int num_columns);
  ~SparseLeastSquares();
  SparseLeastSquares(const SparseLeastSquares&) = delete;
  SparseLeastSquares& operator=(const SparseLeastSquares&) = delete;

  // Appends rows: residual r_rows and Jacobian blocks at the given column offsets.
  void addRows(const Eigen::VectorXd& residual, const std::vector<int>& column_offsets,
               const std::vector<Eigen::MatrixXd>& blocks);
  int rows() const { return rows_; }
  int columns() const { return cols_; }

  Eigen::VectorXd solve(LinearSolverKind kind, double lambda, LinearSolveStatus* info) const;
  // Block of (J^T J)^-1 for columns [offset, offset + size).
  Eigen::MatrixXd covarianceBlock(int offset, int size, LinearSolveStatus* info) const;
  // The dense normal-equation matrix J^T J (for marginalisation over small state sets and tests).
  Eigen::MatrixXd denseNormalMatrix() const;
  Eigen::VectorXd denseGradient() const;  // J^T r

 private:
  struct Triplet { long row, col; double value; };
  int cols_;
  int rows_ = 0;
  std::vector<Triplet> entries_;
  std::vector<double> rhs_;
};

}  // namespace canyon
