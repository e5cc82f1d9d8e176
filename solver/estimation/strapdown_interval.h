#pragma once
// What the strapdown INS puts into a factor graph between two consecutive states i and j: the
// raw IMU samples between their times preintegrated at state i's biases (with gravitation at its
// position) into an ImuPreintegrationFactor, the BiasRandomWalkFactor over the interval, for tight
// coupling the ClockRandomWalkFactor, and state j as the mechanisation predicts it from state i
// (the initial value a new state takes). States are in the StateLayout of the coupling with the
// strapdown blocks (strapdownDimension) and move on insStateManifold(coupling).
#include <vector>

#include "solver/core/estimator_options.h"
#include "solver/factors/imu_preintegration_factor.h"
#include "solver/ins/imu_interval.h"
#include "solver/or_refusal.h"

namespace canyon {

struct StrapdownInterval {
  std::shared_ptr<const ImuPreintegrationFactor> preintegration;
  FactorPtr bias_random_walk;
  FactorPtr clock_random_walk;  // tightly coupled only, else null
  VecX predicted;               // state j from state i through the preintegration

  // The factors to add to the graph (two for LC, three for TC).
  std::vector<FactorPtr> factors() const;
};

struct StrapdownIntervalInput {
  StateKey from = 0, to = 0;
  GpsNanos from_time = 0, to_time = 0;
  const VecX* from_state = nullptr;          // the estimate of state i
  const std::vector<ImuSample>* imu = nullptr;  // time-sorted raw samples spanning [from_time, to_time]
  // Or the IMU intervals already cut (Estimator::strapdownIntervals, which holds the newest sample
  // up to the epoch); used instead of imu when given.
  const ins::ImuIntervals* intervals = nullptr;
  ins::ImuNoise noise;
  ProcessNoise process;  // the clocks' random walk (TC)
  Coupling coupling = Coupling::Loose;
};

// Refused (with where and why) when state i is missing or of another size, its values are not
// finite, neither samples nor intervals are given, the samples do not cover the interval without gaps (ins::intervalsBetween), fewer than
// two IMU intervals fall into it, or a noise value is invalid.
OrRefusal<StrapdownInterval> strapdownInterval(const StrapdownIntervalInput& in);

}  // namespace canyon
