#include "server/control_desk.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>

#include "idl/codes.h"
#include "idl/conversions/window.h"
#include "server/estimator_codes.h"
#include "solver/window.h"

namespace canyon {
namespace {

ControlCommand controlCommandOf(wire::Command c) {
  switch (c) {
    case wire::Command::GetWindow: return ControlCommand::GetWindow;
    case wire::Command::SetWindow: return ControlCommand::SetWindow;
    case wire::Command::Enable: return ControlCommand::Enable;
    case wire::Command::Disable: return ControlCommand::Disable;
    case wire::Command::Reset: return ControlCommand::Reset;
    case wire::Command::GetProgress: return ControlCommand::GetProgress;
  }
  return ControlCommand::GetWindow;
}

ControlReply replyOf(std::uint8_t estimator, const ControlOutcome& outcome, GpsNanos newest_epoch) {
  return ControlReply{estimator,       outcome.ok,   outcome.reason,  outcome.window,
                      outcome.enabled, newest_epoch, outcome.adaptive};
}

// The request's bounds, each 0 taken from the session's config; step, recent part and false alarm
// are always the config's.
AdaptiveWindowOptions adaptiveBoundsOf(const ControlRequest& request, const VehicleSession& session) {
  AdaptiveWindowOptions bounds = session.adaptiveWindowDefaults();
  if (request.adaptive_min_s != 0) bounds.min_s = request.adaptive_min_s;
  if (request.adaptive_max_s != 0) bounds.max_s = request.adaptive_max_s;
  return bounds;
}

std::string windowName(const ControlOutcome& outcome) {
  if (outcome.adaptive) return outcome.window->label() + " (" + adaptiveWindowLabel(*outcome.adaptive) + ")";
  return outcome.window ? outcome.window->label() : "none";
}

std::string targetName(const ControlOrder& order) {
  return order.estimator ? std::string(estimatorName(*order.estimator)) : std::string("all");
}

}  // namespace

ControlDesk::ControlDesk(std::size_t remembered_clients) : capacity_(std::max<std::size_t>(1, remembered_clients)) {}

std::optional<Refusal> ControlDesk::check(const ControlRequest& request, const VehicleSession* session,
                                          const std::vector<std::string>& served) const {
  if (request.vehicle_id.empty()) return Refusal{RefusalCode::BadVehicleId, "vehicle_id is empty"};
  const auto command = wire::commandFromCode(request.command);
  if (!command)
    return Refusal{RefusalCode::UnknownCode,
                   fmt::format("unknown command code {} (get_window 0, set_window 1, enable 2, disable 3, reset 4, get_progress 5)",
                               int{request.command})};
  if (request.estimator != canyon_v1_ESTIMATOR_ALL && !estimatorKindFromWire(request.estimator))
    return Refusal{RefusalCode::UnknownCode,
                   fmt::format("unknown estimator code {} (ekf-lc 0, ekf-tc 1, fgo-lc 2, fgo-tc 3, all 255)",
                               int{request.estimator})};
  const bool adaptive = *command == wire::Command::SetWindow && request.adaptive_window;
  if (*command == wire::Command::SetWindow && !adaptive && !wire::windowFromWire(request.batch, request.window_s))
    return Refusal{RefusalCode::InvalidValue,
                   fmt::format("window_s {} is not a number of seconds >= 0 (set batch for an unbounded window)",
                               request.window_s)};
  if (!session) {
    std::string known;
    for (const std::string& id : served) known += (known.empty() ? "" : ", ") + id;
    return Refusal{RefusalCode::BadVehicleId, fmt::format("unknown vehicle '{}' (this server serves: {})",
                                                          request.vehicle_id, known.empty() ? "none yet" : known)};
  }
  if (adaptive)
    if (const auto problem = adaptiveBoundsOf(request, *session).problem())
      return Refusal{RefusalCode::InvalidValue, "adaptive window: " + *problem};
  return std::nullopt;
}

ControlResponse ControlDesk::answer(const ControlRequest& request, VehicleSession* session,
                                  const std::vector<std::string>& served) {
  ControlResponse answer;
  if (const auto seen = remembered_.find(request.client_id);
      seen != remembered_.end() && seen->second.request_id == request.request_id &&
      seen->second.vehicle_id == request.vehicle_id) {
    seen->second.last_use = ++uses_;
    answer.replies = seen->second.replies;
    answer.repeated = true;
    return answer;
  }
  ControlOrder order;
  if (request.estimator != canyon_v1_ESTIMATOR_ALL) order.estimator = estimatorKindFromWire(request.estimator);
  answer.refusal = check(request, session, served);
  if (answer.refusal) {
    ControlOutcome now;  // what is in force, for a known vehicle
    if (session) {
      ControlOrder get;
      get.estimator = order.estimator;
      now = session->control(get);
    }
    now.ok = false;
    now.reason = answer.refusal->reason;
    answer.replies.push_back(replyOf(request.estimator, now, session ? session->newestEpochTime() : 0));
  } else {
    order.command = controlCommandOf(*wire::commandFromCode(request.command));
    if (order.command == ControlCommand::SetWindow && request.adaptive_window)
      order.adaptive = adaptiveBoundsOf(request, *session);
    else if (order.command == ControlCommand::SetWindow)
      order.window = wire::windowFromWire(request.batch, request.window_s);
    if (order.command == ControlCommand::GetWindow && !order.estimator) {
      // Each estimator has its own window: a get_window of all answers for each.
      for (EstimatorKind kind : kAllEstimators) {
        ControlOrder one = order;
        one.estimator = kind;
        answer.replies.push_back(replyOf(wireEstimatorCode(kind), session->control(one), session->newestEpochTime()));
      }
    } else {
      const ControlOutcome outcome = session->control(order);
      answer.replies.push_back(replyOf(request.estimator, outcome, session->newestEpochTime()));
      if (!outcome.ok) {
        answer.refusal = Refusal{RefusalCode::InvalidValue, outcome.reason};
      } else {
        spdlog::info("vehicle '{}': {} {} -> window {}, {}", request.vehicle_id, wire::commandName(*wire::commandFromCode(request.command)),
                     targetName(order), windowName(outcome), outcome.enabled ? "enabled" : "disabled");
      }
    }
  }
  remember(request, answer.replies);
  return answer;
}

void ControlDesk::remember(const ControlRequest& request, const std::vector<ControlReply>& replies) {
  if (remembered_.size() >= capacity_ && !remembered_.count(request.client_id)) {
    const auto oldest = std::min_element(remembered_.begin(), remembered_.end(), [](const auto& a, const auto& b) {
      return a.second.last_use < b.second.last_use;
    });
    remembered_.erase(oldest);
  }
  remembered_[request.client_id] = Remembered{request.request_id, request.vehicle_id, replies, ++uses_};
}

}  // namespace canyon
