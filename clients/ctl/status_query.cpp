#include "clients/ctl/status_query.h"

#include <fmt/format.h>

#include <map>
#include <set>
#include <utility>

#include "idl/bounded_string.h"
#include "idl/codes.h"
#include "idl/conversions/window.h"

namespace canyon {
namespace {

using Clock = std::chrono::steady_clock;

TopicCountsView countsView(const canyon_v1_TopicCounts& c) { return {c.received, c.rejected, c.lost}; }

}  // namespace

StatusView statusView(const canyon_v1_Status& status) {
  StatusView view;
  view.vehicle_id = std::string(boundedView(status.vehicle_id));
  view.server_id = std::string(boundedView(status.server_id));
  view.time_ns = status.time_ns;
  view.seq = status.seq;
  view.uptime_s = status.uptime_s;
  view.memory_bytes = status.memory_bytes;
  for (std::uint32_t i = 0; i < status.estimators._length; ++i) {
    const canyon_v1_EstimatorStatus& e = status.estimators._buffer[i];
    EstimatorStatusView row;
    const auto known = wire::estimatorFromCode(e.estimator);
    row.estimator = known ? std::string(wire::estimatorName(*known)) : fmt::format("code {}", e.estimator);
    row.enabled = e.enabled;
    row.window = wire::windowOf(e.estimator, e.batch, e.window_s);
    if (e.adaptive_window && row.window) row.adaptive = AdaptiveBounds{e.adaptive_min_s, e.adaptive_max_s};
    row.states = e.states;
    row.factors = e.factors;
    row.updates = e.updates;
    row.latency_p50_us = e.latency_p50_us;
    row.latency_p99_us = e.latency_p99_us;
    row.latency_max_us = e.latency_max_us;
    row.cpu_p50_us = e.cpu_p50_us;
    row.cpu_p99_us = e.cpu_p99_us;
    row.cpu_max_us = e.cpu_max_us;
    row.strapdown = e.strapdown;
    if (e.strapdown && e.aligned) row.aligned_since_ns = e.aligned_since_ns;
    view.estimators.push_back(std::move(row));
  }
  view.imu = countsView(status.imu);
  view.pseudorange_epoch = countsView(status.pseudorange_epoch);
  view.position_fix = countsView(status.position_fix);
  return view;
}

std::vector<StatusView> queryStatus(const Participant& participant, const StatusQueryOptions& options) {
  Reader<canyon_v1_Status> reader(participant, options.qos);
  const auto deadline = Clock::now() + options.timeout;
  const auto until = [](Clock::time_point t) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(t - Clock::now());
  };
  std::map<std::pair<std::string, std::string>, StatusView> newest;
  if (!reader.waitForMatch(until(deadline))) return {};
  std::optional<Clock::time_point> settle_until;
  while (true) {
    const Clock::time_point end = settle_until ? std::min(*settle_until, deadline) : deadline;
    if (Clock::now() >= end) break;
    SampleBatch<canyon_v1_Status> batch = reader.take(64, until(end));
    for (const canyon_v1_Status& s : batch) {
      StatusView view = statusView(s);
      if (options.vehicle_id && view.vehicle_id != *options.vehicle_id) continue;
      auto key = std::make_pair(view.vehicle_id, view.server_id);
      auto it = newest.find(key);
      if (it == newest.end() || it->second.seq <= view.seq) newest[key] = std::move(view);
    }
    if (!newest.empty() && !settle_until) settle_until = Clock::now() + options.settle;
  }
  // A server's status from before it served a vehicle stays the newest of its (empty) key: once
  // the server has vehicle statuses, it is out of date.
  std::set<std::string> serving;
  for (const auto& [key, view] : newest)
    if (!key.first.empty()) serving.insert(key.second);
  std::vector<StatusView> out;
  for (auto& [key, view] : newest)
    if (!key.first.empty() || !serving.count(key.second)) out.push_back(std::move(view));
  return out;
}

}  // namespace canyon
