// A server that serves no vehicle yet still publishes its Status: empty vehicle id, its server id,
// no estimators, a growing seq. (Before, a status query found nothing and could not tell a
// running server from none.)
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "idl/bounded_string.h"
#include "server_fixture.h"

namespace canyon::test {
namespace {

using namespace std::chrono_literals;

class StatusWithoutVehicles : public ServerTest {};

TEST_F(StatusWithoutVehicles, TheServerPublishesItsOwnStatusUntilAVehicleArrives) {
  startServer({"--status-period", "0.2", "--server-id", "idle-server"});
  Reader<canyon_v1_Status> statuses(participant(), qos());
  ASSERT_TRUE(statuses.waitForMatch(20s));
  int seen = 0;
  std::uint64_t last_seq = 0;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (seen < 3 && std::chrono::steady_clock::now() < deadline) {
    const SampleBatch<canyon_v1_Status> batch = statuses.take(16, 200ms);
    for (const canyon_v1_Status& s : batch) {
      EXPECT_EQ(boundedView(s.vehicle_id), "") << "no vehicle was ever streamed";
      EXPECT_EQ(boundedView(s.server_id), "idle-server");
      EXPECT_EQ(s.estimators._length, 0u);
      if (seen > 0) {
        EXPECT_GT(s.seq, last_seq);
      }
      EXPECT_GT(s.uptime_s, 0.0);
      last_seq = s.seq;
      ++seen;
    }
  }
  EXPECT_GE(seen, 3) << "the idle server published " << seen << " statuses in 20 s (period 0.2 s)";
}

}  // namespace
}  // namespace canyon::test
