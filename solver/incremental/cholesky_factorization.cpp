#include "solver/incremental/cholesky_factorization.h"

#include <cholmod.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <stdexcept>

#include "solver/incremental/wildfire_sweep.h"

namespace canyon {
namespace {

long* longs(void* p) { return static_cast<long*>(p); }
double* doubles(void* p) { return static_cast<double*>(p); }

// Block order of a factor's keys by position, so that each column of the update matrix is sorted.
std::vector<size_t> blocksByPosition(const LinearizedRows& rows) {
  std::vector<size_t> order(rows.positions.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return rows.positions[a] < rows.positions[b]; });
  return order;
}

// The block [begin, end) of the unit lower L and of D, for trailing blocks (nothing after `end`
// couples to them).
void trailingBlock(const cholmod_factor* f, long begin, long end, MatX& l, VecX& d) {
  const long n = end - begin;
  const long* lp = static_cast<const long*>(f->p);
  const long* li = static_cast<const long*>(f->i);
  const long* lnz = static_cast<const long*>(f->nz);
  const double* lx = static_cast<const double*>(f->x);
  l = MatX::Identity(n, n);
  d.resize(n);
  for (long j = begin; j < end; ++j) {
    d(j - begin) = lx[lp[j]];
    for (long q = 1; q < lnz[j]; ++q) {
      const long i = li[lp[j] + q];
      if (i < end) l(i - begin, j - begin) = lx[lp[j] + q];
    }
  }
}

}  // namespace

CholeskyFactorization::~CholeskyFactorization() { release(); }

void CholeskyFactorization::release() {
  cholmod_common* c = session_.get();
  if (factor_) cholmod_l_free_factor(&factor_, c);
  if (forward_) cholmod_l_free_dense(&forward_, c);
  if (delta_b_) cholmod_l_free_dense(&delta_b_, c);
}

LinearSolveStatus CholeskyFactorization::rebuild(long size, const std::vector<const LinearizedRows*>& rows) {
  release();
  cholmod_common* c = session_.get();
  size_ = size;
  LinearSolveStatus status;

  // A = J^T (positions x rows); CHOLMOD factorises A A^T = J^T J. Untouched positions get an
  // identity row (the placeholder).
  std::vector<char> touched(size, 0);
  long num_rows = 0, nnz = 0;
  for (const LinearizedRows* r : rows) {
    const long m = r->lin.residual.size();
    num_rows += m;
    for (size_t k = 0; k < r->positions.size(); ++k) {
      const MatX& j = r->lin.jacobians[k];
      nnz += m * j.cols();
      for (long col = 0; col < j.cols(); ++col) touched[r->positions[k] + col] = 1;
    }
  }
  const long free = std::count(touched.begin(), touched.end(), 0);
  cholmod_triplet* t = cholmod_l_allocate_triplet(size, num_rows + free, nnz + free, 0, CHOLMOD_REAL, c);
  long* ti = longs(t->i);
  long* tj = longs(t->j);
  double* tx = doubles(t->x);
  cholmod_dense* b = cholmod_l_zeros(size, 1, CHOLMOD_REAL, c);
  double* bx = doubles(b->x);
  long entry = 0, row = 0;
  for (const LinearizedRows* r : rows) {
    const VecX& res = r->lin.residual;
    for (size_t k = 0; k < r->positions.size(); ++k) {
      const MatX& j = r->lin.jacobians[k];
      for (long i = 0; i < j.rows(); ++i)
        for (long col = 0; col < j.cols(); ++col) {
          const double v = j(i, col);
          if (v == 0.0) continue;
          ti[entry] = r->positions[k] + col;
          tj[entry] = row + i;
          tx[entry] = v;
          ++entry;
          bx[r->positions[k] + col] -= v * res(i);
        }
    }
    row += res.size();
  }
  placeholder_.assign(size, 0);
  for (long p = 0; p < size; ++p) {
    if (touched[p]) continue;
    placeholder_[p] = 1;
    ti[entry] = p;
    tj[entry] = row++;
    tx[entry] = 1.0;
    ++entry;
  }
  t->nnz = entry;
  cholmod_sparse* a = cholmod_l_triplet_to_sparse(t, entry, c);
  cholmod_l_free_triplet(&t, c);

  factor_ = cholmod_l_analyze(a, c);
  if (factor_) cholmod_l_factorize(a, factor_, c);
  cholmod_l_free_sparse(&a, c);
  if (!factor_ || c->status < CHOLMOD_OK) {
    cholmod_l_free_dense(&b, c);
    throw std::runtime_error("CHOLMOD could not factorise the window (status " + std::to_string(c->status) + ")");
  }
  if (factor_->is_super || factor_->is_ll) throw std::logic_error("the incremental factor must be simplicial LDL'");
  const long* perm = longs(factor_->Perm);
  for (long p = 0; p < size; ++p)
    if (perm[p] != p) throw std::logic_error("CHOLMOD reordered the positions; updates would be misplaced");
  if (c->status == CHOLMOD_NOT_POSDEF || !pivotsPositive(0, size)) {
    status.ok = false;
    status.rank_deficiency = static_cast<int>(size - static_cast<long>(factor_->minor));
    status.error = "the window's information matrix is not positive definite";
  }
  forward_ = cholmod_l_solve(CHOLMOD_L, factor_, b, c);
  cholmod_l_free_dense(&b, c);
  delta_b_ = cholmod_l_zeros(size, 1, CHOLMOD_REAL, c);
  queued_.assign(size, 0);
  solution_.assign(size, 0.0);
  propagated_.assign(size, 0.0);
  lowest_modified_ = 0;
  return status;
}

