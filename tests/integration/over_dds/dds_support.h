#pragma once
// What the over-DDS tests share: the domain (test-specific, $CANYON_INTEGRATION_DOMAIN or 43), a
// DDS partition per test (so parallel test processes and their servers never see each other),
// collecting output samples with a deadline, rebuilding estimator states from Estimate samples,
// and a control client.
#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "idl/dds.h"
#include "solver/estimation/estimator.h"
#include "solver/log/log_record.h"

namespace canyon::test {

dds_domainid_t integrationDomain();
std::string uniquePartition();
QosOptions qosFor(const std::string& partition);

// Takes samples (pointer-free wire types only: they are copied out of the batch) that pass `keep`
// until `done(collected)` is true or `timeout` passes.
template <class T>
std::vector<T> collect(Reader<T>& reader, const std::function<bool(const std::vector<T>&)>& done,
                       std::chrono::milliseconds timeout, const std::function<bool(const T&)>& keep = {}) {
  std::vector<T> out;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done(out) && std::chrono::steady_clock::now() < deadline) {
    const SampleBatch<T> batch = reader.take(512, std::chrono::milliseconds(50));
    for (const T& s : batch)
      if (!keep || keep(s)) out.push_back(s);
  }
  return out;
}

// The estimator state carried by an Estimate or a window state (the layout of solver/core/state_layout.h).
VecX stateOf(const canyon_v1_Estimate& e, Coupling coupling);
VecX stateOf(const canyon_v1_WindowState& w, Coupling coupling);  // of a FinalState or SmoothedWindow

// Where the change "before the n-th GNSS epoch" (as LogStreamer's before_epoch counts them: one per
// time, pseudoranges and fixes of a time together) falls: that epoch's time and how many epochs
// of each kind an estimator was offered before it (the offline runner's window_changes count).
struct EpochsBefore {
  GpsNanos time = 0;
  int pseudoranges = 0;
  int fixes = 0;
};
EpochsBefore epochsBefore(const std::vector<LogRecord>& records, std::size_t epoch);

// Sends control requests and waits for their replies (matched by client id and request id).
class ControlClient {
 public:
  ControlClient(const Participant& participant, const QosOptions& qos);
  bool waitForServer(std::chrono::milliseconds timeout);
  // nullopt when no reply came within the timeout.
  std::optional<canyon_v1_ControlReply> request(const std::string& vehicle, std::uint8_t estimator,
                                                std::uint8_t command, double window_s = 0, bool batch = false,
                                                std::chrono::milliseconds timeout = std::chrono::seconds(10));
  // set_window to the adaptive policy within [min_s, max_s] (0: the server's bound).
  std::optional<canyon_v1_ControlReply> requestAdaptive(const std::string& vehicle, std::uint8_t estimator,
                                                        double min_s, double max_s,
                                                        std::chrono::milliseconds timeout = std::chrono::seconds(10));

 private:
  // Addresses `request` (its command and window fields set), sends it, waits for its reply.
  std::optional<canyon_v1_ControlReply> send(const std::string& vehicle, std::uint8_t estimator,
                                             OwnedSample<canyon_v1_ControlRequest>& request,
                                             std::chrono::milliseconds timeout);

  Writer<canyon_v1_ControlRequest> writer_;
  Reader<canyon_v1_ControlReply> reader_;
  std::uint64_t next_id_ = 1;
};

}  // namespace canyon::test
