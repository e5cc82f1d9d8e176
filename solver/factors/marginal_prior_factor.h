#pragma once
// What remains of the factors on marginalised states: a linear Gaussian factor on the states
// that stay, fixed at the linearisation point x0 where it was made (Schur complement):
//   cost = |R (x [-] x0) + d|^2 / 2,  with R^T R = H_marginal and d = R^-T b_marginal,
// where x [-] x0 is the tangent at x0 (StateManifold::localCoordinates; x - x0 on a Euclidean
// state), since H and b were formed on that tangent.
#include "solver/core/factor.h"
#include "solver/core/state_manifold.h"

namespace canyon {

class MarginalPriorFactor final : public Factor {
 public:
  // information H and gradient b over the stacked keys (in key order), at linearisation point x0;
  // manifolds: one per key, or none when every state is Euclidean.
  MarginalPriorFactor(std::vector<StateKey> keys, std::vector<VecX> x0, const MatX& information, const VecX& gradient,
                      std::vector<StateManifold> manifolds = {});
  std::string_view type() const override { return "marginal_prior"; }
  void evaluate(const std::vector<const VecX*>& states, VecX& error, std::vector<MatX>* jacobians) const override;
  Linearization linearize(const std::vector<const VecX*>& states) const override;
  double cost(const std::vector<const VecX*>& states) const override;
  const std::vector<VecX>& linearizationPoint() const { return x0_; }
  // How much of the information had to be regularised to keep R finite (0 for a healthy prior).
  double regularization() const { return regularization_; }

 private:
  // x [-] x0 of key i into out, and when jacobian is non-null d(x [-] x0)/dx (null: the identity).
  void tangent(size_t i, const VecX& x, Eigen::Ref<VecX> out, MatX* jacobian) const;

  std::vector<VecX> x0_;
  std::vector<StateManifold> manifolds_;  // empty: all Euclidean
  VecX offset_;  // d
  double regularization_ = 0;
};

}  // namespace canyon
