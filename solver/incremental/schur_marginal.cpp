#include "solver/incremental/schur_marginal.h"

#include <Eigen/Cholesky>
#include <map>
#include <set>

#include "solver/factors/marginal_prior_factor.h"

namespace canyon {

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
  for (const ConsumedRows& r : rows) {
    const std::vector<StateKey>& keys = *r.keys;
    for (size_t i = 0; i < keys.size(); ++i) {
      const MatX& ji = r.lin->jacobians[i];
      b.segment(offset[keys[i]], ji.cols()) += ji.transpose() * r.lin->residual;
      for (size_t j = 0; j < keys.size(); ++j)
        h.block(offset[keys[i]], offset[keys[j]], ji.cols(), r.lin->jacobians[j].cols()) +=
            ji.transpose() * r.lin->jacobians[j];
    }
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
