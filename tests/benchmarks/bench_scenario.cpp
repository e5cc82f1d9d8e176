#include "bench_scenario.h"

#include <string>

#include "clients/sim/scenario_yaml.h"

namespace canyon::bench {

SimulatedLog openSkyLog(double duration_s) {
  ScenarioOptions s = loadScenario(std::string(CANYON_SOURCE_DIR) + "/config/scenarios/urban_canyon.yaml");
  s.drive.duration_s = duration_s;
  s.city.buildings = false;
  return simulate(s);
}

EstimatorOptions benchmarkOptions() { return loadEstimatorOptions(std::string(CANYON_SOURCE_DIR) + "/config/canyon.yaml"); }

TcProblem openSkyProblem(double duration_s) { return buildTcProblem(openSkyLog(duration_s).records, benchmarkOptions()); }

}  // namespace canyon::bench
