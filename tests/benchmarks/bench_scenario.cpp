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

SimulatedLog urbanLog(double duration_s, double rate_hz, bool gps_only) {
  ScenarioOptions s = loadScenario(std::string(CANYON_SOURCE_DIR) + "/config/scenarios/urban_canyon.yaml");
  s.drive.duration_s = duration_s;
  s.gnss_rate_hz = rate_hz;
  if (gps_only) {
    s.constellation.beidou = false;
    s.constellation.beidou_geo_igso = false;
  }
  return simulate(s);
}

TcProblem urbanProblem(double duration_s, double rate_hz, bool gps_only, const EstimatorOptions& options) {
  return buildTcProblem(urbanLog(duration_s, rate_hz, gps_only).records, options);
}

SimulatedLog ubloxShapedLog(double duration_s) {
  ScenarioOptions s = loadScenario(std::string(CANYON_SOURCE_DIR) + "/config/scenarios/urban_canyon.yaml");
  s.drive.duration_s = duration_s;
  s.gnss_rate_hz = 5;
  s.city.buildings = false;
  s.constellation.beidou = false;
  s.constellation.beidou_geo_igso = false;
  s.constellation.glonass = true;
  s.imu.enabled = false;
  return simulate(s);
}

EstimatorOptions ubloxShapedOptions() {
  EstimatorOptions o = benchmarkOptions();
  o.use_imu = false;
  return o;
}

TcProblem ubloxShapedProblem(double duration_s, const EstimatorOptions& options) {
  return buildTcProblem(ubloxShapedLog(duration_s).records, options);
}

}  // namespace canyon::bench
