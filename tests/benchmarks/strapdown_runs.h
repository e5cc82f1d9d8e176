#pragma once
// Timing the incremental smoother on the strapdown INS state (issue 12): canyon-sim's 100 Hz raw
// IMU preintegrated between 1 Hz states, LC (position fixes) or TC (pseudoranges), the graphs of
// tests/unit/ins_test_graphs.h. Each epoch is timed in two parts: the strapdown interval on its own
// (preintegrating the interval's samples, the bias and clock random walks, the predicted state)
// and the update with its factors added (update() and reading the newest estimate); and the
// preintegration of the same samples alone (ins::ImuPreintegration::add).
#include <vector>

#include "smoother_runs.h"
#include "solver/core/state_layout.h"

namespace canyon::bench {

struct StrapdownTimes {
  std::vector<double> update_s;          // per epoch, thread CPU time
  std::vector<double> interval_s;        // per epoch, thread CPU time of strapdownInterval()
  std::vector<double> preintegration_s;  // per epoch, thread CPU time of the preintegration alone
  std::vector<double> iterations;        // per update
  int unconverged = 0;                   // updates that ended other than converged
  std::vector<double> relinearized;      // per update, states relinearised
  int refactorizations = 0;              // over the run
  int imu_samples_per_interval = 0;
  int state_dimension = 0;
};

// duration_s of driving (one state per second) on the given incremental path, window_s window.
StrapdownTimes replayStrapdown(Coupling coupling, Solver solver, double window_s, double duration_s);

}  // namespace canyon::bench
