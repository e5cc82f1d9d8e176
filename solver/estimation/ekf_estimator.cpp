#include "solver/estimation/ekf_estimator.h"

namespace canyon {

void EkfEstimator::initializeState(StateKey key, GpsNanos time, const VecX& mean, const VecX& sigmas) {
  ekf_.initialize(mean, sigmas.array().square().matrix().asDiagonal());
  key_ = key;
  time_ = time;
}

void EkfEstimator::processEpoch(StateKey key, GpsNanos time, const std::optional<ProcessModel>& transition,
                                const std::vector<FactorPtr>& measurements, EpochResult& result) {
  if (transition) ekf_.predict(*transition);
  const EkfUpdateSummary s = ekf_.update(measurements, options().ekf_consistency);
  key_ = key;
  time_ = time;
  result.iterations = 1;
  result.excluded = s.excluded;
  if (!s.ok) result.solve_problem = "innovation covariance not positive definite; update skipped";
  result.newest = current();
  result.window = {result.newest};
}

StateEstimate EkfEstimator::current() const {
  return {key_, time_, ekf_.mean(), ekf_.covariance().block<3, 3>(StateLayout::kPosition, StateLayout::kPosition)};
}

std::vector<StateEstimate> EkfEstimator::heldStates() const {
  if (!initialized()) return {};
  return {current()};
}

}  // namespace canyon
