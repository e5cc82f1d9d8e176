#pragma once
// Extended Kalman filter (the paper's Section III A-B): predict with the ProcessModel, update with
// measurement factors linearised once at the predicted state. Markov: only the mean and covariance
// of the current state are kept. The measurement models are the same Factor objects the smoother
// uses, so EKF and FGO differ only in how they solve.
#include <vector>

#include "solver/core/estimator_options.h"
#include "solver/core/factor.h"
#include "solver/core/process_model.h"
#include "solver/core/state_manifold.h"

namespace canyon {

struct EkfUpdateSummary {
  int measurements = 0;   // scalar rows used
  double innovation_chi2 = 0;  // r^T S^-1 r with whitened innovations
  int excluded = 0;       // measurements left out by the consistency check
  bool ok = false;
};

class Ekf {
 public:
  void initialize(const VecX& mean, const MatX& covariance);
  bool initialized() const { return mean_.size() > 0; }
  void predict(const ProcessModel& model);
  // A prediction that is not x' = F x + u (the strapdown mechanisation): `step(mean, covariance)`
  // moves both.
  template <class Step>
  void predictWith(Step&& step) { step(mean_, covariance_); }
  // Rotation blocks of the state (the strapdown attitude): an update then retracts on SO(3) and
  // carries the covariance to the new mean's tangent (the reset Jr(dphi) P Jr(dphi)^T).
  // Default: Euclidean, x += dx.
  void setManifold(const StateManifold& manifold) { manifold_ = manifold; }
  // Factors must each refer to one state (the current one); they are linearised at the current mean.
  // With the check enabled, measurements whose innovations fail it are excluded first.
  EkfUpdateSummary update(const std::vector<FactorPtr>& measurements, const ConsistencyCheck& check = {});

  const VecX& mean() const { return mean_; }
  const MatX& covariance() const { return covariance_; }

 private:
  VecX mean_;
  MatX covariance_;
  StateManifold manifold_;
};

}  // namespace canyon
