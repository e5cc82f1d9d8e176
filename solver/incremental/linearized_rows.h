#pragma once
// One factor's rows of the whitened least-squares system  min |J d + r|^2, placed in the
// elimination order: the Jacobian block of key k covers positions [positions[k], positions[k] +
// cols). This is what the linear factorisations add, remove and replace.
#include <utility>
#include <vector>

#include "solver/core/factor.h"

namespace canyon {

struct LinearizedRows {
  std::vector<long> positions;  // first position of each key's block, in the factor's key order
  Linearization lin;            // residual r and Jacobian blocks (whitened, robust-weighted)
};

struct RowReplacement {
  const LinearizedRows* old_rows;
  const LinearizedRows* new_rows;
};

// True when both have the same layout and bit-identical Jacobians (a linear factor moved only
// its right-hand side), so a replacement can leave the factorisation itself untouched.
bool sameJacobians(const LinearizedRows& a, const LinearizedRows& b);

// The rows' contribution to the gradient side: out[position] += sign * (J^T r) for each entry.
// `out` must span every position of the rows.
void addGradient(const LinearizedRows& rows, double sign, std::vector<double>& out);

// Sorts replacements for a factorisation: where the Jacobians changed, the new rows go to `added`
// and the old ones to `removed` (to be updated and downdated); where only the right-hand side
// moved, its change of the gradient side, -J^T (r_new - r_old), is appended to `gradient_change`
// as (position, value) for every column the Jacobian touches.
void splitReplacements(const std::vector<RowReplacement>& changes, std::vector<const LinearizedRows*>& added,
                       std::vector<const LinearizedRows*>& removed,
                       std::vector<std::pair<long, double>>& gradient_change);

// Lowest position any block of the rows covers (rows with no blocks give `fallback`).
long lowestPosition(const LinearizedRows& rows, long fallback);

}  // namespace canyon
