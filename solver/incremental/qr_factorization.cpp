#include "solver/incremental/qr_factorization.h"

#include <SuiteSparseQR.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "solver/incremental/wildfire_sweep.h"

namespace canyon {
namespace {

long* longs(void* p) { return static_cast<long*>(p); }
double* doubles(void* p) { return static_cast<double*>(p); }

}  // namespace

void QrFactorization::rowOf(const LinearizedRows& rows, long i, std::vector<TriangularRows::Entry>& out) const {
  out.clear();
  std::vector<size_t> order(rows.positions.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return rows.positions[a] < rows.positions[b]; });
  for (size_t k : order) {
    const MatX& j = rows.lin.jacobians[k];
    for (long c = 0; c < j.cols(); ++c)
      if (j(i, c) != 0.0) out.emplace_back(rows.positions[k] + c, j(i, c));
  }
}

LinearSolveStatus QrFactorization::rebuild(long size, const std::vector<const LinearizedRows*>& rows) {
  LinearSolveStatus status;
  r_.reset(size);
  solution_.assign(size, 0.0);
  propagated_.assign(size, 0.0);
  work_.assign(size, 0.0);
  lowest_modified_ = 0;

  // SPQR sees only the occupied positions (in order), so that its R is square and triangular there.
  std::vector<long> compressed(size, -1), occupied;
  long num_rows = 0, nnz = 0;
  for (const LinearizedRows* r : rows) {
    num_rows += r->lin.residual.size();
    for (size_t k = 0; k < r->positions.size(); ++k) {
      const MatX& j = r->lin.jacobians[k];
      nnz += j.size();
      for (long c = 0; c < j.cols(); ++c) compressed[r->positions[k] + c] = 0;
    }
  }
  for (long p = 0; p < size; ++p)
    if (compressed[p] == 0) { compressed[p] = static_cast<long>(occupied.size()); occupied.push_back(p); }
  const long n = static_cast<long>(occupied.size());
  if (n == 0 || num_rows == 0) return status;

  cholmod_common* c = session_.get();
  cholmod_triplet* t = cholmod_l_allocate_triplet(num_rows, n, std::max(nnz, 1L), 0, CHOLMOD_REAL, c);
  cholmod_dense* b = cholmod_l_allocate_dense(num_rows, 1, num_rows, CHOLMOD_REAL, c);
  long entry = 0, row = 0;
  for (const LinearizedRows* r : rows) {
    const VecX& res = r->lin.residual;
    for (size_t k = 0; k < r->positions.size(); ++k) {
      const MatX& j = r->lin.jacobians[k];
      for (long i = 0; i < j.rows(); ++i)
        for (long col = 0; col < j.cols(); ++col) {
          if (j(i, col) == 0.0) continue;
          longs(t->i)[entry] = row + i;
          longs(t->j)[entry] = compressed[r->positions[k] + col];
          doubles(t->x)[entry] = j(i, col);
          ++entry;
        }
    }
    for (long i = 0; i < res.size(); ++i) doubles(b->x)[row + i] = -res(i);
    row += res.size();
  }
  t->nnz = entry;
  cholmod_sparse* a = cholmod_l_triplet_to_sparse(t, entry, c);
  cholmod_l_free_triplet(&t, c);

  cholmod_dense* qtb = nullptr;
  cholmod_sparse* rf = nullptr;
  SuiteSparse_long* e = nullptr;
  // Fixed order (positions are the elimination order) and no tolerance: keep every column.
  const SuiteSparse_long rank = SuiteSparseQR<double>(SPQR_ORDERING_FIXED, SPQR_NO_TOL, n, a, b, &qtb, &rf, &e, c);
  cholmod_l_free_sparse(&a, c);
  cholmod_l_free_dense(&b, c);
  if (rank < 0 || !rf || !qtb) {
    if (qtb) cholmod_l_free_dense(&qtb, c);
    if (rf) cholmod_l_free_sparse(&rf, c);
    throw std::runtime_error("SPQR could not factorise the window (status " + std::to_string(c->status) + ")");
  }
  bool permuted = false;
  if (e)
    for (long k = 0; k < n; ++k) permuted |= e[k] != k;
  if (permuted) throw std::logic_error("SPQR reordered the columns; the positions would be misplaced");

  // R comes by columns; rows are rebuilt in order, with a positive diagonal.
  std::vector<std::vector<TriangularRows::Entry>> rows_of_r(n);
  const long* rp = longs(rf->p);
  const long* ri = longs(rf->i);
  const double* rx = doubles(rf->x);
  for (long col = 0; col < n; ++col)
    for (long q = rp[col]; q < rp[col + 1]; ++q)
      if (ri[q] <= col && ri[q] < n) rows_of_r[ri[q]].emplace_back(occupied[col], rx[q]);
  const long r_rows = static_cast<long>(rf->nrow);
  for (long i = 0; i < n; ++i) {
    std::vector<TriangularRows::Entry>& entries = rows_of_r[i];
    double rhs = i < r_rows ? doubles(qtb->x)[i] : 0.0;
    if (entries.empty() || entries.front().first != occupied[i] || entries.front().second == 0.0) {
      ++status.rank_deficiency;
      entries.clear();
      rhs = 0.0;
    } else if (entries.front().second < 0) {
      for (auto& en : entries) en.second = -en.second;
      rhs = -rhs;
    }
    r_.setRow(occupied[i], std::move(entries), rhs);
  }
  cholmod_l_free_dense(&qtb, c);
  cholmod_l_free_sparse(&rf, c);
  if (e) cholmod_l_free(n, sizeof(SuiteSparse_long), e, c);
  if (status.rank_deficiency > 0) {
    status.ok = false;
    status.error = "the window's Jacobian is rank deficient";
  }
  return status;
}

