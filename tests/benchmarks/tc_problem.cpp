#include "tc_problem.h"

#include <cmath>
#include <memory>
#include <set>
#include <stdexcept>

#include "solver/core/imu_integration.h"
#include "solver/factors/prior_factor.h"
#include "solver/factors/pseudorange_factor.h"
#include "solver/factors/transition_factor.h"
#include "solver/geodesy.h"
#include "solver/gnss/spp.h"
#include "solver/gnss/weighting.h"

namespace canyon::bench {
namespace {

// The first state as Estimator::firstState makes it: SPP position and clocks; a constellation not
// seen gets the mean of the others' clocks with a wide sigma.
void firstState(const SppSolution& spp, const InitialUncertainty& u, VecX& mean, VecX& sigmas) {
  const int n = StateLayout::kTightDim;
  mean = VecX::Zero(n);
  sigmas = VecX(n);
  mean.segment<3>(StateLayout::kPosition) = spp.position;
  sigmas.segment<3>(StateLayout::kPosition).setConstant(u.position_sigma);
  sigmas.segment<3>(StateLayout::kVelocity).setConstant(u.velocity_sigma);
  sigmas.segment<3>(StateLayout::kAccelBias).setConstant(u.accel_bias_sigma);
  double sum = 0;
  int count = 0;
  for (int s = 0; s < kNumSystems; ++s)
    if (spp.system_present[s]) { sum += spp.clock_bias[s]; ++count; }
  const double others = count > 0 ? sum / count : 0.0;
  for (int s = 0; s < kNumSystems; ++s) {
    mean(StateLayout::kClock + s) = spp.system_present[s] ? spp.clock_bias[s] : others;
    sigmas(StateLayout::kClock + s) = spp.system_present[s] ? u.clock_sigma : u.absent_clock_sigma;
  }
  sigmas(StateLayout::kClockDrift) = u.clock_drift_sigma;
}

// A mixture loss without components (the estimator fits them online) gets a fixed LOS core and
// delay component of the shape the self-tuning model fits on the urban scenario: the update's
// cost, not the fit's, is what the smoother benchmark times.
RobustLoss lossOf(const RobustLoss& configured) {
  if (configured.kind != LossKind::Mixture || configured.mixture) return configured;
  RobustLoss l = configured;
  l.mixture = std::make_shared<const std::vector<GaussianComponent>>(
      std::vector<GaussianComponent>{{0.55, 0.0, 1.0}, {0.2, -4.0, 2.5}, {0.25, -25.0, 8.0}});
  return l;
}

}  // namespace

TcProblem buildTcProblem(const std::vector<LogRecord>& records, const EstimatorOptions& options) {
  TcProblem out;
  std::vector<ImuSample> imu;
  std::optional<Vec3> truth_position;
  Vec3 anchor = Vec3::Zero();
  GpsNanos previous_time = 0;
  std::set<GnssSystem> systems;
  double satellites = 0;
  for (const LogRecord& record : records) {
    if (const auto* t = std::get_if<GroundTruth>(&record)) { truth_position = t->position; continue; }
    if (const auto* s = std::get_if<ImuSample>(&record)) { imu.push_back(*s); continue; }
    const auto* epoch = std::get_if<PseudorangeEpoch>(&record);
    if (!epoch) continue;
    TcEpoch e;
    e.key = epoch->time;
    e.time = epoch->time;
    if (out.epochs.empty()) {
      const auto spp = solveSpp(*epoch, SppOptions{});
      if (!spp) continue;
      firstState(*spp, options.initial, e.prior_mean, e.prior_sigmas);
      anchor = spp->position;
    } else {
      if (options.use_imu) {
        // Only the samples of the interval (and the one before it) are handed over.
        std::vector<ImuSample> interval;
        for (auto it = imu.rbegin(); it != imu.rend(); ++it) {
          interval.insert(interval.begin(), *it);
          if (it->time <= previous_time) break;
        }
        e.transition = makeProcessModel(Coupling::Tight, integrateImu(interval, previous_time, epoch->time, options.imu),
                                        anchor, options.process);
      } else {
        ImuIncrement none;
        none.dt = secondsBetween(previous_time, epoch->time);
        e.transition = makeProcessModel(Coupling::Tight, none, anchor, options.process);
      }
    }
    if (truth_position) anchor = *truth_position;
    for (const SatelliteObservation& obs : epoch->observations) {
      if (!std::isfinite(obs.pseudorange) || !obs.sat_position.allFinite() || !std::isfinite(obs.cn0) || obs.cn0 < 0)
        continue;
      const double elevation = obs.elevation != 0.0 ? obs.elevation : lookAngles(anchor, obs.sat_position).elevation;
      if (elevation < options.gnss.min_elevation) continue;
      auto f = std::make_shared<PseudorangeFactor>(e.key, obs, pseudorangeVariance(elevation, obs.cn0, options.gnss.pseudorange));
      f->setLoss(lossOf(options.gnss.pseudorange_loss));
      e.pseudoranges.push_back(std::move(f));
      systems.insert(obs.system);
    }
    if (e.pseudoranges.empty() && !out.epochs.empty()) continue;
    satellites += static_cast<double>(e.pseudoranges.size());
    previous_time = epoch->time;
    // Keep the IMU buffer short: the next interval needs the last sample at or before this epoch.
    while (imu.size() > 1 && imu[1].time <= previous_time) imu.erase(imu.begin());
    out.epochs.push_back(std::move(e));
  }
  if (out.epochs.empty()) throw std::runtime_error("no GNSS epoch gave a single-point solution to start from");
  out.mean_satellites = satellites / static_cast<double>(out.epochs.size());
  out.constellations = static_cast<int>(systems.size());
  return out;
}

void addEpoch(Smoother& smoother, const TcEpoch& epoch) {
  if (!epoch.transition) {
    smoother.addState(epoch.key, epoch.time, epoch.prior_mean);
    smoother.addFactor(std::make_shared<PriorFactor>(epoch.key, epoch.prior_mean, sqrtInformationFromSigmas(epoch.prior_sigmas)));
  } else {
    const StateKey previous = smoother.newestKey();
    smoother.addState(epoch.key, epoch.time, epoch.transition->F * smoother.value(previous) + epoch.transition->u);
    smoother.addFactor(std::make_shared<TransitionFactor>(previous, epoch.key, *epoch.transition));
  }
  for (const FactorPtr& f : epoch.pseudoranges) smoother.addFactor(f);
}

}  // namespace canyon::bench
