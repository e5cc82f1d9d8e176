// The smallest program that runs canyon's tightly coupled factor-graph smoother (FGO-TC) on a
// canonical log: one CSV line per epoch with the real-time estimate (time_ns,x,y,z, ECEF m).
// Usage: fgo_tc_on_a_log LOG [WINDOW]   (WINDOW: seconds or "batch", default 10)
#include <cstdio>
#include <exception>
#include <variant>

#include "solver/estimation/estimator.h"
#include "solver/log/log_reader.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s LOG [WINDOW]\n", argv[0]);
    return 2;
  }
  try {
    const canyon::Log log = canyon::readLogFile(argv[1]);
    for (const canyon::LogIssue& issue : log.issues) std::fprintf(stderr, "%s\n", canyon::describe(issue).c_str());

    canyon::EstimatorOptions options;  // the defaults of config/canyon.yaml
    options.smoother.window = canyon::Window::parse(argc == 3 ? argv[2] : "10");
    const auto fgo = canyon::Estimator::create(canyon::EstimatorKind::FgoTc, options);

    for (const canyon::LogRecord& record : log.records) {
      if (const auto* imu = std::get_if<canyon::ImuSample>(&record)) fgo->addImu(*imu);
      if (const auto* epoch = std::get_if<canyon::PseudorangeEpoch>(&record)) {
        const canyon::EpochResult result = fgo->addPseudoranges(*epoch);
        if (!result.accepted()) continue;
        const canyon::VecX& x = result.newest.state;
        std::printf("%lld,%.17g,%.17g,%.17g\n", static_cast<long long>(result.newest.time), x[0], x[1], x[2]);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fgo_tc_on_a_log: %s\n", e.what());
    return 1;
  }
  return 0;
}
