#include "solver/estimation/fgo_estimator.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>
#include <stdexcept>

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
    const VecX& previous_value = smoother_->value(previous);
    const VecX predicted = transition->F * previous_value + transition->u;
    auto factor = std::make_shared<TransitionFactor>(previous, key, *transition);
    transitions_[key] = Transition{factor, previous_value.segment<3>(StateLayout::kPosition)};
    smoother_->addState(key, time, predicted);
    smoother_->addFactor(std::move(factor));
  }
  for (const FactorPtr& f : measurements) smoother_->addFactor(f);
  const MatX covariance = solveAndReport(result);
  // The filtered record keeps the factors on this state alone (a yaw-rate factor also ties the
  // previous one): filteredInsertion linearises them at one state.
  std::vector<FactorPtr> own;
  for (const FactorPtr& f : measurements)
    if (f->keys().size() == 1) own.push_back(f);
  filtered_[key] = Filtered{result.newest.state, covariance, std::move(own)};
}

FgoEstimator::Filtered FgoEstimator::filteredInsertion(const Filtered& previous, const ProcessModel& into,
                                                       const std::vector<FactorPtr>& measurements) const {
  Filtered out;
  out.value = into.F * previous.value + into.u;
  const VecX q = into.sigmas.array().square().matrix();
  const MatX predicted_covariance = into.F * previous.covariance * into.F.transpose() + MatX(q.asDiagonal());
  const MatX prior_information = predicted_covariance.inverse();
  const VecX predicted = out.value;
  const SmootherOptions& o = options().smoother;
  MatX h = prior_information;
  for (int it = 0; it < o.max_iterations; ++it) {
    h = prior_information;
    VecX g = prior_information * (out.value - predicted);
    for (const FactorPtr& f : measurements) {
      const Linearization lin = f->linearize({&out.value});
      h += lin.jacobians[0].transpose() * lin.jacobians[0];
      g += lin.jacobians[0].transpose() * lin.residual;
    }
    const VecX dx = -h.ldlt().solve(g);
    if (!dx.allFinite()) break;
    out.value += dx;
    if (dx.lpNorm<Eigen::Infinity>() < o.step_tolerance) break;
  }
  out.covariance = h.inverse();
  return out;
}

std::optional<Refusal> FgoEstimator::insertEpoch(GpsNanos time, const std::vector<FactorPtr>& measurements,
                                                 EpochResult& result) {
  const std::vector<StateKey> keys = smoother_->activeKeys();  // keys are the states' times
  if (keys.empty() || time < keys.front()) {
    return Refusal{RefusalCode::OutOfOrder, "older than the window's oldest state"};
  }
  const auto after = std::upper_bound(keys.begin(), keys.end(), time);
  if (after == keys.end()) {
    return Refusal{RefusalCode::OutOfOrder, "not older than the newest state"};
  }
  const StateKey next = *after;
  const StateKey previous = *std::prev(after);
  if (previous == time) {
    return Refusal{RefusalCode::Duplicate, "the window already holds a state at this time (duplicate)"};
  }
  const auto it = transitions_.find(next);
  if (it == transitions_.end() || it->second.factor->keys() != std::vector<StateKey>{previous, next}) {
    return Refusal{RefusalCode::RejectedByModel, "no transition factor joins the states around it"};
  }
  if (const auto oldest = oldestBufferedImu(); options().use_imu && oldest && *oldest > previous) {
    return Refusal{RefusalCode::OutOfOrder, "the IMU samples around it are no longer kept (retention_s)"};
  }
  const Transition old = it->second;
  // The first half is integrated from the same state and anchor the replaced factor was: the
  // factor an in-order arrival would have made. The late state's filtered estimate is rebuilt
  // from its predecessor's (when that is no longer kept, the prediction from the current estimate
  // stands in and only the second half is anchored at it).
  const ProcessModel into = transitionBetween(previous, time, old.anchor);
  std::optional<Filtered> late;
  if (const auto f = filtered_.find(previous); f != filtered_.end()) {
    late = filteredInsertion(f->second, into, measurements);
    late->measurements = measurements;
  }
  const VecX initial = late ? late->value : VecX(into.F * smoother_->value(previous) + into.u);

  // The transitions from the late state on, re-anchored at the filtered estimates the states
  // would have had in order; the first replaces the factor joining the late state's neighbours.
  struct Rebuilt {
    StateKey from, to;
    ProcessModel model;
    Vec3 anchor;
    FactorPtr replaces;
  };
  std::vector<Rebuilt> chain;
  std::vector<std::pair<StateKey, Filtered>> refiltered;
  {
    StateKey from = time, joined = previous;
    Vec3 anchor = initial.segment<3>(StateLayout::kPosition);
    std::optional<Filtered> current = late;
    for (auto k = after; k != keys.end(); ++k) {
      const auto t = transitions_.find(*k);
      if (t == transitions_.end() || t->second.factor->keys() != std::vector<StateKey>{joined, *k}) break;
      chain.push_back(Rebuilt{from, *k, transitionBetween(from, *k, anchor), anchor, t->second.factor});
      const auto f = filtered_.find(*k);
      if (!current || f == filtered_.end()) break;  // the later transitions keep their anchors
      current = filteredInsertion(*current, chain.back().model, f->second.measurements);
      current->measurements = f->second.measurements;
      refiltered.emplace_back(*k, *current);
      anchor = current->value.segment<3>(StateLayout::kPosition);
      from = joined = *k;
    }
  }

  try {
    smoother_->removeFactor(old.factor);
  } catch (const std::logic_error& e) {
    return Refusal{RefusalCode::RejectedByModel, std::string("the smoother cannot remove a factor: ") + e.what()};
  }
  try {
    smoother_->insertState(time, time, initial);
  } catch (const std::logic_error& e) {
    smoother_->addFactor(old.factor);  // undo: the graph is as it was
    return Refusal{RefusalCode::RejectedByModel, std::string("the smoother cannot insert a state: ") + e.what()};
  }
  auto first = std::make_shared<TransitionFactor>(previous, time, into);
  transitions_[time] = Transition{first, old.anchor};
  smoother_->addFactor(std::move(first));
  for (std::size_t i = 0; i < chain.size(); ++i) {
    const Rebuilt& r = chain[i];
    if (i > 0) smoother_->removeFactor(r.replaces);  // the first one went above
    auto factor = std::make_shared<TransitionFactor>(r.from, r.to, r.model);
    transitions_[r.to] = Transition{factor, r.anchor};
    smoother_->addFactor(std::move(factor));
  }
  for (const FactorPtr& f : measurements) smoother_->addFactor(f);
  if (late) filtered_[time] = *late;
  for (auto& [k, f] : refiltered) filtered_[k] = std::move(f);
  solveAndReport(result);
  return std::nullopt;
}

