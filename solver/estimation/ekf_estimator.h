#pragma once
// EKF-LC / EKF-TC: one prediction and one linearisation per epoch.
#include "solver/estimation/ekf.h"
#include "solver/estimation/estimator.h"

namespace canyon {

class EkfEstimator final : public Estimator {
 public:
  EkfEstimator(EstimatorKind kind, const EstimatorOptions& options) : Estimator(kind, options) {}
  std::vector<StateEstimate> heldStates() const override;

 protected:
  void initializeState(StateKey key, GpsNanos time, const VecX& mean, const VecX& sigmas) override;
  void processEpoch(StateKey key, GpsNanos time, const std::optional<ProcessModel>& transition,
                    const std::vector<FactorPtr>& measurements, EpochResult& result) override;
  VecX newestState() const override { return ekf_.mean(); }
  Mat3 newestVelocityCovariance() const override {
    return ekf_.covariance().block<3, 3>(StateLayout::kVelocity, StateLayout::kVelocity);
  }

 private:
  StateEstimate current() const;
  Ekf ekf_;
  StateKey key_ = 0;
  GpsNanos time_ = 0;
};

}  // namespace canyon
