#include "solver/incremental/linearized_rows.h"

#include <algorithm>

namespace canyon {

bool sameJacobians(const LinearizedRows& a, const LinearizedRows& b) {
  if (a.positions != b.positions || a.lin.jacobians.size() != b.lin.jacobians.size()) return false;
  for (size_t k = 0; k < a.lin.jacobians.size(); ++k) {
    const MatX& ja = a.lin.jacobians[k];
    const MatX& jb = b.lin.jacobians[k];
    if (ja.rows() != jb.rows() || ja.cols() != jb.cols() || ja != jb) return false;
  }
  return true;
}

void addGradient(const LinearizedRows& rows, double sign, std::vector<double>& out) {
  const VecX& r = rows.lin.residual;
  for (size_t k = 0; k < rows.positions.size(); ++k) {
    const MatX& j = rows.lin.jacobians[k];
    const VecX g = j.transpose() * r;
    for (int c = 0; c < g.size(); ++c) out[rows.positions[k] + c] += sign * g(c);
  }
}

void splitReplacements(const std::vector<RowReplacement>& changes, std::vector<const LinearizedRows*>& added,
                       std::vector<const LinearizedRows*>& removed,
                       std::vector<std::pair<long, double>>& gradient_change) {
  for (const RowReplacement& c : changes) {
    if (!sameJacobians(*c.old_rows, *c.new_rows)) {
      added.push_back(c.new_rows);
      removed.push_back(c.old_rows);
      continue;
    }
    const VecX dr = c.new_rows->lin.residual - c.old_rows->lin.residual;
    for (size_t k = 0; k < c.new_rows->positions.size(); ++k) {
      const MatX& j = c.new_rows->lin.jacobians[k];
      const VecX g = j.transpose() * dr;
      for (long col = 0; col < g.size(); ++col)
        if ((j.col(col).array() != 0.0).any()) gradient_change.emplace_back(c.new_rows->positions[k] + col, -g(col));
    }
  }
}

long lowestPosition(const LinearizedRows& rows, long fallback) {
  long low = fallback;
  for (size_t k = 0; k < rows.positions.size(); ++k)
    if (rows.lin.jacobians[k].cols() > 0) low = std::min(low, rows.positions[k]);
  return low;
}

}  // namespace canyon
