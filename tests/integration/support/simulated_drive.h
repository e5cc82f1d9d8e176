#pragma once
// The simulated log the server tests run on: the bundled urban-canyon scenario cut to 120 s
// (121 GNSS epochs, 12001 IMU samples at 100 Hz), simulated once per test process.
#include <string>
#include <vector>

#include "clients/sim/simulator.h"

namespace canyon::test {

const SimulatedLog& simulatedDrive();
// The same drive with the simulator's wheel odometry switched on (ODOM records at 10 Hz).
const SimulatedLog& simulatedDriveWithOdometry();
// The bundled scenario cut to `duration_s` (simulated at each call).
SimulatedLog simulateDrive(double duration_s);
// The records without ground truth: what is streamed to the server.
std::vector<LogRecord> streamedRecords(const SimulatedLog& log);
// Writes the log to `path` (the canonical format canyon-replay reads).
void writeSimulatedLog(const SimulatedLog& log, const std::string& path);

}  // namespace canyon::test
