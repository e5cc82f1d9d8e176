#pragma once
// ControlClient: sends one ControlRequest to the canyon-server(s) of a DDS domain and collects the
// replies meant for it (same client_id and request_id; replies to other clients are ignored).
//
// Before sending, it waits until a server's request reader has matched (volatile topic: a request
// sent before the match would be lost) and its own reply reader has matched a reply writer. With
// several servers on a domain, the one matched first may not be the addressed one, so the request
// is repeated until a reply comes.
// A request for one estimator ends with its reply. A request for all estimators ends when a reply
// for ESTIMATOR_ALL arrives, or replies for all four estimators did, or no further reply came
// within `settle` after the last one (a server that runs only some estimators answers for those).
// Every wait ends at `timeout` at the latest.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "idl/codes.h"
#include "idl/dds.h"
#include "solver/window.h"

namespace canyon {

struct ControlClientOptions {
  // Echoed by the server so this client keeps only its own replies (and a repeated request is
  // answered from its memory). Default: "canyon-ctl-<host>-<pid>-<random>", unique to each run.
  std::string client_id;
  // Longest wait for a server to match and for its reply (whole request).
  std::chrono::milliseconds timeout{5000};
  // For all-estimator requests: how long to wait for further replies after the last one.
  std::chrono::milliseconds settle{300};
  // Until the first reply, the request is sent again this often (same request id; the server
  // answers a repeat from its record of the first, without executing it twice).
  std::chrono::milliseconds resend{250};
  QosOptions qos;  // partition etc.; must agree with the server's
};

struct ControlTarget {
  std::string vehicle_id;                 // 1..32 characters
  std::optional<wire::Estimator> estimator;  // nullopt: all estimators (ESTIMATOR_ALL)
};

// An adaptive window's bounds as the wire carries them (docs/dds.md). In a request a bound of 0
// asks for the server's smoother.adaptive_window value.
struct AdaptiveBounds {
  double min_s = 0;
  double max_s = 0;
};

// What a set_window asks for: a fixed window, or the adaptive policy within bounds.
struct WindowRequest {
  std::optional<Window> window;
  std::optional<AdaptiveBounds> adaptive;  // set: adaptive (window unused)
};

// One reply, decoded.
struct ControlAnswer {
  std::string estimator;  // "ekf-lc" ... "fgo-tc", "all", or "code N" for an unknown code
  bool ok = false;
  std::string reason;     // the server's, when !ok
  std::optional<Window> window;  // in force after the request; nullopt for a filter (EKF), which has none
  bool enabled = false;
  std::int64_t time_ns = 0;  // the server's newest processed epoch of the vehicle (0: none yet)
  std::optional<AdaptiveBounds> adaptive;  // the policy's bounds when it chooses the window
};

// One request and the replies it got (or why none came).
struct ControlExchange {
  enum class Result { Answered, NoServer, NoReply };
  Result result = Result::NoReply;
  std::uint64_t request_id = 0;
  std::vector<ControlAnswer> answers;  // in arrival order
  bool allOk() const;                  // answered, and every answer ok
};

class ControlClient {
 public:
  // Creates the request writer and the reply reader on `participant`.
  ControlClient(const Participant& participant, ControlClientOptions options = {});

  // Throws std::invalid_argument for a vehicle id that does not fit the wire (empty, > 32
  // characters) or a set_window without a window; DdsError when DDS fails.
  ControlExchange send(const ControlTarget& target, wire::Command command,
                      std::optional<Window> window = std::nullopt);
  ControlExchange send(const ControlTarget& target, wire::Command command, const WindowRequest& window);

 private:
  ControlClientOptions options_;
  Writer<canyon_v1_ControlRequest> requests_;
  Reader<canyon_v1_ControlReply> replies_;
  std::uint64_t next_request_id_;
  std::uint64_t seq_ = 0;
};

}  // namespace canyon
