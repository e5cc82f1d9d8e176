#include "clients/ctl/ctl_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "clients/ctl/json_text.h"

namespace canyon {
namespace {

const char* resultName(ControlExchange::Result r) {
  switch (r) {
    case ControlExchange::Result::Answered: return "answered";
    case ControlExchange::Result::NoServer: return "no_server";
    case ControlExchange::Result::NoReply: return "no_reply";
  }
  return "unknown";
}

// A filter has no window: both keys null.
std::string windowJson(const std::optional<Window>& w) {
  if (!w) return "\"window_s\":null,\"batch\":null";
  return fmt::format("\"window_s\":{},\"batch\":{}", w->isBatch() ? "null" : jsonNumber(w->seconds()), w->isBatch());
}

// "15 s", or "15 s (adaptive 5-30 s)" when the adaptive policy chose it.
std::string windowCell(const std::optional<Window>& w, const std::optional<AdaptiveBounds>& adaptive) {
  if (!w) return "-";
  if (!adaptive) return w->label();
  return fmt::format("{} (adaptive {:g}-{:g} s)", w->label(), adaptive->min_s, adaptive->max_s);
}

// "adaptive":null for a fixed window or a filter.
std::string adaptiveJson(const std::optional<AdaptiveBounds>& adaptive) {
  if (!adaptive) return "\"adaptive\":null";
  return fmt::format("\"adaptive\":{{\"min_s\":{},\"max_s\":{}}}", jsonNumber(adaptive->min_s),
                     jsonNumber(adaptive->max_s));
}

// The window column: as wide as its widest cell, at least `narrowest`.
template <class Row>
std::size_t windowWidth(const std::vector<Row>& rows, std::size_t narrowest) {
  for (const Row& r : rows) narrowest = std::max(narrowest, windowCell(r.window, r.adaptive).size());
  return narrowest;
}

std::string countsJson(const TopicCountsView& c) {
  return fmt::format("{{\"received\":{},\"rejected\":{},\"lost\":{}}}", c.received, c.rejected, c.lost);
}

std::string mebibytes(std::uint64_t bytes) { return fmt::format("{:.1f} MiB", bytes / (1024.0 * 1024.0)); }

// "-" without a strapdown INS, "no" while it aligns, else the GPS time it aligned at.
std::string insCell(const EstimatorStatusView& e) {
  if (!e.strapdown) return "-";
  return e.aligned_since_ns ? fmt::format("since {:.3f} s", *e.aligned_since_ns * 1e-9) : std::string("no");
}

// "ins":null without a strapdown INS.
std::string insJson(const EstimatorStatusView& e) {
  if (!e.strapdown) return "\"ins\":null";
  return fmt::format("\"ins\":{{\"aligned\":{},\"aligned_since_ns\":{}}}", e.aligned_since_ns.has_value(),
                     e.aligned_since_ns ? std::to_string(*e.aligned_since_ns) : std::string("null"));
}

bool selected(const EstimatorStatusView& e, const std::string& estimator) {
  return estimator == "all" || e.estimator == estimator;
}

}  // namespace

std::string controlTable(const std::string& command, const ControlTarget& target, const ControlExchange& outcome) {
  std::string out;
  if (outcome.result != ControlExchange::Result::Answered) return out;
  out += fmt::format("{} for vehicle {} (request {})\n", command, target.vehicle_id, outcome.request_id);
  const std::size_t width = windowWidth(outcome.answers, 10);
  out += fmt::format("  {:<9} {:<8} {:<{}} {:<8} {}\n", "estimator", "result", "window", width, "enabled", "reason");
  for (const ControlAnswer& a : outcome.answers)
    out += fmt::format("  {:<9} {:<8} {:<{}} {:<8} {}\n", a.estimator, a.ok ? "ok" : "refused",
                       windowCell(a.window, a.adaptive), width, a.enabled ? "yes" : "no", a.reason);
  return out;
}

std::string controlJson(const std::string& command, const ControlTarget& target, const ControlExchange& outcome) {
  std::string replies;
  for (const ControlAnswer& a : outcome.answers) {
    if (!replies.empty()) replies += ",";
    replies += fmt::format("{{\"estimator\":{},\"ok\":{},\"reason\":{},{},\"enabled\":{},{}}}", jsonString(a.estimator),
                           a.ok, jsonString(a.reason), windowJson(a.window), a.enabled, adaptiveJson(a.adaptive));
  }
  return fmt::format("{{\"command\":{},\"vehicle\":{},\"request_id\":{},\"result\":\"{}\",\"ok\":{},\"replies\":[{}]}}\n",
                     jsonString(command), jsonString(target.vehicle_id), outcome.request_id,
                     resultName(outcome.result), outcome.allOk(), replies);
}

std::string statusTable(const std::vector<StatusView>& statuses, const std::string& estimator) {
  std::string out;
  for (const StatusView& s : statuses) {
    if (s.vehicle_id.empty()) {
      out += fmt::format("server {}  serves no vehicle yet  uptime {:.1f} s  memory {}  status #{}\n", s.server_id,
                         s.uptime_s, mebibytes(s.memory_bytes), s.seq);
      continue;
    }
    out += fmt::format("vehicle {}  server {}  data time {:.3f} s (GPS)  uptime {:.1f} s  memory {}  status #{}\n",
                       s.vehicle_id, s.server_id, s.time_ns * 1e-9, s.uptime_s, mebibytes(s.memory_bytes), s.seq);
    const std::size_t width = windowWidth(s.estimators, 9);
    // Per update: wall time p50 / p99 / max, then the server thread's CPU time p50 / p99 / max.
    out += fmt::format("  {:<9} {:<7} {:>{}} {:>7} {:>8} {:>9} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}  {}\n",
                       "estimator", "enabled", "window", width, "states", "factors", "updates", "p50 us", "p99 us",
                       "max us", "cpu p50", "cpu p99", "cpu max", "INS aligned");
    for (const EstimatorStatusView& e : s.estimators) {
      if (!selected(e, estimator)) continue;
      out += fmt::format(
          "  {:<9} {:<7} {:>{}} {:>7} {:>8} {:>9} {:>10.1f} {:>10.1f} {:>10.1f} {:>10.1f} {:>10.1f} {:>10.1f}  {}\n",
          e.estimator, e.enabled ? "yes" : "no", windowCell(e.window, e.adaptive), width, e.states, e.factors,
          e.updates, e.latency_p50_us, e.latency_p99_us, e.latency_max_us, e.cpu_p50_us, e.cpu_p99_us, e.cpu_max_us,
          insCell(e));
    }
    out += fmt::format("  {:<18} {:>10} {:>10} {:>10}\n", "input topic", "received", "rejected", "lost");
    const std::pair<const char*, const TopicCountsView*> topics[] = {
        {"imu", &s.imu}, {"pseudorange_epoch", &s.pseudorange_epoch}, {"position_fix", &s.position_fix}};
    for (const auto& [name, c] : topics)
      out += fmt::format("  {:<18} {:>10} {:>10} {:>10}\n", name, c->received, c->rejected, c->lost);
  }
  return out;
}

std::string statusJson(const std::vector<StatusView>& statuses, const std::string& estimator) {
  std::string items;
  for (const StatusView& s : statuses) {
    std::string rows;
    for (const EstimatorStatusView& e : s.estimators) {
      if (!selected(e, estimator)) continue;
      if (!rows.empty()) rows += ",";
      rows += fmt::format(
          "{{\"estimator\":{},\"enabled\":{},{},\"states\":{},\"factors\":{},\"updates\":{},\"latency_p50_us\":{},"
          "\"latency_p99_us\":{},{},{},\"latency_max_us\":{},\"cpu_p50_us\":{},\"cpu_p99_us\":{},\"cpu_max_us\":{}}}",
          jsonString(e.estimator), e.enabled, windowJson(e.window), e.states, e.factors, e.updates,
          jsonNumber(e.latency_p50_us), jsonNumber(e.latency_p99_us), insJson(e), adaptiveJson(e.adaptive),
          jsonNumber(e.latency_max_us), jsonNumber(e.cpu_p50_us), jsonNumber(e.cpu_p99_us), jsonNumber(e.cpu_max_us));
    }
    if (!items.empty()) items += ",";
    items += fmt::format(
        "{{\"vehicle\":{},\"server\":{},\"time_ns\":{},\"seq\":{},\"uptime_s\":{},\"memory_bytes\":{},"
        "\"estimators\":[{}],\"imu\":{},\"pseudorange_epoch\":{},\"position_fix\":{}}}",
        jsonString(s.vehicle_id), jsonString(s.server_id), s.time_ns, s.seq, jsonNumber(s.uptime_s), s.memory_bytes,
        rows, countsJson(s.imu), countsJson(s.pseudorange_epoch), countsJson(s.position_fix));
  }
  return fmt::format("{{\"statuses\":[{}]}}\n", items);
}

}  // namespace canyon
