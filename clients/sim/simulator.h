#pragma once
// canyon's urban-canyon simulator: one call turns a scenario into a complete, time-ordered log
// (IMU, GNSS pseudorange epochs, SPP position fixes, ground truth) plus the hidden truth behind it.
// Everything random comes from std::mt19937_64 streams of the scenario seed, so the same scenario
// gives the same records, bit for bit, and writeLog gives the same bytes.
//
// Frames and models are described in docs/simulator.md. In short: the car drives on the tangent
// plane at the origin; the accelerometer measures R_BL^T R_GL^T (a_ecef - g_ecef) (normal gravity,
// Coriolis 2 omega x v neglected: about 0.2 mg at 15 m/s); the gyro measures the body rate relative
// to the Earth plus the Earth's rotation; pseudoranges follow solver/gnss/pseudorange_model.h.
#include <ostream>
#include <string>
#include <vector>

#include "clients/sim/scenario.h"
#include "clients/sim/simulated_truth.h"
#include "solver/log/log_record.h"

namespace canyon {

struct SimulationStats {
  int gnss_epochs = 0;           // epochs simulated (those with no satellite at all are not logged)
  int empty_epochs = 0;          // epochs without a single received satellite
  int imu_samples = 0;
  int odometry_samples = 0;
  double mean_satellites = 0;    // received per epoch
  double mean_above_mask = 0;    // geometrically above the elevation mask per epoch
  int los = 0, multipath = 0, nlos = 0;  // received signals by path
  int blocked_not_received = 0;
  double nlos_share = 0;         // nlos / received
  int epochs_below_four = 0;     // fewer than four received satellites
  int epochs_with_three_nlos = 0;  // three or more NLOS signals
  int fixes = 0;                 // successful SPP fixes (FIX records)
  int failed_fixes = 0;          // epochs where SPP failed (no FIX record)
  int implausible_fixes = 0;     // SPP converged below -1 km or above 10 km height (no FIX)
  double fix_error_2d_mean = 0;  // m, horizontal error of the FIX records against the truth
  double fix_error_2d_median = 0;
  double fix_error_2d_p95 = 0;
  double fix_error_2d_rms = 0;
  double fix_error_2d_max = 0;
  double distance_m = 0;         // driven
  double max_speed_mps = 0;
};

struct SimulatedLog {
  ScenarioOptions scenario;
  std::vector<LogRecord> records;  // non-decreasing time; at equal times IMU, GNSS, FIX, TRUTH
  std::vector<ObservationTruth> observation_truth;  // one per SatelliteObservation, in record order
  std::vector<EpochTruth> epoch_truth;               // one per simulated GNSS epoch
  SimulationStats stats;
  Vec3 origin_ecef = Vec3::Zero();
};

// Throws std::runtime_error (naming the key) when validateScenario rejects the options.
SimulatedLog simulate(const ScenarioOptions& options);

// The canonical log: a few "#" comment lines describing the run, then every record.
// Throws std::runtime_error when the stream fails.
void writeLog(const SimulatedLog& log, std::ostream& out);

// The run summary canyon-sim prints: epochs, IMU samples, satellites, NLOS share, SPP fixes.
std::string describeStats(const SimulationStats& stats);

}  // namespace canyon
