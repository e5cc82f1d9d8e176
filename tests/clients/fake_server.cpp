#include "fake_server.h"

#include <fmt/format.h>

#include <cmath>
#include <thread>

#include "idl/bounded_string.h"
#include "solver/geodesy.h"

namespace canyon::test {
namespace {
constexpr double kDegreesPerRadian = 180.0 / M_PI;
bool isFgo(int code) { return code == canyon_v1_ESTIMATOR_FGO_LC || code == canyon_v1_ESTIMATOR_FGO_TC; }
bool isTc(int code) { return code == canyon_v1_ESTIMATOR_EKF_TC || code == canyon_v1_ESTIMATOR_FGO_TC; }
}  // namespace

FakeServer::FakeServer(const Participant& participant, std::string vehicle_id, double max_window_s)
    : vehicle_(std::move(vehicle_id)),
      max_window_s_(max_window_s),
      requests_(participant),
      replies_(participant),
      estimates_(participant),
      finals_(participant),
      residuals_(participant),
      status_(participant) {
  for (int e = 0; e < 4; ++e) states_[e].window_s = isFgo(e) ? 30 : 0;
  thread_ = std::thread([this] { serve(); });
}

FakeServer::~FakeServer() {
  stop_ = true;
  thread_.join();
}

bool FakeServer::waitForRecorder(std::chrono::milliseconds timeout, std::uint32_t readers) {
  return estimates_.waitForMatch(timeout, readers) && finals_.waitForMatch(timeout, readers) &&
         residuals_.waitForMatch(timeout, readers) && status_.waitForMatch(timeout, readers);
}

bool FakeServer::waitForNoRecorder(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (estimates_.matchedReaders() + finals_.matchedReaders() + residuals_.matchedReaders() + status_.matchedReaders() > 0) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

bool FakeServer::waitForAcks(std::chrono::milliseconds timeout) {
  return estimates_.waitForAcks(timeout) && finals_.waitForAcks(timeout) && residuals_.waitForAcks(timeout) &&
         status_.waitForAcks(timeout);
}

FakeEstimatorState FakeServer::state(int estimator_code) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return states_.at(estimator_code);
}

void FakeServer::serve() {
  while (!stop_) {  // bounded by the destructor; each take waits at most 50 ms
    SampleBatch<canyon_v1_ControlRequest> batch = requests_.take(16, std::chrono::milliseconds(50));
    for (const canyon_v1_ControlRequest& r : batch) answer(r);
  }
}

void FakeServer::answer(const canyon_v1_ControlRequest& request) {
  if (boundedView(request.vehicle_id) != vehicle_) return;  // another server's vehicle
  std::vector<int> targets;
  if (request.estimator == canyon_v1_ESTIMATOR_ALL) targets = {0, 1, 2, 3};
  else targets = {request.estimator};
  for (int e : targets) {
    OwnedSample<canyon_v1_ControlReply> reply;
    copyBounded(reply->vehicle_id, vehicle_);
    copyBounded(reply->client_id, boundedView(request.client_id));
    reply->request_id = request.request_id;
    reply->estimator = static_cast<std::uint8_t>(e);
    reply->command = request.command;
    std::lock_guard<std::mutex> lock(mutex_);
    reply->seq = reply_seq_++;
    if (e > 3) {
      reply->ok = false;
      copyTruncated(reply->reason, fmt::format("unknown estimator code {}", e));
    } else {
      FakeEstimatorState& s = states_[e];
      reply->ok = true;
      switch (request.command) {
        case canyon_v1_COMMAND_SET_WINDOW:
          if (!isFgo(e)) break;  // an EKF has no window; the request is a no-op for it
          if (!request.batch && request.window_s > max_window_s_) {
            reply->ok = false;
            copyTruncated(reply->reason, fmt::format("window_s {} exceeds the retention of {} s", request.window_s,
                                                     max_window_s_));
          } else {
            s.batch = request.batch;
            s.window_s = request.batch ? 0 : request.window_s;
          }
          break;
        case canyon_v1_COMMAND_ENABLE: s.enabled = true; break;
        case canyon_v1_COMMAND_DISABLE: s.enabled = false; break;
        default: break;
      }
      reply->window_s = s.window_s;
      reply->batch = s.batch;
      reply->enabled = s.enabled;
    }
    replies_.write(reply);
  }
  ++answered_;
}

void FakeServer::publishEpoch(std::int64_t time_ns, const double (&ecef)[3], std::int64_t final_time_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (int e = 0; e < 4; ++e) {
    if (!states_[e].enabled) continue;
    OwnedSample<canyon_v1_Estimate> s;
    copyBounded(s->vehicle_id, vehicle_);
    s->estimator = static_cast<std::uint8_t>(e);
    s->time_ns = time_ns;
    s->seq = estimate_seq_++;
    s->kind = isFgo(e) ? canyon_v1_KIND_NEWEST_SMOOTHED : canyon_v1_KIND_FILTERED;
    s->window_s = states_[e].window_s;
    s->batch = states_[e].batch;
    for (int i = 0; i < 3; ++i) {
      s->position[i] = ecef[i] + 0.25 * e;
      s->velocity[i] = 1.0 + i;
    }
    const Geodetic g = ecefToGeodetic(Vec3(s->position[0], s->position[1], s->position[2]));
    s->latitude_deg = g.latitude * kDegreesPerRadian;
    s->longitude_deg = g.longitude * kDegreesPerRadian;
    s->height_m = g.height;
    if (isTc(e)) {
      s->clock_mask = 0b1001;  // GPS and BeiDou
      s->clock_bias_m[0] = 1000.5;
      s->clock_bias_m[3] = 1010.25;
      s->has_clock_drift = true;
      s->clock_drift_mps = -0.5;
    }
    for (int i = 0; i < 9; ++i) s->position_covariance[i] = (i % 4 == 0) ? 4.0 : 0.5;
    estimates_.write(s);

    OwnedSample<canyon_v1_Residuals> r;
    copyBounded(r->vehicle_id, vehicle_);
    r->estimator = static_cast<std::uint8_t>(e);
    r->time_ns = time_ns;
    r->seq = residual_seq_++;
    if (isTc(e)) {
      allocateSequence(r->satellites, 2);
      r->satellites._buffer[0] = {canyon_v1_SYSTEM_GPS, 5, 1.5, 3.0};
      r->satellites._buffer[1] = {canyon_v1_SYSTEM_BEIDOU, 21, -2.5, 4.0};
    } else {
      r->has_position_residual = true;
      r->position_residual_enu[0] = 1.0;  // east
      r->position_residual_enu[1] = 2.0;  // north
      r->position_residual_enu[2] = 3.0;  // up
    }
    residuals_.write(r);
  }
  if (final_time_ns >= 0) writeFinalState(final_time_ns, ecef);
}

void FakeServer::publishFinalState(std::int64_t time_ns, const double (&ecef)[3]) {
  std::lock_guard<std::mutex> lock(mutex_);
  writeFinalState(time_ns, ecef);
}

void FakeServer::writeFinalState(std::int64_t time_ns, const double (&ecef)[3]) {
  OwnedSample<canyon_v1_FinalState> f;
  copyBounded(f->vehicle_id, vehicle_);
  f->estimator = canyon_v1_ESTIMATOR_FGO_TC;
  f->time_ns = time_ns;
  f->seq = final_seq_++;
  for (int i = 0; i < 3; ++i) f->state.position[i] = ecef[i] - 10;
  f->state.clock_mask = 0b0001;
  f->state.clock_bias_m[0] = 999.0;
  f->state.time_ns = time_ns;
  finals_.write(f);
}

void FakeServer::publishStatus(std::int64_t time_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  OwnedSample<canyon_v1_Status> s;
  copyBounded(s->vehicle_id, vehicle_);
  copyBounded(s->server_id, "fake-server");
  s->time_ns = time_ns;
  s->seq = status_seq_++;
  s->uptime_s = 12.5;
  s->memory_bytes = 3u << 20;
  allocateSequence(s->estimators, 4);
  for (int e = 0; e < 4; ++e) {
    canyon_v1_EstimatorStatus& row = s->estimators._buffer[e];
    row.estimator = static_cast<std::uint8_t>(e);
    row.enabled = states_[e].enabled;
    row.window_s = states_[e].window_s;
    row.batch = states_[e].batch;
    row.states = isFgo(e) ? 31 : 1;
    row.factors = isFgo(e) ? 95 : 3;
    row.updates = 100 + e;
    row.latency_p50_us = 150.5;
    row.latency_p99_us = 900.25;
    row.latency_max_us = 1500.5;
    row.cpu_p50_us = 120.25;
    row.cpu_p99_us = 800.5;
    row.cpu_max_us = 1200.75;
  }
  s->imu = {1000, 2, 0};
  s->pseudorange_epoch = {10, 1, 0};
  s->position_fix = {10, 0, 0};
  status_.write(s);
}

}  // namespace canyon::test
