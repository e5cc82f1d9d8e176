#include "solver/estimation/fgo_estimator.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <optional>
#include <stdexcept>

#include "solver/factors/bias_random_walk_factor.h"
#include "solver/factors/clock_random_walk_factor.h"
#include "solver/factors/prior_factor.h"
#include "solver/factors/strapdown_without_imu_factor.h"
#include "solver/factors/transition_factor.h"
#include "solver/estimation/attitude_estimate.h"
#include "solver/estimation/smoother_factory.h"
#include "solver/estimation/strapdown_interval.h"
#include "solver/estimation/strapdown_prediction.h"

namespace canyon {
namespace {

// The relinearisation threshold (default 1: 1 m, 1 m/s) counts an attitude entry 100 times, so
// an attitude is relinearised once it moved 0.01 rad: the preintegration's velocity residual
// rotates the velocity change and gravity (~10 m/s per 1 s interval) by the attitude, and the
// linearisation leaves (0.01)^2 / 2 of that, 5e-4 m/s, under the consumer IMU's 8e-4 m/s per
// second of velocity random walk (docs/models.md, "FGO with the strapdown INS").
constexpr double kAttitudeRelinearizationWeight = 100;

}  // namespace

FgoEstimator::FgoEstimator(EstimatorKind kind, const EstimatorOptions& options)
    : Estimator(kind, options),
      manifold_(strapdown() ? stateManifold().withRotationWeight(kAttitudeRelinearizationWeight) : StateManifold{}),
      smoother_(makeSmoother(options)) {}

void FgoEstimator::initializeState(StateKey key, GpsNanos time, const VecX& mean, const VecX& sigmas) {
  if (!strapdown()) {
    smoother_->addState(key, time, mean);
    smoother_->addFactor(std::make_shared<PriorFactor>(key, mean, sqrtInformationFromSigmas(sigmas)));
    return;
  }
  smoother_->addState(key, time, mean, manifold_);
  smoother_->addFactor(std::make_shared<PriorFactor>(key, mean, sqrtInformationFromSigmas(sigmas), manifold_));
}

FgoEstimator::Link FgoEstimator::strapdownLink(StateKey from, GpsNanos from_time, StateKey to, GpsNanos to_time,
                                               const VecX& anchor) const {
  Link out;
  out.dt = secondsBetween(from_time, to_time);
  out.imu = strapdownIntervals(from_time, to_time);
  if (!out.imu.refusal) {
    StrapdownIntervalInput in;
    in.from = from;
    in.to = to;
    in.from_time = from_time;
    in.to_time = to_time;
    in.from_state = &anchor;
    in.intervals = &out.imu;
    in.noise = options().imu_noise;
    in.process = options().process;
    in.coupling = coupling();
    const OrRefusal<StrapdownInterval> interval = strapdownInterval(in);
    if (interval) {
      out.factors = interval->factors();
      out.predicted = interval->predicted;
      out.used_imu = true;
      return out;
    }
    out.imu.refusal = interval.refusal();  // e.g. a single IMU interval: no preintegration covariance
  }
  // The IMU does not cover the interval: constant velocity, as the ES-EKF predicts then.
  const Coupling c = coupling();
  out.factors.push_back(
      std::make_shared<StrapdownWithoutImuFactor>(from, to, out.dt, options().process, kNoImuAttitudeSigma, c));
  out.factors.push_back(std::make_shared<BiasRandomWalkFactor>(from, to, out.dt, options().imu_noise, c));
  if (c == Coupling::Tight) out.factors.push_back(std::make_shared<ClockRandomWalkFactor>(from, to, out.dt, options().process));
  out.predicted = anchor;
  MatX unused = MatX::Zero(anchor.size(), anchor.size());
  predictWithoutImu(c, out.dt, options().imu_noise, options().process, out.predicted, unused);
  return out;
}

FgoEstimator::Link FgoEstimator::linkBetween(StateKey from, GpsNanos from_time, StateKey to, GpsNanos to_time,
                                             const VecX& anchor) const {
  if (strapdown()) return strapdownLink(from, from_time, to, to_time, anchor);
  Link out;
  out.model = transitionBetween(from_time, to_time, anchor.segment<3>(StateLayout::kPosition));
  out.factors = {std::make_shared<TransitionFactor>(from, to, out.model)};
  out.predicted = out.model.F * anchor + out.model.u;
  out.used_imu = out.model.used_imu;
  return out;
}

void FgoEstimator::predictAlong(const Link& link, VecX& mean, MatX& covariance) const {
  if (strapdown()) {
    predictOverInterval(coupling(), link.imu, link.dt, options().imu_noise, options().process, mean, covariance);
    return;
  }
  mean = link.model.F * mean + link.model.u;
  const VecX q = link.model.sigmas.array().square().matrix();
  covariance = link.model.F * covariance * link.model.F.transpose() + MatX(q.asDiagonal());
}

std::optional<StateEstimate> FgoEstimator::predictedAt(GpsNanos time) const {
  if (smoother_->empty()) return std::nullopt;
  const StateKey newest = smoother_->newestKey();
  const GpsNanos from = smoother_->time(newest);
  if (time <= from) return std::nullopt;
  const VecX& value = smoother_->value(newest);
  StateEstimate out{time, time, value, Mat3::Constant(std::numeric_limits<double>::quiet_NaN())};
  if (!strapdown()) {
    const ProcessModel model = transitionBetween(from, time, value.segment<3>(StateLayout::kPosition));
    out.state = model.F * value + model.u;
    return out;
  }
  Link link;
  link.imu = strapdownIntervals(from, time);
  link.dt = secondsBetween(from, time);
  MatX covariance = smoother_->marginalCovariance(newest);
  predictAlong(link, out.state, covariance);
  setCovarianceBlocks(out, covariance, coupling());
  return out;
}

void FgoEstimator::processEpoch(StateKey key, GpsNanos time, const std::optional<ProcessModel>& transition,
                                const std::vector<FactorPtr>& measurements, EpochResult& result) {
  if (transition) {
    // The new state starts at the prediction from the newest estimate, as the EKF's does.
    const StateKey previous = smoother_->newestKey();
    const VecX& previous_value = smoother_->value(previous);
    const VecX predicted = transition->F * previous_value + transition->u;
    auto factor = std::make_shared<TransitionFactor>(previous, key, *transition);
    transitions_[key] = Transition{{factor}, previous_value};
    smoother_->addState(key, time, predicted);
    smoother_->addFactor(std::move(factor));
  } else if (strapdown() && smoother_->newestKey() != key) {
    // The strapdown interval from the newest estimate, over the IMU up to the epoch.
    const StateKey previous = smoother_->newestKey();
    const VecX previous_value = smoother_->value(previous);
    const Link link = strapdownLink(previous, smoother_->time(previous), key, time, previous_value);
    result.used_imu = link.used_imu;
    transitions_[key] = Transition{link.factors, previous_value};
    smoother_->addState(key, time, link.predicted, manifold_);
    for (const FactorPtr& f : link.factors) smoother_->addFactor(f);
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

FgoEstimator::Filtered FgoEstimator::filteredInsertion(const Filtered& previous, const Link& into,
                                                       const std::vector<FactorPtr>& measurements) const {
  Filtered out;
  out.value = previous.value;
  MatX predicted_covariance = previous.covariance;
  predictAlong(into, out.value, predicted_covariance);
  const MatX prior_information = predicted_covariance.inverse();
  const VecX predicted = out.value;
  const SmootherOptions& o = options().smoother;
  MatX h = prior_information;
  for (int it = 0; it < o.max_iterations; ++it) {
    h = prior_information;
    // On the strapdown manifold the prediction's error is on the tangent at the prediction.
    VecX g = prior_information * manifold_.localCoordinates(predicted, out.value);
    for (const FactorPtr& f : measurements) {
      const Linearization lin = f->linearize({&out.value});
      h += lin.jacobians[0].transpose() * lin.jacobians[0];
      g += lin.jacobians[0].transpose() * lin.residual;
    }
    const VecX dx = -h.ldlt().solve(g);
    if (!dx.allFinite()) break;
    manifold_.retract(out.value, dx);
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
  const auto joins = [this](StateKey to, StateKey from) {
    const auto t = transitions_.find(to);
    return t != transitions_.end() && t->second.factors.front()->keys() == std::vector<StateKey>{from, to};
  };
  if (!joins(next, previous)) {
    return Refusal{RefusalCode::RejectedByModel, "no transition factor joins the states around it"};
  }
  if (const auto oldest = oldestBufferedImu(); options().use_imu && oldest && *oldest > previous) {
    return Refusal{RefusalCode::OutOfOrder, "the IMU samples around it are no longer kept (retention_s)"};
  }
  const Transition old = transitions_.at(next);
  // The first half is integrated from the same state and anchor the replaced factors were: the
  // factors an in-order arrival would have made. The late state's filtered estimate is rebuilt
  // from its predecessor's (when that is no longer kept, the prediction from the current estimate
  // stands in and only the second half is anchored at it).
  const Link into = linkBetween(previous, previous, time, time, old.anchor);
  std::optional<Filtered> late;
  if (const auto f = filtered_.find(previous); f != filtered_.end()) {
    late = filteredInsertion(f->second, into, measurements);
    late->measurements = measurements;
  }
  VecX initial = smoother_->value(previous);
  if (late) {
    initial = late->value;
  } else {
    MatX unused = MatX::Zero(initial.size(), initial.size());
    predictAlong(into, initial, unused);
  }

  // The transitions from the late state on, re-anchored at the filtered estimates the states
  // would have had in order; the first replaces the factors joining the late state's neighbours.
  struct Rebuilt {
    StateKey to;
    Link link;
    VecX anchor;
    std::vector<FactorPtr> replaces;
  };
  std::vector<Rebuilt> chain;
  std::vector<std::pair<StateKey, Filtered>> refiltered;
  {
    StateKey from = time, joined = previous;
    VecX anchor = initial;
    std::optional<Filtered> current = late;
    for (auto k = after; k != keys.end(); ++k) {
      if (!joins(*k, joined)) break;
      chain.push_back(Rebuilt{*k, linkBetween(from, from, *k, *k, anchor), anchor, transitions_.at(*k).factors});
      const auto f = filtered_.find(*k);
      if (!current || f == filtered_.end()) break;  // the later transitions keep their anchors
      current = filteredInsertion(*current, chain.back().link, f->second.measurements);
      current->measurements = f->second.measurements;
      refiltered.emplace_back(*k, *current);
      anchor = current->value;
      from = joined = *k;
    }
  }

  try {
    smoother_->removeFactor(old.factors.front());
  } catch (const std::logic_error& e) {
    return Refusal{RefusalCode::RejectedByModel, std::string("the smoother cannot remove a factor: ") + e.what()};
  }
  for (std::size_t i = 1; i < old.factors.size(); ++i) smoother_->removeFactor(old.factors[i]);
  try {
    smoother_->insertState(time, time, initial, manifold_);
  } catch (const std::logic_error& e) {
    for (const FactorPtr& f : old.factors) smoother_->addFactor(f);  // undo: the graph is as it was
    return Refusal{RefusalCode::RejectedByModel, std::string("the smoother cannot insert a state: ") + e.what()};
  }
  transitions_[time] = Transition{into.factors, old.anchor};
  for (const FactorPtr& f : into.factors) smoother_->addFactor(f);
  for (std::size_t i = 0; i < chain.size(); ++i) {
    const Rebuilt& r = chain[i];
    if (i > 0)  // the first one's went above
      for (const FactorPtr& f : r.replaces) smoother_->removeFactor(f);
    transitions_[r.to] = Transition{r.link.factors, r.anchor};
    for (const FactorPtr& f : r.link.factors) smoother_->addFactor(f);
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
  setCovarianceBlocks(result.newest, covariance, coupling());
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
