#pragma once
// FakeServer: stands in for canyon-server on the DDS wire in tests of canyon-ctl and
// canyon-record. A thread answers ControlRequests the way the contract (docs/dds.md) says:
// one reply per addressed estimator (four for ESTIMATOR_ALL), request_id and client_id echoed,
// the window and enabled state in force; a set_window above max_window_s is refused with a reason.
// The test publishes outputs (Estimate, FinalState, Residuals, Status) through it, with the
// window the fake holds at that moment.
#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "idl/dds.h"

namespace canyon::test {

struct FakeEstimatorState {
  double window_s = 30;
  bool batch = false;
  bool enabled = true;
};

class FakeServer {
 public:
  FakeServer(const Participant& participant, std::string vehicle_id, double max_window_s = 1000);
  ~FakeServer();  // stops the thread

  // Waits until `readers` readers matched each output writer that the test will use.
  bool waitForRecorder(std::chrono::milliseconds timeout, std::uint32_t readers = 1);
  // Waits until no reader is matched to any output writer any more (a recorder that stopped has
  // been unmatched), so that a waitForRecorder after it waits for the next recorder's readers.
  bool waitForNoRecorder(std::chrono::milliseconds timeout);

  // Publishes, for epoch `time_ns`, every estimator's Estimate (position `ecef` + offsets per
  // estimator), the LC residuals (ENU) and TC residuals (two satellites), and a FinalState of
  // the FGO-TC state `final_time_ns` when it is >= 0.
  void publishEpoch(std::int64_t time_ns, const double (&ecef)[3], std::int64_t final_time_ns = -1);
  // Only the FGO-TC FinalState of `time_ns`, as the server publishes its open windows at its stop.
  void publishFinalState(std::int64_t time_ns, const double (&ecef)[3]);
  void publishStatus(std::int64_t time_ns);
  // True when every matched reader acknowledged every output sample (they sit in its history).
  bool waitForAcks(std::chrono::milliseconds timeout);

  FakeEstimatorState state(int estimator_code) const;
  std::uint64_t requestsAnswered() const { return answered_.load(); }

 private:
  void serve();
  void answer(const canyon_v1_ControlRequest& request);
  void writeFinalState(std::int64_t time_ns, const double (&ecef)[3]);  // mutex_ held

  std::string vehicle_;
  double max_window_s_;
  Reader<canyon_v1_ControlRequest> requests_;
  Writer<canyon_v1_ControlReply> replies_;
  Writer<canyon_v1_Estimate> estimates_;
  Writer<canyon_v1_FinalState> finals_;
  Writer<canyon_v1_Residuals> residuals_;
  Writer<canyon_v1_Status> status_;
  mutable std::mutex mutex_;
  std::array<FakeEstimatorState, 4> states_{};
  std::uint64_t reply_seq_ = 0, estimate_seq_ = 0, final_seq_ = 0, residual_seq_ = 0, status_seq_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> answered_{0};
  std::thread thread_;
};

}  // namespace canyon::test
