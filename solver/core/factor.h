#pragma once
// A factor: a measurement or constraint over a few states. It knows its keys, its error e(x),
// the error's Jacobians and its noise (square-root information W with W^T W = Sigma^-1). The
// graph and the solvers know nothing else about it (what a pseudorange is stays here).
//
// linearize() returns the whitened, robust-weighted system  r = sqrt(w) W e,  J_i = sqrt(w) W de/dx_i,
// with w the IRLS weight of the robust loss at the current residual (1 without a loss); a
// max-mixture loss also subtracts its selected component's mean: r = sqrt(w) (W e - offset).
#include <memory>
#include <string_view>
#include <vector>

#include "solver/core/robust_loss.h"
#include "solver/core/state_layout.h"

namespace canyon {

struct Linearization {
  VecX residual;                 // whitened and weighted
  std::vector<MatX> jacobians;   // one block per key: residualDimension() x state dimension
  double weight = 1.0;           // IRLS weight used
  double offset = 0.0;           // whitened mean subtracted (max-mixture component), else 0
  double whitened_norm = 0.0;    // |W e| before weighting, in sigma units
};

class Factor {
 public:
  Factor(std::vector<StateKey> keys, MatX sqrt_information);
  virtual ~Factor() = default;

  const std::vector<StateKey>& keys() const { return keys_; }
  int residualDimension() const { return static_cast<int>(sqrt_information_.rows()); }
  const MatX& sqrtInformation() const { return sqrt_information_; }
  const RobustLoss& loss() const { return loss_; }
  // Throws std::invalid_argument for a mixture without components or on a factor that is not scalar.
  void setLoss(const RobustLoss& loss);
  virtual std::string_view type() const = 0;

  // Unwhitened error and, when jacobians is non-null, one Jacobian block per key.
  virtual void evaluate(const std::vector<const VecX*>& states, VecX& error,
                        std::vector<MatX>* jacobians) const = 0;

  virtual Linearization linearize(const std::vector<const VecX*>& states) const;
  // The loss's weight and offset at the given states (loss: this factor's own unless given).
  RobustWeighting robustWeighting(const std::vector<const VecX*>& states, const RobustLoss* loss = nullptr) const;
  // Linearised at `states` with a weighting found elsewhere (a smoother weighs at the estimate,
  // which may differ from the linearisation point).
  Linearization linearizeWith(const std::vector<const VecX*>& states, const RobustWeighting& weighting) const;
  // Robust cost rho(|W e|^2)/2 at the given states.
  virtual double cost(const std::vector<const VecX*>& states) const;

 protected:
  std::vector<StateKey> keys_;
  MatX sqrt_information_;
  RobustLoss loss_;
};

using FactorPtr = std::shared_ptr<const Factor>;

// Upper-triangular W with W^T W = covariance^-1 (covariance must be symmetric positive definite).
MatX sqrtInformationFromCovariance(const MatX& covariance);
MatX sqrtInformationFromSigmas(const VecX& sigmas);

// Central-difference Jacobians of a factor's error, for tests.
std::vector<MatX> numericalJacobians(const Factor& f, const std::vector<const VecX*>& states, double step = 1e-6);

}  // namespace canyon
