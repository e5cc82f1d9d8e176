// Nothing grows per epoch beyond window + retention: over a 2-hour simulated run at 1 Hz (FGO-TC
// through the real estimator, incremental backend on either linear path, 30 s window, 600 s
// retention), the states, factors, retained marginalisations, positions and stored numbers of the
// smoother stay flat once the retention horizon is passed. They are counted, not timed. (The IMU runs at 10 Hz here to keep
// the test short; the smoother sees the same number of states and factors either way.)
#include <gtest/gtest.h>

#include "solver/window.h"

#include <algorithm>
#include <string>

#include "clients/sim/scenario_yaml.h"
#include "clients/sim/simulator.h"
#include "solver/estimation/fgo_estimator.h"
#include "solver/incremental/incremental_smoother.h"

namespace canyon {
namespace {

const SimulatedLog& twoHourDrive() {
  static const SimulatedLog log = [] {
    ScenarioOptions scenario = loadScenario(std::string(CANYON_CONFIG_DIR) + "/scenarios/urban_canyon.yaml");
    scenario.drive.duration_s = 7200;
    scenario.imu.rate_hz = 10;
    return simulate(scenario);
  }();
  return log;
}

class IncrementalMemory : public ::testing::TestWithParam<LinearSolverKind> {};

TEST_P(IncrementalMemory, TwoHourRunStaysFlatAfterTheRetentionHorizon) {
  const SimulatedLog& log = twoHourDrive();
  EstimatorOptions options;
  options.smoother.backend = SmootherBackend::Incremental;
  options.smoother.linear_solver = GetParam();
  options.smoother.window = Window::ofSeconds(30);
  options.retention_s = 600;
  auto estimator = Estimator::create(EstimatorKind::FgoTc, options);
  const auto& smoother = dynamic_cast<const IncrementalSmoother&>(dynamic_cast<FgoEstimator&>(*estimator).smoother());

  std::vector<IncrementalSmoother::Footprint> trace;  // one per processed epoch
  for (const LogRecord& r : log.records) {
    if (const auto* imu = std::get_if<ImuSample>(&r)) estimator->addImu(*imu);
    if (const auto* epoch = std::get_if<PseudorangeEpoch>(&r))
      if (estimator->addPseudoranges(*epoch).accepted()) trace.push_back(smoother.footprint());
  }
  ASSERT_GT(trace.size(), 7000u);

  // From 900 s (past window + retention) on: first hour against second hour.
  const size_t from = 900, middle = 3600;
  auto max_of = [&](size_t a, size_t b, auto field) {
    double m = 0;
    for (size_t i = a; i < b; ++i) m = std::max(m, static_cast<double>(field(trace[i])));
    return m;
  };
  auto mean_of = [&](size_t a, size_t b, auto field) {
    double s = 0;
    for (size_t i = a; i < b; ++i) s += static_cast<double>(field(trace[i]));
    return s / static_cast<double>(b - a);
  };
  using F = IncrementalSmoother::Footprint;
  const auto states = [](const F& f) { return f.states; };
  const auto factors = [](const F& f) { return f.factors; };
  const auto retained = [](const F& f) { return f.retained_states; };
  const auto retained_factors = [](const F& f) { return f.retained_factors; };
  const auto positions = [](const F& f) { return f.positions; };
  const auto entries = [](const F& f) { return f.stored_entries; };
  const size_t end = trace.size();

  EXPECT_LE(max_of(from, end, states), 31);     // 30 s at 1 Hz: the newest and 30 before it
  EXPECT_LE(max_of(from, end, retained), 601);  // 600 s of history (fewer when epochs had no satellite)
  EXPECT_LE(max_of(middle, end, retained), max_of(from, middle, retained) + 10);
  // The factorisation: window, the reserve for the next refactor_every states, and the states
  // dropped since the last refactorisation, 14 positions each.
  EXPECT_LE(max_of(from, end, positions), (31 + 2 * options.smoother.refactor_every + 1) * 14);
  EXPECT_LE(max_of(middle, end, entries), 1.25 * max_of(from, middle, entries));
  // Factor counts follow the satellites in view, with no trend.
  EXPECT_LE(mean_of(middle, end, factors), 1.1 * mean_of(from, middle, factors));
  EXPECT_LE(mean_of(middle, end, retained_factors), 1.1 * mean_of(from, middle, retained_factors));
  EXPECT_LE(max_of(middle, end, factors), 31 * 30 + 31 + 1);  // at most 30 satellites per state
  ::testing::Test::RecordProperty("stored_entries_first_hour", std::to_string(max_of(from, middle, entries)));
  ::testing::Test::RecordProperty("stored_entries_second_hour", std::to_string(max_of(middle, end, entries)));
}

INSTANTIATE_TEST_SUITE_P(BothPaths, IncrementalMemory,
                         ::testing::Values(LinearSolverKind::Cholesky, LinearSolverKind::QR),
                         [](const auto& info) { return info.param == LinearSolverKind::QR ? "QR" : "Cholesky"; });

}  // namespace
}  // namespace canyon
