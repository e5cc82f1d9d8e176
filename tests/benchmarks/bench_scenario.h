#pragma once
// The benchmark's data: the bundled urban-canyon scenario (config/scenarios/urban_canyon.yaml)
// with the buildings taken away, so that about 20 GPS and BeiDou satellites are in view at each
// 1 Hz epoch (the FGO-TC shape the issue asks for), and the estimator defaults of
// config/canyon.yaml.
#include "clients/sim/simulator.h"
#include "solver/core/estimator_options.h"
#include "tc_problem.h"

namespace canyon::bench {

SimulatedLog openSkyLog(double duration_s);
EstimatorOptions benchmarkOptions();
TcProblem openSkyProblem(double duration_s);

// The robust cases: the same drive with its buildings (NLOS and multipath in the data) at
// rate_hz, GPS only when gps_only (about 15 signals an epoch instead of about 20).
SimulatedLog urbanLog(double duration_s, double rate_hz, bool gps_only);
TcProblem urbanProblem(double duration_s, double rate_hz, bool gps_only, const EstimatorOptions& options);

// The shape of most u-blox recordings (issue 15's urban log): 5 Hz, GPS + GLONASS, no IMU, open
// sky (about 15 satellites an epoch over Hong Kong); FGO-TC with the constant-velocity model.
SimulatedLog ubloxShapedLog(double duration_s);
EstimatorOptions ubloxShapedOptions();  // benchmarkOptions() without the IMU
TcProblem ubloxShapedProblem(double duration_s, const EstimatorOptions& options);

}  // namespace canyon::bench
