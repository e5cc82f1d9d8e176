#pragma once
// Cholesky path of the incremental smoother: CHOLMOD simplicial LDL' of J^T J in elimination
// positions (the factor's permutation is the identity: the caller already laid the columns out in
// order, so the update matrices need no permuting), together with the forward solution x of
// L x = -J^T r. Rows enter and leave by cholmod_updown_solve, which updates L, D and x in place
// along the elimination-tree path of the rows; a right-hand-side-only change walks the same path
// in a sparse forward solve. Free positions hold an identity placeholder (a zero pivot would break
// the update formulas) that activate() downdates away once the state's rows are in.
#include <vector>

#include "solver/incremental/cholmod_session.h"
#include "solver/incremental/linear_factorization.h"

namespace canyon {

class CholeskyFactorization final : public LinearFactorization {
 public:
  CholeskyFactorization() = default;
  ~CholeskyFactorization() override;

  LinearSolveStatus rebuild(long size, const std::vector<const LinearizedRows*>& rows) override;
  void add(const std::vector<const LinearizedRows*>& rows) override;
  bool remove(const std::vector<const LinearizedRows*>& rows) override;
  bool replace(const std::vector<RowReplacement>& changes) override;
  MatX trailingInformation(long begin, long end) const override;
  bool activate(long begin, long end) override;
  void dropLeading(long begin, long end) override;
  long solve(long end, const std::vector<long>& reach, double threshold) override;
  const std::vector<double>& solution() const override { return solution_; }
  MatX covariance(long begin, long end, long active_end) const override;
  long size() const override { return size_; }
  size_t storedEntries() const override;

 private:
  bool updown(bool update, const std::vector<const LinearizedRows*>& rows);
  // x += L^-1 delta_b for a right-hand-side change already scattered into delta_b_, starting from
  // the positions in walk_ (each marked in queued_).
  void forwardUpdate();
  void queue(long p);
  bool pivotsPositive(long begin, long end) const;
  bool pathPivotsPositive();  // D > 0 along the paths from the positions in walk_ (which it empties)
  void release();

  mutable CholmodSession session_;
  cholmod_factor_struct* factor_ = nullptr;
  cholmod_dense_struct* forward_ = nullptr;  // x with L x = b, b = -J^T r, in positions
  cholmod_dense_struct* delta_b_ = nullptr;  // cholmod_updown_solve's change of b; all zero between calls
  std::vector<char> placeholder_;     // 1: the position holds the identity placeholder
  std::vector<double> solution_, propagated_;
  std::vector<long> walk_;    // scratch: positions still to visit in a forward update
  std::vector<char> queued_;  // scratch: 1 while a position is in walk_
  long size_ = 0;
  long lowest_modified_ = 0;
};

}  // namespace canyon