bool CholeskyFactorization::updown(bool update, const std::vector<const LinearizedRows*>& rows) {
  cholmod_common* c = session_.get();
  long ncol = 0, nnz = 0;
  for (const LinearizedRows* r : rows) {
    const long m = r->lin.residual.size();
    ncol += m;
    for (const MatX& j : r->lin.jacobians) nnz += m * j.cols();
  }
  if (ncol == 0) return true;
  cholmod_sparse* cm = cholmod_l_allocate_sparse(size_, ncol, std::max(nnz, 1L), 1, 1, 0, CHOLMOD_REAL, c);
  long* cp = longs(cm->p);
  long* ci = longs(cm->i);
  double* cx = doubles(cm->x);
  double* db = doubles(delta_b_->x);
  // Adding rows adds -J^T r to b; removing them takes it away.
  const double sign = update ? -1.0 : 1.0;
  long col = 0, entry = 0, low = size_;
  for (const LinearizedRows* r : rows) {
    const std::vector<size_t> order = blocksByPosition(*r);
    const VecX& res = r->lin.residual;
    for (long i = 0; i < res.size(); ++i) {
      cp[col++] = entry;
      for (size_t k : order) {
        const MatX& j = r->lin.jacobians[k];
        const long base = r->positions[k];
        for (long jc = 0; jc < j.cols(); ++jc) {
          const double v = j(i, jc);
          if (v == 0.0) continue;
          ci[entry] = base + jc;
          cx[entry] = v;
          ++entry;
          db[base + jc] += sign * v * res(i);
          low = std::min(low, base + jc);
        }
      }
    }
  }
  cp[ncol] = entry;
  const int ok = cholmod_l_updown_solve(update ? 1 : 0, cm, factor_, forward_, delta_b_, c);
  cholmod_l_free_sparse(&cm, c);
  lowest_modified_ = std::min(lowest_modified_, low);
  return ok && c->status != CHOLMOD_NOT_POSDEF;
}

void CholeskyFactorization::add(const std::vector<const LinearizedRows*>& rows) {
  if (!updown(true, rows)) throw std::runtime_error("CHOLMOD update failed");
}

bool CholeskyFactorization::remove(const std::vector<const LinearizedRows*>& rows) {
  if (!updown(false, rows)) return false;
  // A downdate changes D only along the paths of its rows: check the pivots there.
  walk_.clear();
  for (const LinearizedRows* r : rows)
    for (size_t k = 0; k < r->positions.size(); ++k)
      for (long c = 0; c < r->lin.jacobians[k].cols(); ++c)
        if ((r->lin.jacobians[k].col(c).array() != 0.0).any()) queue(r->positions[k] + c);
  return pathPivotsPositive();
}