void QrFactorization::add(const std::vector<const LinearizedRows*>& rows) {
  std::vector<TriangularRows::Entry> a;
  for (const LinearizedRows* r : rows)
    for (long i = 0; i < r->lin.residual.size(); ++i) {
      rowOf(*r, i, a);
      if (!a.empty()) lowest_modified_ = std::min(lowest_modified_, a.front().first);
      r_.fold(a, -r->lin.residual(i));
    }
}

bool QrFactorization::remove(const std::vector<const LinearizedRows*>& rows) {
  std::vector<TriangularRows::Entry> a;
  for (const LinearizedRows* r : rows)
    for (long i = 0; i < r->lin.residual.size(); ++i) {
      rowOf(*r, i, a);
      if (!a.empty()) lowest_modified_ = std::min(lowest_modified_, a.front().first);
      if (!r_.unfold(a, -r->lin.residual(i))) return false;
    }
  return true;
}

bool QrFactorization::replace(const std::vector<RowReplacement>& changes) {
  std::vector<const LinearizedRows*> added, removed;
  std::vector<std::pair<long, double>> rhs;
  splitReplacements(changes, added, removed, rhs);
  // R^T dc = -J^T (r_new - r_old): the rotated right-hand side follows without touching R.
  starts_.clear();
  for (const auto& [p, v] : rhs) {
    work_[p] += v;
    starts_.push_back(p);
  }
  bool ok = true;
  if (!added.empty()) {
    add(added);
    ok = remove(removed);
  }
  if (!starts_.empty()) {
    r_.forwardUpdate(work_, starts_);
    for (long p : starts_) {
      lowest_modified_ = std::min(lowest_modified_, p);
      work_[p] = 0.0;
    }
  }
  return ok;
}

MatX QrFactorization::trailingInformation(long begin, long end) const {
  const long n = end - begin;
  MatX r = MatX::Zero(n, n);
  for (long p = begin; p < end; ++p)
    for (const auto& [col, v] : r_.row(p))
      if (col < end) r(p - begin, col - begin) = v;
  return r.transpose() * r;
}

bool QrFactorization::activate(long begin, long end) {
  for (long p = begin; p < end; ++p)
    if (!(r_.diagonal(p) > 0.0) || !std::isfinite(r_.diagonal(p))) return false;
  return true;
}

void QrFactorization::dropLeading(long begin, long end) {
  for (long p = begin; p < end; ++p) {
    r_.clearRow(p);
    solution_[p] = 0.0;
    propagated_[p] = 0.0;
  }
}

long QrFactorization::solve(long end, const std::vector<long>& reach, double threshold) {
  WildfireSweep sweep(lowest_modified_, reach, threshold, propagated_);
  long p = end - 1;
  for (; p >= 0 && sweep.mustVisit(p); --p) {
    const auto& row = r_.row(p);
    double v = 0.0;
    if (!row.empty() && row.front().second != 0.0) {
      v = r_.rhs(p);
      for (size_t q = 1; q < row.size(); ++q) v -= row[q].second * solution_[row[q].first];
      v /= row.front().second;
    }
    solution_[p] = v;
    sweep.record(p, v);
  }
  const long low = p + 1;
  sweep.finish(low, end, solution_);
  lowest_modified_ = size();
  return low;
}

MatX QrFactorization::covariance(long begin, long end, long active_end) const {
  const long n = end - begin;
  if (end == active_end) {
    MatX r = MatX::Zero(n, n);
    for (long p = begin; p < end; ++p)
      for (const auto& [col, v] : r_.row(p))
        if (col < end) r(p - begin, col - begin) = v;
    // The last block of (R^T R)^-1 is R_tt^-1 R_tt^-T.
    const MatX rinv = r.triangularView<Eigen::Upper>().solve(MatX::Identity(n, n));
    const MatX cov = rinv * rinv.transpose();
    return 0.5 * (cov + cov.transpose());
  }
  // Column k of the block: solve R^T y = e_k, then R x = y, over the positions that matter.
  const long size = this->size();
  MatX cov(n, n);
  std::vector<double> y(size), x(size);
  for (long k = 0; k < n; ++k) {
    std::fill(y.begin(), y.end(), 0.0);
    y[begin + k] = 1.0;
    for (long p = begin + k; p < size; ++p) {
      const auto& row = r_.row(p);
      if (row.empty() || y[p] == 0.0) continue;
      y[p] /= row.front().second;
      for (size_t q = 1; q < row.size(); ++q) y[row[q].first] -= row[q].second * y[p];
    }
    for (long p = size - 1; p >= begin; --p) {
      const auto& row = r_.row(p);
      if (row.empty()) { x[p] = 0.0; continue; }
      double v = y[p];
      for (size_t q = 1; q < row.size(); ++q) v -= row[q].second * x[row[q].first];
      x[p] = v / row.front().second;
    }
    for (long i = 0; i < n; ++i) cov(i, k) = x[begin + i];
  }
  return 0.5 * (cov + cov.transpose());
}

size_t QrFactorization::storedEntries() const {
  return r_.storedEntries() + solution_.size() + propagated_.size() + work_.size();
}

}  // namespace canyon
