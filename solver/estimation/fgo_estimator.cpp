#include "solver/estimation/fgo_estimator.h"

#include "solver/factors/prior_factor.h"
#include "solver/factors/transition_factor.h"
#include "solver/estimation/smoother_factory.h"

namespace canyon {

FgoEstimator::FgoEstimator(EstimatorKind kind, const EstimatorOptions& options)
    : Estimator(kind, options), smoother_(makeSmoother(options)) {}

void FgoEstimator::initializeState(StateKey key, GpsNanos time, const VecX& mean, const VecX& sigmas) {
  smoother_->addState(key, time, mean);
  smoother_->addFactor(std::make_shared<PriorFactor>(key, mean, sqrtInformationFromSigmas(sigmas)));
}

void FgoEstimator::processEpoch(StateKey key, GpsNanos time, const std::optional<ProcessModel>& transition,
                                const std::vector<FactorPtr>& measurements, EpochResult& result) {
  if (transition) {
    // The new state starts at the prediction from the newest estimate, as the EKF's does.
    const StateKey previous = smoother_->newestKey();
    const VecX predicted = transition->F * smoother_->value(previous) + transition->u;
    smoother_->addState(key, time, predicted);
    smoother_->addFactor(std::make_shared<TransitionFactor>(previous, key, *transition));
  }
  for (const FactorPtr& f : measurements) smoother_->addFactor(f);
  const SmootherSummary s = smoother_->update();
  result.iterations = s.iterations;
  result.rank_deficiency = s.rank_deficiency;
  if (!s.error.empty()) result.reason = s.error;
  for (const DepartedState& d : smoother_->takeDeparted()) result.departed.push_back({d.key, d.time, d.value, {}});
  for (StateEstimate& d : result.departed) d.position_covariance.setConstant(std::numeric_limits<double>::quiet_NaN());
  result.window = heldStates();
  result.newest = result.window.back();
  result.newest.position_covariance =
      smoother_->marginalCovariance(key).block<3, 3>(StateLayout::kPosition, StateLayout::kPosition);
  result.window.back() = result.newest;
}

std::vector<StateEstimate> FgoEstimator::heldStates() const {
  std::vector<StateEstimate> out;
  for (StateKey k : smoother_->activeKeys()) {
    StateEstimate e{k, smoother_->time(k), smoother_->value(k), {}};
    e.position_covariance.setConstant(std::numeric_limits<double>::quiet_NaN());
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace canyon