bool CholeskyFactorization::pathPivotsPositive() {
  // Visits the union of the elimination-tree paths from the queued positions (each once).
  const long* lp = longs(factor_->p);
  const long* li = longs(factor_->i);
  const long* lnz = longs(factor_->nz);
  const double* lx = doubles(factor_->x);
  bool ok = true;
  for (size_t next = 0; next < walk_.size(); ++next) {
    const long j = walk_[next];
    const double d = lx[lp[j]];
    ok &= d > 0.0 && std::isfinite(d);
    if (lnz[j] > 1) queue(li[lp[j] + 1]);
  }
  for (long j : walk_) queued_[j] = 0;
  walk_.clear();
  return ok;
}

void CholeskyFactorization::queue(long p) {
  if (queued_[p]) return;
  queued_[p] = 1;
  walk_.push_back(p);
}

void CholeskyFactorization::forwardUpdate() {
  // The columns of one row of J form a clique of J^T J and so lie on one elimination-tree path,
  // but different rows may lie on different paths: walk the union of the paths from every
  // position the change touches, in increasing order (a node comes after all its descendants).
  if (walk_.empty()) return;
  double* db = doubles(delta_b_->x);
  double* x = doubles(forward_->x);
  const long* lp = longs(factor_->p);
  const long* li = longs(factor_->i);
  const long* lnz = longs(factor_->nz);
  const double* lx = doubles(factor_->x);
  const auto later = std::greater<long>();
  std::make_heap(walk_.begin(), walk_.end(), later);
  lowest_modified_ = std::min(lowest_modified_, walk_.front());
  while (!walk_.empty()) {
    std::pop_heap(walk_.begin(), walk_.end(), later);
    const long j = walk_.back();
    walk_.pop_back();
    queued_[j] = 0;
    const double dx = db[j];
    db[j] = 0.0;
    x[j] += dx;
    const long start = lp[j];
    for (long q = 1; q < lnz[j]; ++q) db[li[start + q]] -= lx[start + q] * dx;
    if (lnz[j] > 1 && !queued_[li[start + 1]]) {
      // Every row this column wrote to is an ancestor: following parents reaches them all.
      queued_[li[start + 1]] = 1;  // the parent: the first entry below the diagonal
      walk_.push_back(li[start + 1]);
      std::push_heap(walk_.begin(), walk_.end(), later);
    }
  }
}

bool CholeskyFactorization::replace(const std::vector<RowReplacement>& changes) {
  std::vector<const LinearizedRows*> added, removed;
  std::vector<std::pair<long, double>> pending;  // delta_b of right-hand-side-only changes
  walk_.clear();
  splitReplacements(changes, added, removed, pending);
  bool ok = true;
  if (!added.empty()) {
    add(added);
    ok = remove(removed);
  }
  // After the row updates (cholmod_updown_solve uses delta_b_ as its own workspace), one forward
  // sweep carries every right-hand-side change.
  double* db = doubles(delta_b_->x);
  for (const auto& [p, v] : pending) {
    db[p] += v;
    queue(p);
  }
  forwardUpdate();
  return ok;
}

MatX CholeskyFactorization::trailingInformation(long begin, long end) const {
  MatX l;
  VecX d;
  trailingBlock(factor_, begin, end, l, d);
  MatX s = l * d.asDiagonal() * l.transpose();
  for (long j = begin; j < end; ++j)
    if (placeholder_[j]) s(j - begin, j - begin) -= 1.0;
  return 0.5 * (s + s.transpose());
}

