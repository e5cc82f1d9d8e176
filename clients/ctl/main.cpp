// canyon-ctl: controls a running canyon-server over DDS: get or set the FGO window of a vehicle's
// estimators (seconds, batch or adaptive), enable or disable estimators, reset a vehicle, and show the
// server's last status. Tables for people, --json for scripts.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <map>
#include <optional>
#include <string>

#include "clients/common/control_client.h"
#include "clients/ctl/ctl_report.h"
#include "clients/ctl/status_query.h"
#include "clients/ctl/window_argument.h"
#include "idl/dds.h"

namespace {

// Exit codes (also in --help).
constexpr int kExitOk = 0;
constexpr int kExitRefused = 1;    // the server answered and refused (its reason is printed)
constexpr int kExitUsage = 2;      // bad command line
constexpr int kExitNoAnswer = 3;   // no server matched, or no reply / status before --timeout
constexpr int kExitDdsError = 4;   // DDS could not be set up

// stdout first: a message must not land inside the table or JSON already written.
int fail(int code, const std::string& message) {
  std::cout.flush();
  std::cerr << "canyon-ctl: " << message << "\n";
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace canyon;
  CLI::App app{"canyon-ctl: control a running canyon-server over DDS (window, enable/disable, reset) and show "
               "its status."};
  app.footer(
      "Exit status: 0 done; 1 the server refused the request (its reason is printed); 2 bad command line;\n"
      "3 no server matched or none answered within --timeout; 4 DDS error.\n"
      "DDS: with CYCLONEDDS_URI unset the bundled loopback-only config is used (see docs/dds.md).\n"
      "Examples:\n"
      "  canyon-ctl --vehicle car1 get-window\n"
      "  canyon-ctl --vehicle car1 --estimator fgo-tc set-window 10\n"
      "  canyon-ctl --vehicle car1 set-window batch --json\n"
      "  canyon-ctl --vehicle car1 --estimator fgo-tc set-window adaptive --min 5 --max 30\n"
      "  canyon-ctl status");
  app.fallthrough();
  app.require_subcommand(1, 1);

  std::string vehicle, estimator = "all", partition;
  int domain = 0;
  double timeout_s = 5.0;
  bool json = false;
  app.add_option("--vehicle", vehicle, "vehicle id (the DDS key, 1..32 characters); required except for status, "
                                       "where it selects one vehicle (default: all)");
  app.add_option("--estimator", estimator, "ekf-lc, ekf-tc, fgo-lc, fgo-tc or all")
      ->check(CLI::IsMember({"ekf-lc", "ekf-tc", "fgo-lc", "fgo-tc", "all"}))
      ->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--partition", partition, "DDS partition the server uses (default: none)");
  app.add_option("--timeout", timeout_s, "seconds to wait for a matched server and its reply or status")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--json", json, "print one JSON document instead of a table");

  app.add_subcommand("get-window", "print the window in force");
  CLI::App* set_window = app.add_subcommand("set-window", "set the window (takes effect before the next epoch)");
  std::string window_text;
  std::optional<double> adaptive_min_s, adaptive_max_s;
  set_window->add_option("window", window_text, "seconds (>= 0), 'batch' (unbounded) or 'adaptive' (the adaptive "
                                                "window policy chooses it after each epoch)")->required();
  set_window->add_option("--min", adaptive_min_s, "adaptive: the shortest window in seconds (default: the server's "
                                                  "smoother.adaptive_window.min_s)");
  set_window->add_option("--max", adaptive_max_s, "adaptive: the longest window in seconds (default: the server's "
                                                  "smoother.adaptive_window.max_s)");
  app.add_subcommand("enable", "enable the estimator(s)");
  app.add_subcommand("disable", "disable the estimator(s)");
  app.add_subcommand("reset", "reset the vehicle's estimator(s): they start again from the next epoch");
  app.add_subcommand("status", "print the server's last status: windows, states, factors, updates, latencies, "
                               "counts per input topic, memory");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints the help or the error
    return rc == 0 ? kExitOk : kExitUsage;
  }
  const std::string command = app.get_subcommands().front()->get_name();

  WindowRequest window;
  if (command == "set-window") {
    try {
      window = parseWindowArgument(window_text, adaptive_min_s, adaptive_max_s);
    } catch (const std::invalid_argument& e) {
      return fail(kExitUsage, std::string("set-window: ") + e.what());
    }
  }
  if (command != "status" && vehicle.empty()) return fail(kExitUsage, command + ": --vehicle is required");
  if (vehicle.size() > 32) return fail(kExitUsage, fmt::format("--vehicle '{}': longer than 32 characters", vehicle));
  const auto timeout = std::chrono::milliseconds(static_cast<long long>(std::ceil(timeout_s * 1000)));

  try {
    std::cout.flush();
    std::cerr << ensureDdsConfig() << std::endl;
    Participant participant(static_cast<dds_domainid_t>(domain));
    QosOptions qos;
    qos.partition = partition;

    if (command == "status") {
      StatusQueryOptions options;
      if (!vehicle.empty()) options.vehicle_id = vehicle;
      options.timeout = timeout;
      options.qos = qos;
      const std::vector<StatusView> statuses = queryStatus(participant, options);
      if (statuses.empty())
        return fail(kExitNoAnswer, fmt::format("no status {}within {} s on DDS domain {} (is canyon-server running "
                                               "there?)",
                                               vehicle.empty() ? "" : "for vehicle " + vehicle + " ", timeout_s, domain));
      std::cout << (json ? statusJson(statuses, estimator) : statusTable(statuses, estimator));
      return kExitOk;
    }

    ControlClientOptions options;
    options.timeout = timeout;
    options.qos = qos;
    ControlClient client(participant, options);
    ControlTarget target{vehicle, estimator == "all" ? std::nullopt : wire::estimatorFromName(estimator)};
    static const std::map<std::string, wire::Command> kCommands = {{"get-window", wire::Command::GetWindow},
                                                                   {"set-window", wire::Command::SetWindow},
                                                                   {"enable", wire::Command::Enable},
                                                                   {"disable", wire::Command::Disable},
                                                                   {"reset", wire::Command::Reset}};
    const ControlExchange outcome = client.send(target, kCommands.at(command), window);
    if (json) std::cout << controlJson(command, target, outcome);
    switch (outcome.result) {
      case ControlExchange::Result::NoServer:
        return fail(kExitNoAnswer, fmt::format("{}: no canyon-server matched within {} s on DDS domain {}", command,
                                               timeout_s, domain));
      case ControlExchange::Result::NoReply:
        return fail(kExitNoAnswer, fmt::format("{}: a server is there but did not answer within {} s", command,
                                               timeout_s));
      case ControlExchange::Result::Answered: break;
    }
    if (!json) std::cout << controlTable(command, target, outcome);
    if (!outcome.allOk()) {
      for (const ControlAnswer& a : outcome.answers)
        if (!a.ok) fail(kExitRefused, command + " refused for " + a.estimator + ": " + a.reason);
      return kExitRefused;
    }
    return kExitOk;
  } catch (const std::exception& e) {
    return fail(kExitDdsError, e.what());
  }
}
