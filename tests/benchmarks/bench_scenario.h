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

}  // namespace canyon::bench