MatX FgoEstimator::solveAndReport(EpochResult& result) {
  const SmootherSummary s = smoother_->update();
  result.iterations = s.iterations;
  result.converged = s.converged() || s.termination == SmootherTermination::NoStates;
  result.rank_deficiency = s.rank_deficiency;
  if (!s.error.empty()) result.solve_problem = s.error;
  for (const DepartedState& d : smoother_->takeDeparted()) {
    StateEstimate e;  // covariance left NaN: not computed for departing states
    e.key = d.key;
    e.time = d.time;
    e.state = d.value;
    result.departed.push_back(std::move(e));
  }
  result.window = heldStates();
  result.newest = result.window.back();
  MatX covariance = smoother_->marginalCovariance(smoother_->newestKey());
  result.newest.position_covariance = covariance.block<3, 3>(StateLayout::kPosition, StateLayout::kPosition);
  result.window.back() = result.newest;
  forgetOldHistory();
  return covariance;
}

GpsNanos FgoEstimator::imuNeededFrom() const {
  GpsNanos from = lastEpochTime();
  if (!smoother_->empty()) from = smoother_->time(smoother_->activeKeys().front());
  const double retention = options().retention_s;
  if (std::isfinite(retention)) from = std::max(from, lastEpochTime() - fromSeconds(retention));
  return from;
}

void FgoEstimator::forgetOldHistory() {
  // Kept as long as the smoother may restore their states (retention_s), so that a window grown
  // back can take late epochs too.
  const double retention = options().retention_s;
  if (!std::isfinite(retention) || smoother_->empty()) return;
  const GpsNanos horizon = smoother_->time(smoother_->newestKey()) - fromSeconds(retention);
  while (!transitions_.empty() && transitions_.begin()->first < horizon) transitions_.erase(transitions_.begin());
  while (!filtered_.empty() && filtered_.begin()->first < horizon) filtered_.erase(filtered_.begin());
}

std::vector<StateEstimate> FgoEstimator::heldStates() const {
  std::vector<StateEstimate> out;
  for (StateKey k : smoother_->activeKeys()) {
    StateEstimate e;  // covariance left NaN: only the newest state's is computed
    e.key = k;
    e.time = smoother_->time(k);
    e.state = smoother_->value(k);
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace canyon
