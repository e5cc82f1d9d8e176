// canyon-ctl against a fake server over DDS (loopback config, test domain): replies are matched
// to the request, the window set is the one the server holds and reports, refusals and missing
// servers give a non-zero exit and say why, status prints what the server published.
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

#include "child_process.h"
#include "fake_server.h"

namespace canyon {
namespace {

using namespace std::chrono_literals;

class CtlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    participant_ = std::make_unique<Participant>(test::clientTestDomain());
    vehicle_ = "ctl-" + std::to_string(::getpid());
    server_ = std::make_unique<test::FakeServer>(*participant_, vehicle_);
    work_ = test::freshDirectory(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  test::RunResult ctl(std::vector<std::string> args) {
    std::vector<std::string> all = {"--domain", std::to_string(test::clientTestDomain()), "--timeout", "10"};
    all.insert(all.end(), args.begin(), args.end());
    return test::run(CANYON_CTL_EXE, all, work_ + "/ctl" + std::to_string(runs_++));
  }
  std::unique_ptr<Participant> participant_;
  std::string vehicle_;
  std::unique_ptr<test::FakeServer> server_;
  std::string work_;
  int runs_ = 0;
};

TEST_F(CtlTest, SetWindowChangesTheServersWindowAndPrintsTheWindowInForce) {
  const auto r = ctl({"--vehicle", vehicle_, "--estimator", "fgo-tc", "set-window", "12.5"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(server_->state(canyon_v1_ESTIMATOR_FGO_TC).window_s, 12.5);
  EXPECT_EQ(server_->state(canyon_v1_ESTIMATOR_FGO_LC).window_s, 30.0);  // only the one addressed
  EXPECT_NE(r.out.find("fgo-tc"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("12.5 s"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("cyclonedds-loopback.xml"), std::string::npos) << r.err;  // inherited config
}

TEST_F(CtlTest, BatchForAllEstimatorsIsAnsweredByEachInJson) {
  const auto r = ctl({"--vehicle", vehicle_, "set-window", "batch", "--json"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(server_->state(canyon_v1_ESTIMATOR_FGO_LC).batch);
  EXPECT_TRUE(server_->state(canyon_v1_ESTIMATOR_FGO_TC).batch);
  EXPECT_NE(r.out.find("\"result\":\"answered\",\"ok\":true"), std::string::npos) << r.out;
  for (const char* name : {"ekf-lc", "ekf-tc", "fgo-lc", "fgo-tc"})
    EXPECT_NE(r.out.find(std::string("{\"estimator\":\"") + name + "\""), std::string::npos) << name << r.out;
  EXPECT_NE(r.out.find("\"estimator\":\"fgo-tc\",\"ok\":true,\"reason\":\"\",\"window_s\":null,\"batch\":true"),
            std::string::npos)
      << r.out;
}

TEST_F(CtlTest, GetWindowReportsWithoutChangingIt) {
  ASSERT_EQ(ctl({"--vehicle", vehicle_, "--estimator", "fgo-lc", "set-window", "7"}).status, 0);
  const auto r = ctl({"--vehicle", vehicle_, "--estimator", "fgo-lc", "get-window", "--json"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"window_s\":7,\"batch\":false"), std::string::npos) << r.out;
  EXPECT_EQ(server_->state(canyon_v1_ESTIMATOR_FGO_LC).window_s, 7.0);
}

TEST_F(CtlTest, RefusedRequestExitsOneAndPrintsTheServersReason) {
  const auto r = ctl({"--vehicle", vehicle_, "--estimator", "fgo-tc", "set-window", "5000"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("exceeds the retention"), std::string::npos) << r.err;
  EXPECT_EQ(server_->state(canyon_v1_ESTIMATOR_FGO_TC).window_s, 30.0);
}

TEST_F(CtlTest, DisableAndEnableAreAcknowledgedWithTheEnabledState) {
  auto r = ctl({"--vehicle", vehicle_, "--estimator", "ekf-tc", "disable", "--json"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(server_->state(canyon_v1_ESTIMATOR_EKF_TC).enabled);
  EXPECT_NE(r.out.find("\"enabled\":false"), std::string::npos) << r.out;
  r = ctl({"--vehicle", vehicle_, "--estimator", "ekf-tc", "enable"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(server_->state(canyon_v1_ESTIMATOR_EKF_TC).enabled);
}

TEST_F(CtlTest, NoServerForTheVehicleExitsThreeAfterTheTimeout) {
  // The fake answers only its own vehicle: a request for another one gets no reply.
  const auto r = test::run(CANYON_CTL_EXE,
                           {"--domain", std::to_string(test::clientTestDomain()), "--timeout", "1", "--vehicle",
                            "nobody-here", "reset"},
                           work_ + "/noreply");
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("did not answer"), std::string::npos) << r.err;
}

TEST_F(CtlTest, NoServerOnTheDomainExitsThreeAndSaysSo) {
  const auto r = test::run(CANYON_CTL_EXE,
                           {"--domain", std::to_string(test::clientTestDomain() + 2), "--timeout", "1",
                            "--vehicle", vehicle_, "get-window"},
                           work_ + "/noserver");
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("no canyon-server matched"), std::string::npos) << r.err;
}

TEST_F(CtlTest, StatusPrintsTheLastStatusIncludingAWindowJustSet) {
  ASSERT_EQ(ctl({"--vehicle", vehicle_, "--estimator", "fgo-tc", "set-window", "4"}).status, 0);
  server_->publishStatus(1'000'000'000);
  auto r = ctl({"--vehicle", vehicle_, "status"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("fake-server"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fgo-tc"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("4 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3.0 MiB"), std::string::npos) << r.out;
  r = ctl({"--vehicle", vehicle_, "--estimator", "fgo-tc", "status", "--json"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"estimator\":\"fgo-tc\",\"enabled\":true,\"window_s\":4,\"batch\":false,\"states\":31"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("ekf-lc"), std::string::npos) << r.out;  // filtered to one estimator
  EXPECT_NE(r.out.find("\"imu\":{\"received\":1000,\"rejected\":2,\"lost\":0}"), std::string::npos) << r.out;
}

TEST_F(CtlTest, BadCommandLinesExitTwoWithAMessage) {
  auto r = ctl({"--vehicle", vehicle_, "set-window", "-3"});
  EXPECT_EQ(r.status, 2);
  r = ctl({"--vehicle", vehicle_, "set-window", "soon"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("not a window"), std::string::npos) << r.err;
  r = ctl({"reset"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--vehicle is required"), std::string::npos) << r.err;
  r = ctl({"--vehicle", vehicle_, "--estimator", "kalman", "reset"});
  EXPECT_EQ(r.status, 2);
  r = ctl({"--vehicle", vehicle_, "set-window", "10", "--min", "5"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bound an adaptive window only"), std::string::npos) << r.err;
  r = ctl({"--vehicle", vehicle_, "set-window", "adaptive", "--max", "0"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--max 0: must be a positive number of seconds"), std::string::npos) << r.err;
  EXPECT_EQ(server_->requestsAnswered(), 0u);  // nothing reached the server
}

}  // namespace
}  // namespace canyon
