// Several vehicles on one server at the same time: each gets its own estimator set, created at its
// first sample, and each vehicle's estimates are bit for bit the offline runner's, as if it were
// alone.
#include <gtest/gtest.h>

#include "solver/window.h"

#include <cstring>
#include <thread>

#include "idl/bounded_string.h"
#include "server/estimator_codes.h"
#include "server_fixture.h"
#include "solver/evaluation/offline_run.h"
#include "support/simulated_drive.h"

namespace canyon::test {
namespace {

using namespace std::chrono_literals;

class Vehicles : public ServerTest {};

TEST_F(Vehicles, TwoVehiclesStreamedAtOnceEachGetTheOfflineEstimates) {
  const std::vector<LogRecord> records = streamedRecords(simulatedDrive());
  EstimatorOptions options;
  options.smoother.window = Window::ofSeconds(10);
  OfflineRunOptions run;
  run.estimators = {EstimatorKind::EkfTc, EstimatorKind::FgoTc};
  const OfflineRun offline = runOffline(records, options, run);

  startServer({"--window", "10", "--estimators", "ekf-tc,fgo-tc"});
  Reader<canyon_v1_Estimate> estimates(participant(), qos());
  ASSERT_TRUE(estimates.waitForMatch(20s));
  const std::vector<std::string> vehicles{"car-a", "car-b"};
  std::vector<StreamReport> reports(vehicles.size());
  std::vector<std::thread> threads;
  for (std::size_t v = 0; v < vehicles.size(); ++v)
    threads.emplace_back([&, v] {
      LogStreamer streamer(participant(), qos(), streamOptions(vehicles[v]));
      if (!streamer.waitForServer()) return;
      reports[v] = streamer.stream(records);
    });
  for (std::thread& t : threads) t.join();
  for (const StreamReport& r : reports) ASSERT_TRUE(r.all_acknowledged) << r.error;

  std::size_t per_vehicle = 0;
  for (const EstimatorRun& r : offline.runs) per_vehicle += r.realtime.size();
  auto all = collect<canyon_v1_Estimate>(
      estimates, [&](const auto& got) { return got.size() >= per_vehicle * vehicles.size(); }, 30s);
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.seq < b.seq; });
  for (const std::string& vehicle : vehicles)
    for (const EstimatorRun& ref : offline.runs) {
      SCOPED_TRACE(vehicle + " " + std::string(estimatorName(ref.kind)));
      std::vector<canyon_v1_Estimate> mine;
      for (const auto& e : all)
        if (boundedView(e.vehicle_id) == vehicle && e.estimator == wireEstimatorCode(ref.kind)) mine.push_back(e);
      ASSERT_EQ(mine.size(), ref.realtime.size());
      for (std::size_t i = 0; i < mine.size(); ++i) {
        const VecX x = stateOf(mine[i], couplingOf(ref.kind));
        ASSERT_EQ(std::memcmp(x.data(), ref.realtime[i].state.data(), sizeof(double) * x.size()), 0) << i;
      }
    }
  stopServer();
}

}  // namespace
}  // namespace canyon::test
