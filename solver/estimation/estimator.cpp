#include "solver/estimation/estimator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "solver/estimation/clock_jump.h"
#include "solver/estimation/degraded.h"
#include "solver/estimation/ekf_estimator.h"
#include "solver/estimation/fgo_estimator.h"
#include "solver/factors/non_holonomic_factor.h"
#include "solver/factors/imu_preintegration_factor.h"
#include "solver/factors/odometry_speed_factor.h"
#include "solver/factors/position_fix_factor.h"
#include "solver/factors/pseudorange_factor.h"
#include "solver/factors/yaw_rate_factor.h"
#include "solver/geodesy.h"
#include "solver/gnss/spp.h"
#include "solver/gnss/weighting.h"
#include "solver/ins/so3.h"

namespace canyon {
namespace {
// Before the first epoch at least this much IMU is kept (at most twice as much): the first
// interval needs just the sample at or before the first state, and a stream without usable GNSS
// must not grow memory for ever.
constexpr GpsNanos kImuKeptBeforeInitialization = 10 * kNanosPerSecond;

// A refused epoch: a late one is out of order, any other is the model's refusal.
EpochResult refusedEpoch(GpsNanos time, bool late, std::string reason) {
  EpochResult refused;
  refused.time = time;
  refused.late = late;
  refused.refusal = Refusal{late ? RefusalCode::OutOfOrder : RefusalCode::RejectedByModel, std::move(reason)};
  return refused;
}

}  // namespace

std::string_view estimatorName(EstimatorKind k) {
  switch (k) {
    case EstimatorKind::EkfLc: return "ekf-lc";
    case EstimatorKind::EkfTc: return "ekf-tc";
    case EstimatorKind::FgoLc: return "fgo-lc";
    case EstimatorKind::FgoTc: return "fgo-tc";
  }
  return "?";
}

std::optional<EstimatorKind> parseEstimatorKind(std::string_view name) {
  for (EstimatorKind k : kAllEstimators)
    if (estimatorName(k) == name) return k;
  return std::nullopt;
}

Estimator::Estimator(EstimatorKind kind, const EstimatorOptions& options) : kind_(kind), options_(options) {
  if (options_.gnss.pseudorange_loss.kind == LossKind::Mixture) mixture_.emplace(options_.gnss.pseudorange_mixture);
  // Without the IMU there is nothing to mechanise: the constant-velocity model of the GNSS state.
  if (options_.use_imu && options_.imu.mechanisation == ImuMechanisation::Strapdown) {
    options_.imu_noise.validate();
    alignment_.emplace(options_.alignment);
  }
}

int Estimator::stateDimension() const {
  return strapdown() ? StateLayout::strapdownDimension(coupling()) : StateLayout::dimension(coupling());
}

StateManifold Estimator::stateManifold() const {
  if (!strapdown()) return {};
  return insStateManifold(coupling());
}

std::optional<AntennaOffset> Estimator::antennaOffset() const {
  if (!strapdown() || options_.imu.lever_arm.isZero()) return std::nullopt;
  return AntennaOffset{StateLayout::attitudeIndex(coupling()), options_.imu.lever_arm};
}

std::unique_ptr<Estimator> Estimator::create(EstimatorKind kind, const EstimatorOptions& options) {
  if (isFactorGraph(kind)) return std::make_unique<FgoEstimator>(kind, options);
  return std::make_unique<EkfEstimator>(kind, options);
}

std::optional<Refusal> Estimator::addImu(const ImuSample& s) {
  if (!s.specific_force.allFinite() || !s.angular_rate.allFinite())
    return Refusal{RefusalCode::InvalidValue, "IMU sample is not finite"};
  if (s.orientation && (!s.orientation->coeffs().allFinite() || std::abs(s.orientation->norm() - 1.0) > 1e-3))
    return Refusal{RefusalCode::InvalidValue, "IMU orientation is not a unit quaternion"};
  if (!imu_.empty() && s.time <= imu_.back().time)
    return Refusal{RefusalCode::OutOfOrder, "IMU sample time is not after the previous sample"};
  if (initialized_ && s.time < last_epoch_time_)
    return Refusal{RefusalCode::OutOfOrder, "IMU sample is older than the last processed epoch"};
  if (options_.use_imu) {
    imu_.push_back(s);
    stuck_imu_.add(s);
  }
  // Pruned once the oldest sample is twice the span old, not at every sample: erasing the front
  // of the buffer moves all of it, which at every sample of a fast IMU would cost O(n) each. The
  // alignment takes what is pruned first (it then runs ahead of the epochs, which only happens
  // when the GNSS lags the IMU by more than the span).
  if (!initialized_ && imu_.size() > 1 && imu_.front().time < s.time - 2 * kImuKeptBeforeInitialization) {
    if (alignment_) feedAlignmentThrough(s.time - kImuKeptBeforeInitialization);
    pruneImu(s.time - kImuKeptBeforeInitialization);
  }
  return std::nullopt;
}

std::optional<Refusal> Estimator::addOdometry(const OdometrySample& s) {
  if (initialized_ && s.time < last_epoch_time_)
    return Refusal{RefusalCode::OutOfOrder, "odometry sample is older than the last processed epoch"};
  if (auto refused = odometry_.add(s)) return refused;
  if (!initialized_) odometry_.prune(s.time - kImuKeptBeforeInitialization);
  return std::nullopt;
}

std::vector<FactorPtr> Estimator::odometryFactors(GpsNanos time, const Vec3& anchor) const {
  const OdometryOptions& o = options_.odometry;
  std::vector<FactorPtr> out;
  if (!o.enabled || odometry_.empty()) return out;
  const auto seconds = [](double s) { return static_cast<GpsNanos>(std::llround(s * kNanosPerSecond)); };
  const std::optional<OdometrySample> now = odometry_.at(time, seconds(o.max_age_s));
  if (!now) return out;
  out.push_back(std::make_shared<OdometrySpeedFactor>(time, now->speed, now->speed_variance));
  if (initialized_ && std::abs(now->speed) >= o.min_speed) {
    const std::optional<OdometrySample> before = odometry_.at(last_epoch_time_, seconds(o.max_age_s));
    const auto turn = odometry_.turnBetween(last_epoch_time_, time, seconds(o.max_gap_s));
    if (before && std::abs(before->speed) >= o.min_speed && turn) {
      // A filter keeps only the current state: the previous velocity enters as its filtered value.
      if (isFactorGraph(kind_))
        out.push_back(std::make_shared<YawRateFactor>(last_epoch_time_, time, anchor, turn->turn, turn->variance,
                                                      o.min_speed));
      else
        out.push_back(std::make_shared<YawRateFactor>(time, newestState().segment<3>(StateLayout::kVelocity),
                                                      newestVelocityCovariance(), anchor, turn->turn, turn->variance,
                                                      o.min_speed));
    }
  }
  if (o.non_holonomic) {
    // The vehicle's left and up axes: from the AHRS attitude when the IMU gives one; otherwise
    // only up, taken as the local vertical (a level road), since the heading is then the velocity
    // direction and the lateral velocity is zero by construction.
    const Mat3 r_gl = enuToEcefRotation(anchor);
    const ImuSample* attitude = nullptr;
    for (const ImuSample& s : imu_)
      if (s.time <= time && s.orientation) attitude = &s;
    const Vec3 measured = now->body_velocity.value_or(Vec3::Zero());
    MatX axes;
    VecX velocities;
    if (attitude) {
      const Mat3 r_eb = r_gl * attitude->orientation->toRotationMatrix();
      axes = r_eb.rightCols<2>().transpose();
      velocities = measured.tail<2>();
    } else {
      axes = r_gl.col(2).transpose();
      velocities = measured.tail<1>();
    }
    out.push_back(std::make_shared<NonHolonomicFactor>(time, axes, velocities, o.non_holonomic_sigma));
  }
  return out;
}

std::optional<Refusal> Estimator::insertEpoch(GpsNanos, const std::vector<FactorPtr>&, EpochResult&) {
  return Refusal{RefusalCode::OutOfOrder, "an EKF cannot use an epoch older than its current state"};
}

ProcessModel Estimator::transitionBetween(GpsNanos t0, GpsNanos t1, const Vec3& anchor) const {
  return makeProcessModel(coupling(), integrateImu(imu_, t0, t1, options_.imu), anchor, options_.process);
}

ins::ImuIntervals Estimator::strapdownIntervals(GpsNanos t0, GpsNanos t1) const {
  const double max_gap = options_.imu.max_gap_s;
  if (imu_.empty() || imu_.back().time >= t1 || t1 <= t0) return ins::intervalsBetween(imu_, t0, t1, max_gap);
  const ImuSample& last = imu_.back();
  if (secondsBetween(last.time, t1) > max_gap) {
    ins::ImuIntervals out;
    out.refusal = Refusal{RefusalCode::BadCount, fmt::format("IMU interval [{}, {}] ns: the newest IMU sample ({} ns) is "
                                                             "{:.3f} s older than its end, over {:.3f} s",
                                                             t0, t1, last.time, secondsBetween(last.time, t1), max_gap)};
    return out;
  }
  ins::ImuIntervals out;
  if (last.time > t0) out = ins::intervalsBetween(imu_, t0, last.time, max_gap);
  if (!out.refusal) out.intervals.push_back({last.specific_force, last.angular_rate, secondsBetween(std::max(t0, last.time), t1)});
  return out;
}

std::optional<GpsNanos> Estimator::oldestBufferedImu() const {
  if (imu_.empty()) return std::nullopt;
  return imu_.front().time;
}

void Estimator::pruneImu(GpsNanos before) {
  // Keep the last sample at or before `before`: it holds at the start of the next interval.
  size_t first = 0;
  while (first + 1 < imu_.size() && imu_[first + 1].time <= before) ++first;
  imu_.erase(imu_.begin(), imu_.begin() + static_cast<long>(first));
}

OrRefusal<std::vector<FactorPtr>> Estimator::pseudorangeFactors(const PseudorangeEpoch& epoch, StateKey key,
                                                                const Vec3& position) const {
  std::vector<FactorPtr> out;
  int skipped_low = 0, skipped_bad = 0;
  for (const SatelliteObservation& obs : epoch.observations) {
    if (!std::isfinite(obs.pseudorange) || !obs.sat_position.allFinite() || !std::isfinite(obs.cn0) || obs.cn0 < 0) {
      ++skipped_bad;
      continue;
    }
    // The adapter's elevation when it gave one, else from the predicted receiver position.
    const double elevation = obs.elevation != 0.0 ? obs.elevation : lookAngles(position, obs.sat_position).elevation;
    if (elevation < options_.gnss.min_elevation) { ++skipped_low; continue; }
    const double variance = pseudorangeVariance(elevation, obs.cn0, options_.gnss.pseudorange);
    auto f = std::make_shared<PseudorangeFactor>(key, obs, variance, antennaOffset());
    f->setLoss(mixture_ ? mixture_->lossFor(obs.system) : options_.gnss.pseudorange_loss);
    out.push_back(std::move(f));
  }
  if (out.empty())
    return Refusal{RefusalCode::BadCount, "no usable pseudorange (" + std::to_string(skipped_low) +
                                              " below the elevation mask, " + std::to_string(skipped_bad) +
                                              " not finite)"};
  return out;
}

EpochResiduals Estimator::residualsAt(const VecX& state, const std::vector<FactorPtr>& factors) const {
  EpochResiduals r;
  VecX error;
  double sum = 0;
  for (const FactorPtr& f : factors) {
    if (f->keys().size() != 1) continue;  // a factor between two epochs has no residual of this one alone
    f->evaluate({&state}, error, nullptr);
    if (auto* pr = dynamic_cast<const PseudorangeFactor*>(f.get())) {
      r.satellites.push_back(
          {pr->observation().system, pr->observation().prn, -error(0), pr->sigma(), f->robustWeighting({&state}).weight});
      sum += -error(0);
    } else if (dynamic_cast<const PositionFixFactor*>(f.get())) {
      r.fix = -error.head<3>();
      r.lc_norm = r.fix.norm();
      const Mat3 w = f->sqrtInformation().topLeftCorner<3, 3>();
      r.fix_covariance = (w.transpose() * w).inverse();
    }
  }
  if (!r.satellites.empty()) r.tc_mean = sum / static_cast<double>(r.satellites.size());
  return r;
}

Estimator::FirstState Estimator::firstState(const Vec3& position, const std::array<double, kNumSystems>* clocks,
                                            const std::array<bool, kNumSystems>* present,
                                            const AlignedStart* aligned) const {
  const int n = stateDimension();
  const InitialUncertainty& u = options_.initial;
  FirstState f{VecX::Zero(n), VecX(n)};
  f.mean.segment<3>(StateLayout::kPosition) = position;
  f.sigmas.segment<3>(StateLayout::kPosition).setConstant(u.position_sigma);
  f.sigmas.segment<3>(StateLayout::kVelocity).setConstant(u.velocity_sigma);
  f.sigmas.segment<3>(StateLayout::kAccelBias).setConstant(u.accel_bias_sigma);
  if (coupling() == Coupling::Tight) {
    // A constellation absent at start gets the mean of the others' clocks (inter-system biases
    // are small next to the receiver clock) with a wide sigma.
    double sum = 0;
    int count = 0;
    for (int s = 0; s < kNumSystems; ++s)
      if ((*present)[s]) { sum += (*clocks)[s]; ++count; }
    const double mean = count > 0 ? sum / count : 0.0;
    for (int s = 0; s < kNumSystems; ++s) {
      f.mean(StateLayout::kClock + s) = (*present)[s] ? (*clocks)[s] : mean;
      f.sigmas(StateLayout::kClock + s) = (*present)[s] ? u.clock_sigma : u.absent_clock_sigma;
    }
    f.sigmas(StateLayout::kClockDrift) = u.clock_drift_sigma;
  }
  if (aligned) {
    const int a = StateLayout::attitudeIndex(coupling()), g = StateLayout::gyroBiasIndex(coupling());
    f.mean.segment<3>(StateLayout::kPosition) = position - aligned->attitude * options_.imu.lever_arm;
    f.mean.segment<3>(StateLayout::kVelocity) = aligned->velocity;
    f.mean.segment<3>(a) = ins::logMap(aligned->attitude);
    f.mean.segment<3>(g) = aligned->gyro_bias;
    f.sigmas.segment<3>(a) = aligned->attitude_sigmas;
    f.sigmas.segment<3>(g) = aligned->gyro_bias_sigmas;
  }
  return f;
}

void Estimator::feedAlignmentThrough(GpsNanos time) {
  auto it = std::upper_bound(imu_.begin(), imu_.end(), alignment_fed_through_,
                             [](GpsNanos t, const ImuSample& s) { return t < s.time; });
  for (; it != imu_.end() && it->time <= time; ++it) {
    alignment_->addImu(*it);
    alignment_fed_through_ = it->time;
  }
}

OrRefusal<AlignedStart> Estimator::alignAt(GpsNanos time, const Vec3& antenna, const Mat3& covariance) {
  feedAlignmentThrough(time);
  // The alignment compares distances travelled with the noise of the positions (per axis).
  const double sigma = std::sqrt(std::max(0.0, covariance.trace() / 3));
  auto start = alignment_->addPosition(time, antenna, sigma);
  if (!start) return Refusal{RefusalCode::RejectedByModel, "strapdown INS not aligned yet: waiting for " +
                                                               alignment_->waitingFor()};
  return *start;
}

EpochResult Estimator::processMeasurements(GpsNanos time, std::vector<FactorPtr> factors, const FirstState* first) {
  EpochResult result;
  const auto start = std::chrono::steady_clock::now();
  const StateKey key = time;
  std::optional<ProcessModel> transition;
  const Vec3 anchor = first ? Vec3(first->mean.segment<3>(StateLayout::kPosition))
                            : Vec3(newestState().segment<3>(StateLayout::kPosition));
  for (FactorPtr& f : odometryFactors(time, anchor)) factors.push_back(std::move(f));
  const bool initialized_before = initialized_;
  if (!initialized_) {
    initializeState(key, time, first->mean, first->sigmas);
    initialized_ = true;
  } else if (!strapdown()) {  // a strapdown backend predicts from strapdownIntervals() itself
    const ImuIncrement inc = integrateImu(imu_, last_epoch_time_, time, options_.imu);
    transition = makeProcessModel(coupling(), inc, newestState().segment<3>(StateLayout::kPosition), options_.process);
    result.used_imu = transition->used_imu;
  }
  const GpsNanos previous_epoch = initialized_before ? last_epoch_time_ : time;
  processEpoch(key, time, transition, factors, result);
  if (mixture_) {
    // At the real-time estimate: residuals the model has not yet pulled in (a smoothed estimate
    // is partly the model's own doing, and fitting to it narrows the model on itself).
    mixture_->setEpoch(time, result.newest.state, factors);
    mixture_->refit();
  }
  last_epoch_time_ = time;
  pruneImu(imuNeededFrom());
  odometry_.prune(time);
  result.time = time;
  result.aligned = strapdown();
  result.residuals = residualsAt(result.newest.state, factors);
  result.degraded = degradedReasons(result, previous_epoch);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::uint32_t Estimator::degradedReasons(const EpochResult& result, GpsNanos previous_epoch) const {
  std::uint32_t reasons = 0;
  if (toSeconds(result.time - previous_epoch) > kGnssGapS) reasons |= degraded::kGnssGap;
  bool rejected = result.excluded > 0;
  for (const SatelliteResidual& s : result.residuals.satellites) rejected = rejected || s.weight < kDownWeighted;
  if (rejected) reasons |= degraded::kMeasurementsRejected;
  if (options_.use_imu && stuck_imu_.stuck()) reasons |= degraded::kImuStuck;
  if (!result.solve_problem.empty() || !result.converged) reasons |= degraded::kSolveProblem;
  return reasons;
}

PseudorangeEpoch Estimator::withoutClockJumps(const PseudorangeEpoch& epoch) const {
  PseudorangeEpoch out = epoch;
  for (SatelliteObservation& o : out.observations) o.pseudorange -= clock_jump_m_;
  return out;
}

EpochResult Estimator::processLate(GpsNanos time, std::vector<FactorPtr> factors) {
  EpochResult result;
  result.late = true;
  result.time = time;
  const auto start = std::chrono::steady_clock::now();
  if (const auto refusal = insertEpoch(time, factors, result))
    return refusedEpoch(time, true, "late epoch (older than the newest state) not used: " + refusal->reason);
  result.inserted = true;
  result.aligned = strapdown();
  pruneImu(imuNeededFrom());
  for (const StateEstimate& s : result.window)
    if (s.key == time) result.residuals = residualsAt(s.state, factors);
  result.degraded = degradedReasons(result, time);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

EpochResult Estimator::addPseudoranges(const PseudorangeEpoch& received) {
  const PseudorangeEpoch epoch = withoutClockJumps(received);
  const auto refused = [&](std::string reason) { return refusedEpoch(epoch.time, false, std::move(reason)); };
  if (coupling() != Coupling::Tight) return refused("pseudoranges are not used by a loosely coupled estimator");
  if (initialized_ && epoch.time == last_epoch_time_) return refused("epoch time equals the previous epoch's (duplicate)");
  if (initialized_ && epoch.time < last_epoch_time_) {
    auto factors = pseudorangeFactors(epoch, epoch.time, newestState().segment<3>(StateLayout::kPosition));
    if (!factors) return refusedEpoch(epoch.time, true, factors.refusal().reason);
    return processLate(epoch.time, std::move(factors).value());
  }
  std::optional<FirstState> first;
  Vec3 position;
  if (!initialized_) {
    const auto spp = solveSpp(epoch, SppOptions{});
    if (!spp) return refused("waiting for a first single-point solution: " + spp.refusal().reason);
    std::optional<AlignedStart> aligned;
    if (strapdown()) {
      auto start = alignAt(epoch.time, spp->position, spp->position_covariance);
      if (!start) return refused(start.refusal().reason);
      aligned = *start;
    }
    first = firstState(spp->position, &spp->clock_bias, &spp->system_present, aligned ? &*aligned : nullptr);
    position = spp->position;
  } else {
    position = newestState().segment<3>(StateLayout::kPosition);
  }
  auto factors = pseudorangeFactors(epoch, epoch.time, position);
  if (!factors) return refused(factors.refusal().reason);
  std::uint32_t reasons = 0;
  if (initialized_) {
    // The residuals at the newest state show a jump of the receiver clock since it.
    if (const double jump = receiverClockJump(residualsAt(newestState(), factors.value())); jump != 0) {
      clock_jump_m_ += jump;
      factors = pseudorangeFactors(withoutClockJumps(received), epoch.time, position);
      if (!factors) return refused(factors.refusal().reason);
      reasons |= degraded::kClockJump;
    }
  }
  std::set<GnssSystem> systems;
  for (const SatelliteObservation& o : epoch.observations) systems.insert(o.system);
  if (factors.value().size() < 3 + systems.size()) reasons |= degraded::kFewSatellites;
  EpochResult result = processMeasurements(epoch.time, std::move(factors).value(), first ? &*first : nullptr);
  result.degraded |= reasons;
  return result;
}

EpochResult Estimator::addFix(const PositionFix& fix) {
  const auto refused = [&](std::string reason) { return refusedEpoch(fix.time, false, std::move(reason)); };
  if (coupling() != Coupling::Loose) return refused("position fixes are not used by a tightly coupled estimator");
  if (initialized_ && fix.time == last_epoch_time_) return refused("fix time equals the previous epoch's (duplicate)");
  if (!fix.position.allFinite()) return refused("fix position is not finite");
  Mat3 cov;
  const bool has_cov = fix.covariance && fix.covariance->allFinite() && fix.covariance->llt().info() == Eigen::Success;
  if (options_.gnss.use_fix_covariance && has_cov) {
    cov = *fix.covariance;
  } else if (fix.hdop > 0 && std::isfinite(fix.hdop)) {
    cov = Mat3::Identity() * std::pow(fix.hdop * options_.gnss.s_uere, 2);  // (11)
  } else if (has_cov) {
    cov = *fix.covariance;
  } else {
    return refused("fix has neither an HDOP nor a valid covariance");
  }
  auto f = std::make_shared<PositionFixFactor>(fix.time, fix.position, cov, antennaOffset());
  f->setLoss(options_.gnss.fix_loss);
  if (initialized_ && fix.time < last_epoch_time_) return processLate(fix.time, {f});
  std::optional<FirstState> first;
  if (!initialized_ && strapdown()) {
    auto start = alignAt(fix.time, fix.position, cov);
    if (!start) return refused(start.refusal().reason);
    first = firstState(fix.position, nullptr, nullptr, &*start);
  } else if (!initialized_) {
    first = firstState(fix.position, nullptr, nullptr, nullptr);
  }
  return processMeasurements(fix.time, {f}, first ? &*first : nullptr);
}

}  // namespace canyon
