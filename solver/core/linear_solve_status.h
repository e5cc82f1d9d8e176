#pragma once
// How a sparse factorisation or solve went: both linear back ends report it (the reference
// smoother's SparseLeastSquares and the incremental smoother's LinearFactorization).
#include <string>

namespace canyon {

struct LinearSolveStatus {
  bool ok = true;
  int rank_deficiency = 0;  // columns (pivots) the factorisation could not determine; 0 when healthy
  std::string error;        // what went wrong when !ok
};

}  // namespace canyon
