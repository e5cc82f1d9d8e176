// Test helper: simulates the bundled urban-canyon scenario (shortened) and writes both the
// canonical log and the true error of every pseudorange (the file canyon-eval --true-errors
// reads), which only the simulator knows.
//   canyon_eval_simulate DURATION_S LOG_PATH TRUE_ERRORS_PATH
#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <string>

#include "clients/eval/residual_samples.h"
#include "clients/sim/scenario_yaml.h"
#include "clients/sim/simulator.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: canyon_eval_simulate DURATION_S LOG_PATH TRUE_ERRORS_PATH\n";
    return 2;
  }
  try {
    canyon::ScenarioOptions scenario = canyon::loadScenario(std::string(CANYON_SCENARIO_DIR) + "/urban_canyon.yaml");
    scenario.drive.duration_s = std::stod(argv[1]);
    const canyon::SimulatedLog log = canyon::simulate(scenario);
    std::ofstream out(argv[2], std::ios::binary);
    canyon::writeLog(log, out);
    std::vector<canyon::PseudorangeValue> errors;
    for (const canyon::ObservationTruth& t : log.observation_truth)
      errors.push_back({t.time, t.system, t.prn, t.total_error});
    std::ofstream err(argv[3], std::ios::binary);
    canyon::writeTrueErrors(errors, err);
    out.close();
    err.close();
    if (!out || !err) throw std::runtime_error("cannot write the outputs");
  } catch (const std::exception& e) {
    std::cerr << "canyon_eval_simulate: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
