#pragma once
// QR path of the incremental smoother: the R factor of the whitened Jacobian J itself (never
// forming J^T J, so the condition number is not squared). A batch step (rebuild) is one SPQR
// factorisation of J in elimination positions (fixed column order, no rank-revealing drops); after
// that new rows are folded into R with Givens rotations and old rows are taken out with hyperbolic
// rotations (TriangularRows), the right-hand side c = Q^T (-r) riding along. A free position is
// an empty row of R: the first row folded onto it fills it, so no placeholder is needed.
#include <vector>

#include "solver/incremental/cholmod_session.h"
#include "solver/incremental/linear_factorization.h"
#include "solver/incremental/triangular_rows.h"

namespace canyon {

class QrFactorization final : public LinearFactorization {
 public:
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
  long size() const override { return r_.size(); }
  size_t storedEntries() const override;

 private:
  // Row i of a factor's block as sorted (position, value) entries, and its right-hand side -r_i.
  void rowOf(const LinearizedRows& rows, long i, std::vector<TriangularRows::Entry>& out) const;

  CholmodSession session_;
  TriangularRows r_;
  std::vector<double> solution_, propagated_;
  std::vector<double> work_;  // dense scratch for right-hand-side updates, all zero between calls
  std::vector<long> starts_;  // scratch: where a right-hand-side update starts
  long lowest_modified_ = 0;
};

}  // namespace canyon
