#include "clients/common/control_client.h"

#include <fmt/format.h>
#include <unistd.h>

#include <random>
#include <set>
#include <stdexcept>

#include "idl/bounded_string.h"
#include "idl/conversions/window.h"

namespace canyon {
namespace {

using Clock = std::chrono::steady_clock;

// GPS time of the requester's clock (informational only on the wire): Unix time shifted to the
// GPS epoch, plus the 18 leap seconds in force since 2017.
std::int64_t gpsNowNanos() {
  const auto unix_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                           std::chrono::system_clock::now().time_since_epoch())
                           .count();
  return unix_ns - 315964800LL * 1000000000LL + 18LL * 1000000000LL;
}

std::string estimatorLabel(std::uint8_t code) {
  if (code == canyon_v1_ESTIMATOR_ALL) return "all";
  if (auto e = wire::estimatorFromCode(code)) return std::string(wire::estimatorName(*e));
  return fmt::format("code {}", code);
}

}  // namespace

bool ControlExchange::allOk() const {
  if (result != Result::Answered || answers.empty()) return false;
  for (const ControlAnswer& a : answers)
    if (!a.ok) return false;
  return true;
}

namespace {
// Unique to this run of the program: the server answers a repeated (client id, request id) from
// its memory, and in containers a program is often PID 1 under the same host name every time it
// (re)starts, so the pid alone would make a new run receive an earlier run's answer.
std::string defaultClientId() {
  char host[65] = {};
  if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  std::random_device random;
  return fmt::format("canyon-ctl-{}-{}-{:08x}", std::string_view(host).substr(0, 24), ::getpid(),
                     static_cast<unsigned>(random()));
}
}  // namespace

ControlClient::ControlClient(const Participant& participant, ControlClientOptions options)
    : options_(std::move(options)),
      requests_(participant, options_.qos),
      replies_(participant, options_.qos),
      next_request_id_(1) {
  if (options_.client_id.empty()) options_.client_id = defaultClientId();
}

ControlExchange ControlClient::send(const ControlTarget& target, wire::Command command,
                                   std::optional<Window> window) {
  return send(target, command, WindowRequest{window, std::nullopt});
}

ControlExchange ControlClient::send(const ControlTarget& target, wire::Command command,
                                   const WindowRequest& window_request) {
  const std::optional<Window>& window = window_request.window;
  if (command == wire::Command::SetWindow && !window && !window_request.adaptive)
    throw std::invalid_argument("set_window needs a window (seconds, batch or adaptive)");
  OwnedSample<canyon_v1_ControlRequest> request;
  if (target.vehicle_id.empty() || !copyBounded(request->vehicle_id, target.vehicle_id))
    throw std::invalid_argument(fmt::format("vehicle id '{}': must be 1..32 characters", target.vehicle_id));
  if (!copyBounded(request->client_id, options_.client_id))
    throw std::invalid_argument(fmt::format("client id '{}': must be at most 64 characters", options_.client_id));
  ControlExchange outcome;
  outcome.request_id = next_request_id_++;
  request->time_ns = gpsNowNanos();
  request->seq = seq_++;
  request->request_id = outcome.request_id;
  request->estimator = target.estimator ? wire::code(*target.estimator) : canyon_v1_ESTIMATOR_ALL;
  request->command = wire::code(command);
  if (window) {
    const wire::WireWindow w = wire::windowToWire(*window);
    request->batch = w.batch;
    request->window_s = w.window_s;
  }
  if (window_request.adaptive) {
    request->adaptive_window = true;
    request->adaptive_min_s = window_request.adaptive->min_s;
    request->adaptive_max_s = window_request.adaptive->max_s;
  }

  const auto deadline = Clock::now() + options_.timeout;
  const auto left = [&] { return std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now()); };
  // Both directions must be matched: a request or reply sent before its match is not delivered.
  if (!requests_.waitForMatch(left()) || !replies_.waitForMatch(left())) {
    outcome.result = ControlExchange::Result::NoServer;
    return outcome;
  }
  requests_.write(request);
  auto resend_at = Clock::now() + options_.resend;

  std::set<std::uint8_t> answered;
  std::optional<Clock::time_point> settle_until;
  const auto until = [](Clock::time_point t) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(t - Clock::now());
  };
  while (Clock::now() < deadline) {
    // The server the request is for may have matched after the first copy went out (another
    // server on the domain satisfied the match): repeat it, same request id, until answered.
    if (outcome.answers.empty() && Clock::now() >= resend_at) {
      request->seq = seq_++;
      requests_.write(request);
      resend_at = Clock::now() + options_.resend;
    }
    auto wait = left();
    if (settle_until) wait = std::min(wait, until(*settle_until));
    if (outcome.answers.empty()) wait = std::min(wait, until(resend_at));
    if (wait.count() <= 0 && settle_until && Clock::now() >= *settle_until) break;
    if (wait.count() < 0) wait = std::chrono::nanoseconds(0);
    SampleBatch<canyon_v1_ControlReply> batch = replies_.take(64, wait);
    for (const canyon_v1_ControlReply& reply : batch) {
      if (reply.request_id != outcome.request_id || boundedView(reply.client_id) != options_.client_id ||
          boundedView(reply.vehicle_id) != target.vehicle_id)
        continue;  // another client's reply, or an old one
      if (answered.count(reply.estimator)) continue;  // the answer to a repeated copy
      ControlAnswer answer;
      answer.estimator = estimatorLabel(reply.estimator);
      answer.ok = reply.ok;
      answer.reason = std::string(boundedView(reply.reason));
      answer.window = wire::windowOf(reply.estimator, reply.batch, reply.window_s);
      answer.enabled = reply.enabled;
      answer.time_ns = reply.time_ns;
      if (reply.adaptive_window) answer.adaptive = AdaptiveBounds{reply.adaptive_min_s, reply.adaptive_max_s};
      outcome.answers.push_back(std::move(answer));
      answered.insert(reply.estimator);
    }
    if (outcome.answers.empty()) continue;
    outcome.result = ControlExchange::Result::Answered;
    if (target.estimator || answered.count(canyon_v1_ESTIMATOR_ALL) || answered.size() >= 4) break;
    if (!batch.empty()) settle_until = Clock::now() + options_.settle;
  }
  if (outcome.answers.empty()) outcome.result = ControlExchange::Result::NoReply;
  return outcome;
}

}  // namespace canyon