bool CholeskyFactorization::activate(long begin, long end) {
  cholmod_common* c = session_.get();
  long count = 0;
  for (long p = begin; p < end; ++p) count += placeholder_[p];
  if (count > 0) {
    cholmod_sparse* cm = cholmod_l_allocate_sparse(size_, count, count, 1, 1, 0, CHOLMOD_REAL, c);
    long* cp = longs(cm->p);
    long* ci = longs(cm->i);
    double* cx = doubles(cm->x);
    long col = 0;
    for (long p = begin; p < end; ++p) {
      if (!placeholder_[p]) continue;
      cp[col] = col;
      ci[col] = p;
      cx[col] = 1.0;
      ++col;
      placeholder_[p] = 0;
    }
    cp[count] = count;
    // The placeholder carried no right-hand side: b does not change, x follows the new L.
    const int ok = cholmod_l_updown_solve(0, cm, factor_, forward_, delta_b_, c);
    cholmod_l_free_sparse(&cm, c);
    lowest_modified_ = std::min(lowest_modified_, begin);
    if (!ok) return false;
  }
  return pivotsPositive(begin, end);
}

void CholeskyFactorization::dropLeading(long begin, long end) {
  long* lp = longs(factor_->p);
  long* lnz = longs(factor_->nz);
  double* lx = doubles(factor_->x);
  double* x = doubles(forward_->x);
  for (long j = begin; j < end; ++j) {
    lnz[j] = 1;        // no entries below the diagonal: the column is cut off the tree
    lx[lp[j]] = 1.0;   // D = 1: an inert placeholder until the next rebuild
    x[j] = 0.0;
    solution_[j] = 0.0;
    propagated_[j] = 0.0;
    placeholder_[j] = 1;
  }
}

long CholeskyFactorization::solve(long end, const std::vector<long>& reach, double threshold) {
  WildfireSweep sweep(lowest_modified_, reach, threshold, propagated_);
  const long* lp = longs(factor_->p);
  const long* li = longs(factor_->i);
  const long* lnz = longs(factor_->nz);
  const double* lx = doubles(factor_->x);
  const double* x = doubles(forward_->x);
  long p = end - 1;
  for (; p >= 0 && sweep.mustVisit(p); --p) {
    const long start = lp[p];
    double v = x[p] / lx[start];
    for (long q = 1; q < lnz[p]; ++q) v -= lx[start + q] * solution_[li[start + q]];
    solution_[p] = v;
    sweep.record(p, v);
  }
  const long low = p + 1;
  sweep.finish(low, end, solution_);
  lowest_modified_ = size_;
  return low;
}

MatX CholeskyFactorization::covariance(long begin, long end, long active_end) const {
  const long n = end - begin;
  if (end == active_end) {
    MatX l;
    VecX d;
    trailingBlock(factor_, begin, end, l, d);
    // The last block of (L D L^T)^-1 is L_tt^-T D_t^-1 L_tt^-1.
    const MatX linv = l.triangularView<Eigen::UnitLower>().solve(MatX::Identity(n, n));
    const MatX cov = linv.transpose() * d.cwiseInverse().asDiagonal() * linv;
    return 0.5 * (cov + cov.transpose());
  }
  cholmod_common* c = session_.get();
  cholmod_dense* e = cholmod_l_zeros(size_, n, CHOLMOD_REAL, c);
  for (long k = 0; k < n; ++k) doubles(e->x)[(begin + k) + k * size_] = 1.0;
  cholmod_dense* x = cholmod_l_solve(CHOLMOD_LDLt, factor_, e, c);
  MatX cov(n, n);
  for (long k = 0; k < n; ++k)
    for (long i = 0; i < n; ++i) cov(i, k) = doubles(x->x)[(begin + i) + k * size_];
  cholmod_l_free_dense(&x, c);
  cholmod_l_free_dense(&e, c);
  return 0.5 * (cov + cov.transpose());
}

bool CholeskyFactorization::pivotsPositive(long begin, long end) const {
  const long* lp = longs(factor_->p);
  const double* lx = doubles(factor_->x);
  for (long j = begin; j < end; ++j) {
    const double d = lx[lp[j]];
    if (!(d > 0.0) || !std::isfinite(d)) return false;
  }
  return true;
}

size_t CholeskyFactorization::storedEntries() const {
  return (factor_ ? factor_->nzmax : 0) + 2 * static_cast<size_t>(size_) + placeholder_.size() +
         solution_.size() + propagated_.size();
}

}  // namespace canyon
