#pragma once
// Reads the newest Status samples the server(s) published (TRANSIENT_LOCAL: a reader that joins
// late receives the last one per vehicle and server at once) and turns them into plain values.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "clients/common/control_client.h"
#include "idl/dds.h"
#include "solver/window.h"

namespace canyon {

struct EstimatorStatusView {
  std::string estimator;  // "ekf-lc" ... or "code N"
  bool enabled = false;
  std::optional<Window> window;  // nullopt for a filter (EKF), which has none
  std::optional<AdaptiveBounds> adaptive;  // the policy's bounds when it chooses the window
  std::uint64_t states = 0, factors = 0, updates = 0;
  double latency_p50_us = 0, latency_p99_us = 0, latency_max_us = 0;  // wall time per update
  double cpu_p50_us = 0, cpu_p99_us = 0, cpu_max_us = 0;              // the server thread's CPU per update
  bool strapdown = false;                      // the strapdown INS (false from a server before it)
  std::optional<std::int64_t> aligned_since_ns;  // strapdown: aligned since this GPS time; none before
};

struct TopicCountsView {
  std::uint64_t received = 0, rejected = 0, lost = 0;
};

struct StatusView {
  std::string vehicle_id, server_id;
  std::int64_t time_ns = 0;  // newest processed data (GPS ns)
  std::uint64_t seq = 0;
  double uptime_s = 0;
  std::uint64_t memory_bytes = 0;
  std::vector<EstimatorStatusView> estimators;
  TopicCountsView imu, pseudorange_epoch, position_fix;
};

StatusView statusView(const canyon_v1_Status& status);

struct StatusQueryOptions {
  std::optional<std::string> vehicle_id;  // nullopt: every vehicle
  std::chrono::milliseconds timeout{5000};  // longest wait for a server and its first status
  // After the first status, how long to wait for those of further vehicles and servers.
  std::chrono::milliseconds settle{300};
  QosOptions qos;
};

// The newest status per (vehicle, server), sorted by vehicle then server; empty when none
// arrived within the timeout. A server that serves no vehicle yet has one status with an empty
// vehicle id and no estimators. Throws DdsError when DDS fails.
std::vector<StatusView> queryStatus(const Participant& participant, const StatusQueryOptions& options);

}  // namespace canyon
