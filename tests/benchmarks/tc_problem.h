#pragma once
// The factor stream of FGO-TC over a log, built once so that every solver under test gets the
// identical problem (the very same factor objects): the first state's prior from single-point
// positioning, then per GNSS epoch the transition (every IMU sample between the epochs
// integrated, anchored at the reference trajectory so that it does not depend on any solver's
// estimate) and one pseudorange factor per usable satellite, weighted by (17). The recipe is
// FgoEstimator's, with the same solver functions.
#include <optional>
#include <vector>

#include "solver/core/estimator_options.h"
#include "solver/core/process_model.h"
#include "solver/core/smoother.h"
#include "solver/log/log_record.h"

namespace canyon::bench {

struct TcEpoch {
  StateKey key = 0;                        // the epoch time, as FgoEstimator keys its states
  GpsNanos time = 0;
  std::optional<ProcessModel> transition;  // from the previous epoch (absent for the first)
  VecX prior_mean, prior_sigmas;           // first epoch only
  std::vector<FactorPtr> pseudoranges;
};

struct TcProblem {
  std::vector<TcEpoch> epochs;
  double mean_satellites = 0;  // pseudorange factors per epoch
  int constellations = 0;      // systems seen
};

// Throws std::runtime_error when no epoch gives a single-point solution to start from.
TcProblem buildTcProblem(const std::vector<LogRecord>& records, const EstimatorOptions& options);

// Adds one epoch the way FgoEstimator does: the new state starts at the prediction from the
// smoother's newest estimate and is joined to it by the transition factor.
void addEpoch(Smoother& smoother, const TcEpoch& epoch);

}  // namespace canyon::bench
