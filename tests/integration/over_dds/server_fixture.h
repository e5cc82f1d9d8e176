#pragma once
// ServerTest: a gtest fixture that starts its own canyon-server (domain of the integration tests,
// a partition of its own), gives the test a participant in the same domain, and stops the server
// at the end with SIGTERM, expecting exit code 0 (on failure, the server's log is printed).
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "clients/common/log_streamer.h"
#include "dds_support.h"
#include "server_process.h"

namespace canyon::test {

class ServerTest : public ::testing::Test {
 protected:
  void startServer(std::vector<std::string> flags) {
    partition_ = uniquePartition();
    flags.insert(flags.end(), {"--domain", std::to_string(integrationDomain())});
    server_ = std::make_unique<ServerProcess>(flags, partition_);
    participant_ = std::make_unique<Participant>(integrationDomain());
  }
  QosOptions qos() const { return qosFor(partition_); }
  const Participant& participant() const { return *participant_; }
  const std::string& partition() const { return partition_; }

  StreamOptions streamOptions(const std::string& vehicle) const {
    StreamOptions o;
    o.vehicle_id = vehicle;
    o.max_in_flight = 4;
    o.match_timeout = std::chrono::seconds(20);
    o.ack_timeout = std::chrono::seconds(60);
    return o;
  }

  // SIGTERM; the server must drain and exit 0.
  void stopServer() {
    if (!server_) return;
    const int code = server_->stop();
    EXPECT_EQ(code, 0) << "canyon-server did not stop cleanly; its log:\n" << server_->log();
    stopped_log_ = server_->log();
    server_.reset();
  }
  std::string serverLog() const { return server_ ? server_->log() : stopped_log_; }

  void TearDown() override {
    if (server_) stopServer();
    if (HasFailure()) std::fprintf(stderr, "---- canyon-server log ----\n%s\n", stopped_log_.c_str());
  }

 private:
  std::string partition_;
  std::unique_ptr<ServerProcess> server_;
  std::unique_ptr<Participant> participant_;
  std::string stopped_log_;
};

}  // namespace canyon::test
