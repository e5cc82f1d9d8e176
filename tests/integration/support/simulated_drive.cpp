#include "support/simulated_drive.h"

#include <fstream>
#include <stdexcept>

#include "clients/sim/scenario_yaml.h"

namespace canyon::test {

namespace {
ScenarioOptions shortDrive() {
  ScenarioOptions options = loadScenario(std::string(CANYON_SCENARIO_DIR) + "/urban_canyon.yaml");
  options.drive.duration_s = 120;
  return options;
}
}  // namespace

SimulatedLog simulateDrive(double duration_s) {
  ScenarioOptions options = shortDrive();
  options.drive.duration_s = duration_s;
  return simulate(options);
}

const SimulatedLog& simulatedDrive() {
  static const SimulatedLog log = simulate(shortDrive());
  return log;
}

const SimulatedLog& simulatedDriveWithOdometry() {
  static const SimulatedLog log = [] {
    ScenarioOptions options = shortDrive();
    options.odometry.enabled = true;
    return simulate(options);
  }();
  return log;
}

std::vector<LogRecord> streamedRecords(const SimulatedLog& log) {
  std::vector<LogRecord> out;
  for (const LogRecord& r : log.records)
    if (recordKind(r) != RecordKind::Truth) out.push_back(r);
  return out;
}

void writeSimulatedLog(const SimulatedLog& log, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot be written");
  writeLog(log, out);
}

}  // namespace canyon::test
