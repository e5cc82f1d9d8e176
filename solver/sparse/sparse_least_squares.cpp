#include "solver/sparse/sparse_least_squares.h"

#include <SuiteSparseQR.hpp>
#include <cholmod.h>

#include <cmath>
#include <stdexcept>

namespace canyon {
namespace {

// One CHOLMOD workspace per call keeps the class free of shared state (the reference smoother is
// about being obviously right, not fast).
struct Common {
  cholmod_common c;
  Common() { cholmod_l_start(&c); c.print = 0; }
  ~Common() { cholmod_l_finish(&c); }
};

}  // namespace

SparseLeastSquares::SparseLeastSquares(int num_columns) : cols_(num_columns) {}
SparseLeastSquares::~SparseLeastSquares() = default;

void SparseLeastSquares::addRows(const Eigen::VectorXd& residual, const std::vector<int>& column_offsets,
                                 const std::vector<Eigen::MatrixXd>& blocks) {
  const int m = static_cast<int>(residual.size());
  for (size_t b = 0; b < blocks.size(); ++b)
    for (int j = 0; j < blocks[b].cols(); ++j)
      for (int i = 0; i < m; ++i)
        if (blocks[b](i, j) != 0.0) entries_.push_back({rows_ + i, column_offsets[b] + j, blocks[b](i, j)});
  for (int i = 0; i < m; ++i) rhs_.push_back(residual(i));
  rows_ += m;
}

namespace {

// J (optionally with damping rows sqrt(lambda) D) as a CHOLMOD sparse matrix, and its rhs -r.
cholmod_sparse* buildMatrix(const std::vector<long>& ri, const std::vector<long>& ci, const std::vector<double>& v,
                            long rows, long cols, cholmod_common* c) {
  cholmod_triplet* t = cholmod_l_allocate_triplet(rows, cols, v.size(), 0, CHOLMOD_REAL, c);
  auto* ti = static_cast<long*>(t->i);
  auto* tj = static_cast<long*>(t->j);
  auto* tx = static_cast<double*>(t->x);
  for (size_t k = 0; k < v.size(); ++k) { ti[k] = ri[k]; tj[k] = ci[k]; tx[k] = v[k]; }
  t->nnz = v.size();
  cholmod_sparse* a = cholmod_l_triplet_to_sparse(t, v.size(), c);
  cholmod_l_free_triplet(&t, c);
  return a;
}

}  // namespace

Eigen::VectorXd SparseLeastSquares::solve(LinearSolverKind kind, double lambda, LinearSolveStatus* info) const {
  LinearSolveStatus local;
  LinearSolveStatus& out = info ? *info : local;
  out = {};
  out.ok = false;  // until a finite result is in hand
  std::vector<long> ri, ci;
  std::vector<double> v;
  ri.reserve(entries_.size() + cols_);
  ci.reserve(entries_.size() + cols_);
  v.reserve(entries_.size() + cols_);
  Eigen::VectorXd diag = Eigen::VectorXd::Zero(cols_);
  for (const Triplet& e : entries_) {
    ri.push_back(e.row); ci.push_back(e.col); v.push_back(e.value);
    diag(e.col) += e.value * e.value;
  }
  long rows = rows_;
  std::vector<double> rhs(rhs_.begin(), rhs_.end());
  for (double& x : rhs) x = -x;
  if (lambda > 0) {
    for (int j = 0; j < cols_; ++j) {
      ri.push_back(rows++); ci.push_back(j); v.push_back(std::sqrt(lambda * std::max(diag(j), 1e-12)));
      rhs.push_back(0.0);
    }
  }

  Common common;
  cholmod_common* c = &common.c;
  cholmod_sparse* a = buildMatrix(ri, ci, v, rows, cols_, c);
  cholmod_dense* b = cholmod_l_allocate_dense(rows, 1, rows, CHOLMOD_REAL, c);
  std::copy(rhs.begin(), rhs.end(), static_cast<double*>(b->x));
  Eigen::VectorXd dx = Eigen::VectorXd::Zero(cols_);

  if (kind == LinearSolverKind::QR) {
    cholmod_dense* x = SuiteSparseQR<double>(SPQR_ORDERING_DEFAULT, SPQR_DEFAULT_TOL, a, b, c);
    if (x) {
      dx = Eigen::Map<Eigen::VectorXd>(static_cast<double*>(x->x), cols_);
      out.rank_deficiency = static_cast<int>(cols_ - c->SPQR_istat[4]);
      out.ok = dx.allFinite();
      cholmod_l_free_dense(&x, c);
    } else {
      out.error = "SPQR failed";
    }
  } else {
    // CHOLMOD factorises A A^T for an unsymmetric A: pass J^T to get J^T J.
    cholmod_sparse* at = cholmod_l_transpose(a, 1, c);
    cholmod_factor* l = cholmod_l_analyze(at, c);
    cholmod_l_factorize(at, l, c);
    if (c->status == CHOLMOD_NOT_POSDEF) {
      out.error = "normal equations not positive definite (rank deficient)";
      out.rank_deficiency = static_cast<int>(cols_ - l->minor);
    } else {
      cholmod_dense* g = cholmod_l_allocate_dense(cols_, 1, cols_, CHOLMOD_REAL, c);
      double one[2] = {1, 0}, zero[2] = {0, 0};
      cholmod_l_sdmult(at, 0, one, zero, b, g, c);  // J^T (-r)
      cholmod_dense* x = cholmod_l_solve(CHOLMOD_A, l, g, c);
      dx = Eigen::Map<Eigen::VectorXd>(static_cast<double*>(x->x), cols_);
      out.ok = dx.allFinite();
      cholmod_l_free_dense(&x, c);
      cholmod_l_free_dense(&g, c);
    }
    cholmod_l_free_factor(&l, c);
    cholmod_l_free_sparse(&at, c);
  }
  cholmod_l_free_dense(&b, c);
  cholmod_l_free_sparse(&a, c);
  if (!out.ok && out.error.empty()) out.error = "solution is not finite";
  return dx;
}

Eigen::MatrixXd SparseLeastSquares::covarianceBlock(int offset, int size, LinearSolveStatus* info) const {
  LinearSolveStatus local;
  LinearSolveStatus& out = info ? *info : local;
  out = {};
  out.ok = false;  // until a finite result is in hand
  std::vector<long> ri, ci;
  std::vector<double> v;
  for (const Triplet& e : entries_) { ri.push_back(e.row); ci.push_back(e.col); v.push_back(e.value); }
  Common common;
  cholmod_common* c = &common.c;
  cholmod_sparse* a = buildMatrix(ri, ci, v, rows_, cols_, c);
  cholmod_sparse* at = cholmod_l_transpose(a, 1, c);
  cholmod_factor* l = cholmod_l_analyze(at, c);
  cholmod_l_factorize(at, l, c);
  Eigen::MatrixXd cov = Eigen::MatrixXd::Constant(size, size, std::numeric_limits<double>::quiet_NaN());
  if (c->status != CHOLMOD_NOT_POSDEF) {
    cholmod_dense* e = cholmod_l_zeros(cols_, size, CHOLMOD_REAL, c);
    for (int k = 0; k < size; ++k) static_cast<double*>(e->x)[(offset + k) + static_cast<long>(k) * cols_] = 1.0;
    cholmod_dense* x = cholmod_l_solve(CHOLMOD_A, l, e, c);
    for (int k = 0; k < size; ++k)
      for (int i = 0; i < size; ++i) cov(i, k) = static_cast<double*>(x->x)[(offset + i) + static_cast<long>(k) * cols_];
    cov = 0.5 * (cov + cov.transpose());
    out.ok = cov.allFinite();
    cholmod_l_free_dense(&x, c);
    cholmod_l_free_dense(&e, c);
  } else {
    out.error = "information matrix is not positive definite";
  }
  cholmod_l_free_factor(&l, c);
  cholmod_l_free_sparse(&at, c);
  cholmod_l_free_sparse(&a, c);
  return cov;
}

Eigen::MatrixXd SparseLeastSquares::denseNormalMatrix() const {
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(rows_, cols_);
  for (const Triplet& e : entries_) j(e.row, e.col) += e.value;
  return j.transpose() * j;
}

Eigen::VectorXd SparseLeastSquares::denseGradient() const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(cols_);
  for (const Triplet& e : entries_) g(e.col) += e.value * rhs_[e.row];
  return g;
}

}  // namespace canyon
