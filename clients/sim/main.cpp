// canyon-sim: writes a simulated urban-canyon drive as a canonical canyon log.
//   canyon-sim [--scenario FILE] [-o FILE] [overrides...]
// The scenario file (default: built-in defaults, identical to config/scenarios/urban_canyon.yaml)
// is read first; command-line flags override it. A run summary goes to standard error.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "clients/sim/scenario_fields.h"
#include "clients/sim/scenario_yaml.h"
#include "clients/sim/simulator.h"
#include "solver/log/log_faults.h"

namespace {

// A flag that, when given, overrides a scenario value.
template <typename T>
struct Override {
  T value{};
  CLI::Option* option = nullptr;
  void applyTo(T& target) const {
    if (option && option->count() > 0) target = value;
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "canyon-sim: deterministic urban-canyon GNSS/INS simulator. Writes a canyon log (IMU, GNSS pseudoranges, "
      "SPP fixes, ground truth) of a car driving a Manhattan-like street grid. The same scenario and seed give "
      "a byte-identical log. See docs/simulator.md."};
  std::string scenario_path;
  app.add_option("-s,--scenario", scenario_path, "Scenario YAML file (keys as in config/scenarios/urban_canyon.yaml)")
      ->check(CLI::ExistingFile);
  Override<std::string> output;
  output.option = app.add_option("-o,--output", output.value, "Output log file, '-' for standard output");
  Override<double> duration, gnss_rate, imu_rate, los_sigma, accel_noise, gyro_noise, start_tow;
  Override<std::uint64_t> seed;
  Override<int> start_week;
  duration.option = app.add_option("-d,--duration", duration.value, "Length of the run, s (drive.duration_s)");
  seed.option = app.add_option("--seed", seed.value, "Random seed (seed)");
  gnss_rate.option = app.add_option("--gnss-rate", gnss_rate.value, "GNSS epoch rate, Hz (gnss_rate_hz)");
  imu_rate.option = app.add_option("--imu-rate", imu_rate.value, "IMU sample rate, Hz (imu.rate_hz)");
  los_sigma.option = app.add_option("--los-sigma", los_sigma.value, "LOS pseudorange sigma0, m (signal.los_sigma0_m)");
  accel_noise.option = app.add_option("--accel-noise", accel_noise.value,
                                      "Accelerometer noise density, m/s^2/sqrt(Hz) (imu.accel_noise_density)");
  gyro_noise.option = app.add_option("--gyro-noise", gyro_noise.value,
                                     "Gyro noise density, deg/s/sqrt(Hz) (imu.gyro_noise_density_dps)");
  start_week.option = app.add_option("--start-week", start_week.value, "GPS week of the start (start_gps_week)");
  start_tow.option = app.add_option("--start-tow", start_tow.value, "GPS time of week of the start, s (start_time_of_week_s)");
  bool no_imu = false, open_sky = false, no_nlos = false, no_multipath = false, no_fixes = false;
  app.add_flag("--no-imu", no_imu, "No IMU samples (imu.enabled = false)");
  bool raw_imu = false;
  app.add_flag("--raw-imu", raw_imu, "Raw IMU only: specific force and angular rate, no AHRS attitude (imu.orientation = false)");
  app.add_flag("--open-sky", open_sky, "No buildings: every signal is line of sight (city.buildings = false)");
  app.add_flag("--no-nlos", no_nlos, "Blocked signals are never received (signal.nlos = false)");
  app.add_flag("--no-multipath", no_multipath, "No multipath component (signal.multipath = false)");
  app.add_flag("--no-fixes", no_fixes, "No SPP position fixes (position_fixes = false)");
  std::vector<std::string> assignments;
  app.add_option("--set", assignments, "Set any scenario key, e.g. --set city.block_length_m=150 (repeatable)");
  app.footer(
      "Flags override the scenario file. Every scenario key can be set with --set; --print-scenario lists all "
      "keys with their effective values. Exit status: 0 on success, 1 on a bad scenario or a write failure.");
  bool print_scenario = false, quiet = false;
  std::vector<std::string> fault_texts;
  app.add_option("--fault", fault_texts,
                 "Inject a fault, KIND:START:DURATION in seconds after the first record (repeatable; kinds: "
                 "few-satellites, clock-jump, satellite-error, stuck-imu-axis, gap, future-stamps; "
                 "docs/reliability.md, \"Faults\")");
  app.add_flag("--print-scenario", print_scenario, "Print the effective scenario as YAML and exit");
  app.add_flag("-q,--quiet", quiet, "No summary on standard error");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    canyon::ScenarioOptions options = scenario_path.empty() ? canyon::ScenarioOptions{} : canyon::loadScenario(scenario_path);
    output.applyTo(options.output);
    duration.applyTo(options.drive.duration_s);
    seed.applyTo(options.seed);
    gnss_rate.applyTo(options.gnss_rate_hz);
    imu_rate.applyTo(options.imu.rate_hz);
    los_sigma.applyTo(options.signal.los_sigma0_m);
    accel_noise.applyTo(options.imu.accel_noise_density);
    gyro_noise.applyTo(options.imu.gyro_noise_density_dps);
    start_week.applyTo(options.start_gps_week);
    start_tow.applyTo(options.start_time_of_week_s);
    if (no_imu) options.imu.enabled = false;
    if (raw_imu) options.imu.orientation = false;
    if (open_sky) options.city.buildings = false;
    if (no_nlos) options.signal.nlos = false;
    if (no_multipath) options.signal.multipath = false;
    if (no_fixes) options.position_fixes = false;
    for (const std::string& a : assignments) {
      const auto eq = a.find('=');
      if (eq == std::string::npos) throw std::runtime_error(fmt::format("--set {}: expected key=value", a));
      try {
        canyon::setScenarioValue(options, a.substr(0, eq), a.substr(eq + 1));
      } catch (const std::runtime_error& e) {
        throw std::runtime_error(fmt::format("--set {}: {}", a, e.what()));
      }
    }
    canyon::validateScenario(options);
    if (print_scenario) {
      std::cout << canyon::scenarioYaml(options);
      return 0;
    }

    const auto started = std::chrono::steady_clock::now();
    std::vector<canyon::LogFault> faults;
    for (const std::string& f : fault_texts) {
      try {
        faults.push_back(canyon::parseFault(f));
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(fmt::format("--fault: {}", e.what()));
      }
    }
    canyon::SimulatedLog log = canyon::simulate(options);
    if (!faults.empty()) log.records = canyon::injectFaults(log.records, faults);
    if (options.output == "-") {
      canyon::writeLog(log, std::cout);
    } else {
      std::ofstream out(options.output, std::ios::binary);
      if (!out) throw std::runtime_error(fmt::format("{}: cannot open the output file for writing", options.output));
      canyon::writeLog(log, out);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (!quiet) {
      std::cerr << fmt::format("canyon-sim: wrote {} ({} records) in {:.2f} s\n",
                               options.output == "-" ? "standard output" : options.output, log.records.size(), seconds)
                << canyon::describeStats(log.stats);
    }
  } catch (const std::exception& e) {
    std::cerr << "canyon-sim: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
