#pragma once
// What remains of the factors on marginalised states: a linear Gaussian factor on the states
// that stay, fixed at the linearisation point x0 where it was made (Schur complement):
//   cost = |R (x - x0) + d|^2 / 2,  with R^T R = H_marginal and d = R^-T b_marginal.
#include "solver/core/factor.h"

namespace canyon {

class MarginalPriorFactor final : public Factor {
 public:
  // information H and gradient b over the stacked keys (in key order), at linearisation point x0.
  MarginalPriorFactor(std::vector<StateKey> keys, std::vector<VecX> x0, const MatX& information, const VecX& gradient);
  std::string_view type() const override { return "marginal_prior"; }
  void evaluate(const std::vector<const VecX*>& states, VecX& error, std::vector<MatX>* jacobians) const override;
  Linearization linearize(const std::vector<const VecX*>& states) const override;
  double cost(const std::vector<const VecX*>& states) const override;
  const std::vector<VecX>& linearizationPoint() const { return x0_; }
  // How much of the information had to be regularised to keep R finite (0 for a healthy prior).
  double regularization() const { return regularization_; }

 private:
  std::vector<VecX> x0_;
  VecX offset_;  // d
  double regularization_ = 0;
};

}  // namespace canyon
