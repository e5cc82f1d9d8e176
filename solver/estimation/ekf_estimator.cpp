#include "solver/estimation/ekf_estimator.h"

#include "solver/estimation/attitude_estimate.h"
#include "solver/estimation/strapdown_prediction.h"

namespace canyon {

void EkfEstimator::initializeState(StateKey key, GpsNanos time, const VecX& mean, const VecX& sigmas) {
  ekf_.initialize(mean, sigmas.array().square().matrix().asDiagonal());
  ekf_.setManifold(stateManifold());
  key_ = key;
  time_ = time;
}

bool EkfEstimator::predictStrapdown(Ekf& ekf, GpsNanos time) const {
  const ins::ImuIntervals imu = strapdownIntervals(time_, time);
  const double dt = secondsBetween(time_, time);
  bool used = false;
  ekf.predictWith([&](VecX& mean, MatX& covariance) {
    used = predictOverInterval(coupling(), imu, dt, options().imu_noise, options().process, mean, covariance);
  });
  return used;
}

std::optional<StateEstimate> EkfEstimator::predictedAt(GpsNanos time) const {
  if (!initialized() || time <= time_) return std::nullopt;
  Ekf ekf = ekf_;
  if (strapdown()) predictStrapdown(ekf, time);
  else ekf.predict(transitionBetween(time_, time, ekf.mean().segment<3>(StateLayout::kPosition)));
  return estimateOf(ekf, time, time);
}

void EkfEstimator::processEpoch(StateKey key, GpsNanos time, const std::optional<ProcessModel>& transition,
                                const std::vector<FactorPtr>& measurements, EpochResult& result) {
  if (strapdown()) {
    if (time != time_) result.used_imu = predictStrapdown(ekf_, time);
  } else if (transition) {
    ekf_.predict(*transition);
  }
  const EkfUpdateSummary s = ekf_.update(measurements, options().ekf_consistency);
  key_ = key;
  time_ = time;
  result.iterations = 1;
  result.excluded = s.excluded;
  if (!s.ok) result.solve_problem = "innovation covariance not positive definite; update skipped";
  result.newest = current();
  result.window = {result.newest};
}

StateEstimate EkfEstimator::estimateOf(const Ekf& ekf, StateKey key, GpsNanos time) const {
  StateEstimate e{key, time, ekf.mean(), Mat3::Zero()};
  setCovarianceBlocks(e, ekf.covariance(), coupling());
  return e;
}

std::vector<StateEstimate> EkfEstimator::heldStates() const {
  if (!initialized()) return {};
  return {current()};
}

}  // namespace canyon
