#pragma once
// The R factor of the QR path, kept by rows in elimination positions: row p holds R(p, p..) as a
// sparse list with R(p, p) first (kept positive), beside the rotated right-hand side c(p), so that
// R d = c solves the least-squares system. A new row (a, beta) is folded in with Givens rotations
// against the rows of its leading entries; a row is taken out again by the same sweep with
// hyperbolic rotations (in the mixed, numerically safer form). Both walk the elimination-tree
// path: the pattern of row p of R is that of column p of the Cholesky factor.
#include <cstddef>
#include <utility>
#include <vector>

namespace canyon {

class TriangularRows {
 public:
  using Entry = std::pair<long, double>;  // (position, value)

  void reset(long size);
  long size() const { return static_cast<long>(rows_.size()); }

  // Sets row p (entries sorted by position, the first one at p) and its right-hand side.
  void setRow(long p, std::vector<Entry> entries, double rhs);
  void clearRow(long p);

  // R^T R += a a^T (and c follows): a is sorted by position.
  void fold(std::vector<Entry> a, double beta);
  // R^T R -= a a^T; false if that would make R singular (the caller must refactorise).
  bool unfold(std::vector<Entry> a, double beta);
  // c += delta with R^T delta = g, for a right-hand-side change g = -J^T dr of rows whose
  // Jacobian stayed the same. g is dense and all zero on return; `starts` lists the positions
  // where it may be nonzero. The walk covers the union of their elimination-tree paths.
  void forwardUpdate(std::vector<double>& g, const std::vector<long>& starts);

  const std::vector<Entry>& row(long p) const { return rows_[p]; }
  double rhs(long p) const { return rhs_[p]; }
  double diagonal(long p) const { return rows_[p].empty() ? 0.0 : rows_[p].front().second; }
  size_t storedEntries() const;

 private:
  std::vector<std::vector<Entry>> rows_;
  std::vector<double> rhs_;
  std::vector<Entry> merged_row_, merged_a_;  // scratch
  std::vector<long> walk_;                    // scratch: positions still to visit
  std::vector<char> queued_;                  // scratch: 1 while a position is in walk_
};

}  // namespace canyon
