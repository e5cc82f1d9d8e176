#pragma once
// EKF-LC / EKF-TC: one prediction and one linearisation per epoch. With imu.mechanisation
// strapdown it is the error-state EKF (strapdown_prediction.h): the prediction mechanises every
// IMU interval between the epochs, the update retracts the attitude on SO(3).
#include "solver/estimation/ekf.h"
#include "solver/estimation/estimator.h"

namespace canyon {

class EkfEstimator final : public Estimator {
 public:
  EkfEstimator(EstimatorKind kind, const EstimatorOptions& options) : Estimator(kind, options) {}
  std::vector<StateEstimate> heldStates() const override;
  std::optional<StateEstimate> predictedAt(GpsNanos time) const override;

 protected:
  void initializeState(StateKey key, GpsNanos time, const VecX& mean, const VecX& sigmas) override;
  void processEpoch(StateKey key, GpsNanos time, const std::optional<ProcessModel>& transition,
                    const std::vector<FactorPtr>& measurements, EpochResult& result) override;
  VecX newestState() const override { return ekf_.mean(); }
  Mat3 newestVelocityCovariance() const override {
    return ekf_.covariance().block<3, 3>(StateLayout::kVelocity, StateLayout::kVelocity);
  }

 private:
  // Strapdown: `ekf` from the current state's time to `time` over the IMU between (constant
  // velocity when the IMU does not cover it). Returns whether the IMU was used.
  bool predictStrapdown(Ekf& ekf, GpsNanos time) const;
  StateEstimate estimateOf(const Ekf& ekf, StateKey key, GpsNanos time) const;
  StateEstimate current() const { return estimateOf(ekf_, key_, time_); }
  Ekf ekf_;
  StateKey key_ = 0;
  GpsNanos time_ = 0;
};

}  // namespace canyon
