#include "solver/incremental/schur_marginal.h"

#include <Eigen/Cholesky>
#include <map>
#include <set>

#include "solver/factors/marginal_prior_factor.h"

namespace canyon {

namespace {

// Adds the rows' J_i^T J_j and J_i^T r into h and b. A one-row factor (a pseudorange: most of
// what an eliminated state carries) is an outer product, added coefficient by coefficient: Eigen
// would run its general matrix product for it, whose set-up costs more than the 14 x 14 products.
// Each coefficient is the same single product added the same way, so h and b are bit for bit
// the same as through Eigen's product.
void accumulate(const ConsumedRows& r, const std::vector<int>& offsets, MatX& h, VecX& b) {
  const std::vector<MatX>& jacobians = r.lin->jacobians;
  const VecX& residual = r.lin->residual;
  const size_t n = r.keys->size();
  if (residual.size() == 1) {
    for (size_t i = 0; i < n; ++i) {
      const MatX& ji = jacobians[i];
      for (Eigen::Index a = 0; a < ji.cols(); ++a) b(offsets[i] + a) += ji(0, a) * residual(0);
      for (size_t j = 0; j < n; ++j) {
        const MatX& jj = jacobians[j];
        for (Eigen::Index c = 0; c < jj.cols(); ++c)
          for (Eigen::Index a = 0; a < ji.cols(); ++a) h(offsets[i] + a, offsets[j] + c) += ji(0, a) * jj(0, c);
      }
    }
    return;
  }
  for (size_t i = 0; i < n; ++i) {
    const MatX& ji = jacobians[i];
    b.segment(offsets[i], ji.cols()) += ji.transpose() * residual;
    for (size_t j = 0; j < n; ++j)
      h.block(offsets[i], offsets[j], ji.cols(), jacobians[j].cols()) += ji.transpose() * jacobians[j];
  }
}

}  // namespace

FactorPtr schurMarginal(StateKey eliminated, const std::vector<ConsumedRows>& rows,
                        const std::function<const VecX&(StateKey)>& point,
                        const std::function<const StateManifold&(StateKey)>& manifold) {
  std::map<StateKey, int> dims;
  for (const ConsumedRows& r : rows)
    for (size_t k = 0; k < r.keys->size(); ++k) dims[(*r.keys)[k]] = static_cast<int>(r.lin->jacobians[k].cols());
  std::vector<StateKey> neighbors;
  for (const auto& [key, dim] : dims)
    if (key != eliminated) neighbors.push_back(key);
  if (neighbors.empty() || !dims.count(eliminated)) return nullptr;

  std::map<StateKey, int> offset;
  int n = dims[eliminated];
  offset[eliminated] = 0;
  for (StateKey k : neighbors) { offset[k] = n; n += dims[k]; }
  MatX h = MatX::Zero(n, n);
  VecX b = VecX::Zero(n);
  std::vector<int> offsets;
  for (const ConsumedRows& r : rows) {
    offsets.clear();
    for (StateKey key : *r.keys) offsets.push_back(offset[key]);
    accumulate(r, offsets, h, b);
  }
  const int d = dims[eliminated];
  const MatX h_no = h.bottomLeftCorner(n - d, d);
  const Eigen::LDLT<MatX> ldlt(h.topLeftCorner(d, d));
  const MatX schur = h.bottomRightCorner(n - d, n - d) - h_no * ldlt.solve(h_no.transpose());
  const VecX gradient = b.tail(n - d) - h_no * ldlt.solve(b.head(d));
  std::vector<VecX> x0;
  std::vector<StateManifold> manifolds;
  for (StateKey k : neighbors) {
    x0.push_back(point(k));
    if (manifold) manifolds.push_back(manifold(k));
  }
  return std::make_shared<MarginalPriorFactor>(neighbors, x0, schur, gradient, std::move(manifolds));
}

}  // namespace canyon
