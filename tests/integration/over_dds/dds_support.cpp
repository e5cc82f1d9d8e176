#include "dds_support.h"

#include <unistd.h>

#include <atomic>
#include <cstdlib>

#include "idl/bounded_string.h"

namespace canyon::test {

dds_domainid_t integrationDomain() {
  if (const char* env = std::getenv("CANYON_INTEGRATION_DOMAIN"); env && *env)
    return static_cast<dds_domainid_t>(std::stoul(env));
  return 43;
}

std::string uniquePartition() {
  static std::atomic<int> counter{0};
  return "canyon_it_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
}

QosOptions qosFor(const std::string& partition) {
  QosOptions q;
  q.partition = partition;
  return q;
}

namespace {

// Estimate and WindowState name the state fields alike.
template <class Wire>
VecX stateFromWire(const Wire& e, Coupling coupling) {
  using L = StateLayout;
  VecX x = VecX::Zero(L::dimension(coupling));
  for (int i = 0; i < 3; ++i) {
    x(L::kPosition + i) = e.position[i];
    x(L::kVelocity + i) = e.velocity[i];
    x(L::kAccelBias + i) = e.accel_bias[i];
  }
  if (coupling == Coupling::Tight) {
    for (int s = 0; s < kNumSystems; ++s) x(L::kClock + s) = e.clock_bias_m[s];
    x(L::kClockDrift) = e.clock_drift_mps;
  }
  return x;
}

}  // namespace

VecX stateOf(const canyon_v1_Estimate& e, Coupling coupling) { return stateFromWire(e, coupling); }
VecX stateOf(const canyon_v1_WindowState& w, Coupling coupling) { return stateFromWire(w, coupling); }

ControlClient::ControlClient(const Participant& participant, const QosOptions& qos)
    : writer_(participant, qos), reader_(participant, qos) {}

bool ControlClient::waitForServer(std::chrono::milliseconds timeout) {
  return writer_.waitForMatch(timeout) && reader_.waitForMatch(timeout);
}

std::optional<canyon_v1_ControlReply> ControlClient::request(const std::string& vehicle, std::uint8_t estimator,
                                                             std::uint8_t command, double window_s, bool batch,
                                                             std::chrono::milliseconds timeout) {
  OwnedSample<canyon_v1_ControlRequest> req;
  req->command = command;
  req->window_s = window_s;
  req->batch = batch;
  return send(vehicle, estimator, req, timeout);
}

std::optional<canyon_v1_ControlReply> ControlClient::requestAdaptive(const std::string& vehicle, std::uint8_t estimator,
                                                                     double min_s, double max_s,
                                                                     std::chrono::milliseconds timeout) {
  OwnedSample<canyon_v1_ControlRequest> req;
  req->command = canyon_v1_COMMAND_SET_WINDOW;
  req->adaptive_window = true;
  req->adaptive_min_s = min_s;
  req->adaptive_max_s = max_s;
  return send(vehicle, estimator, req, timeout);
}

std::optional<canyon_v1_ControlReply> ControlClient::send(const std::string& vehicle, std::uint8_t estimator,
                                                          OwnedSample<canyon_v1_ControlRequest>& req,
                                                          std::chrono::milliseconds timeout) {
  copyBounded(req->vehicle_id, vehicle);
  req->estimator = estimator;
  copyBounded(req->client_id, "integration-test");
  const std::uint64_t id = next_id_++;
  req->request_id = id;
  req->seq = id;
  writer_.write(req);
  const auto replies = collect<canyon_v1_ControlReply>(
      reader_, [](const auto& got) { return !got.empty(); }, timeout,
      [&](const canyon_v1_ControlReply& r) {
        return r.request_id == id && boundedView(r.client_id) == "integration-test";
      });
  if (replies.empty()) return std::nullopt;
  return replies.front();
}

EpochsBefore epochsBefore(const std::vector<LogRecord>& records, std::size_t epoch) {
  EpochsBefore out;
  std::size_t epochs = 0;
  std::optional<GpsNanos> current;
  for (const LogRecord& r : records) {
    const RecordKind k = recordKind(r);
    if (k != RecordKind::Gnss && k != RecordKind::Fix) continue;
    if (!current || recordTime(r) != *current) {
      current = recordTime(r);
      if (epochs++ == epoch) out.time = *current;
    }
    if (epochs <= epoch) (k == RecordKind::Gnss ? out.pseudoranges : out.fixes)++;
  }
  return out;
}

}  // namespace canyon::test
