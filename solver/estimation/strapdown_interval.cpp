#include "solver/estimation/strapdown_interval.h"

#include <stdexcept>
#include <string>

#include "solver/factors/bias_random_walk_factor.h"
#include "solver/factors/clock_random_walk_factor.h"
#include "solver/ins/so3.h"

namespace canyon {
namespace {

using L = StateLayout;

Refusal refused(const StrapdownIntervalInput& in, RefusalCode code, const std::string& why) {
  return Refusal{code, "strapdown interval from state " + std::to_string(in.from) + " to " + std::to_string(in.to) +
                           ": " + why};
}

}  // namespace

std::vector<FactorPtr> StrapdownInterval::factors() const {
  std::vector<FactorPtr> out{preintegration, bias_random_walk};
  if (clock_random_walk) out.push_back(clock_random_walk);
  return out;
}

OrRefusal<StrapdownInterval> strapdownInterval(const StrapdownIntervalInput& in) {
  const int dim = L::strapdownDimension(in.coupling);
  if (!in.from_state || (!in.imu && !in.intervals))
    return refused(in, RefusalCode::InvalidValue, "no state i or no IMU samples given");
  const VecX& x = *in.from_state;
  if (x.size() != dim)
    return refused(in, RefusalCode::InvalidValue, "state i has " + std::to_string(x.size()) + " entries, the " +
                                                      std::string(couplingName(in.coupling)) + " strapdown state " +
                                                      std::to_string(dim));
  if (!x.allFinite()) return refused(in, RefusalCode::InvalidValue, "state i is not finite");
  ins::ImuIntervals cut;
  if (!in.intervals) cut = ins::intervalsBetween(*in.imu, in.from_time, in.to_time);
  const ins::ImuIntervals& imu = in.intervals ? *in.intervals : cut;
  if (imu.refusal) return refused(in, imu.refusal->code, imu.refusal->reason);
  if (imu.intervals.size() < 2)
    return refused(in, RefusalCode::BadCount, "fewer than two IMU intervals between the states");

  const ins::ImuBias bias{x.segment<3>(L::kAccelBias), x.segment<3>(L::gyroBiasIndex(in.coupling))};
  const ins::NavState from{ins::expMap(x.segment<3>(L::attitudeIndex(in.coupling))), x.segment<3>(L::kVelocity),
                           x.segment<3>(L::kPosition)};
  const Vec3 gravitation = ins::gravitationEcef(from.position);
  StrapdownInterval out;
  try {
    ins::ImuPreintegration pim(bias, in.noise);
    pim.add(imu.intervals);
    out.bias_random_walk = std::make_shared<BiasRandomWalkFactor>(in.from, in.to, pim.dt(), in.noise, in.coupling);
    if (in.coupling == Coupling::Tight)
      out.clock_random_walk = std::make_shared<ClockRandomWalkFactor>(in.from, in.to, pim.dt(), in.process);
    out.preintegration = std::make_shared<ImuPreintegrationFactor>(in.from, in.to, pim, gravitation, in.coupling);
  } catch (const std::invalid_argument& e) {
    return refused(in, RefusalCode::InvalidValue, e.what());
  }

  const ins::NavState to = ins::predict(from, out.preintegration->preintegration(), bias, gravitation);
  out.predicted = x;
  out.predicted.segment<3>(L::kPosition) = to.position;
  out.predicted.segment<3>(L::kVelocity) = to.velocity;
  out.predicted.segment<3>(L::attitudeIndex(in.coupling)) = ins::logMap(to.attitude);
  if (in.coupling == Coupling::Tight)
    out.predicted.segment<kNumSystems>(L::kClock).array() += x(L::kClockDrift) * out.preintegration->preintegration().dt();
  return out;
}

}  // namespace canyon
