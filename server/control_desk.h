#pragma once
// ControlDesk: the server's control protocol, without DDS. A ControlRequest (its fields, as read
// off the wire) becomes an order a vehicle session executes, or a refusal; the session's outcome
// becomes the reply (one per estimator for a get_window of all of them); the replies are
// remembered per client, so that a repeated request (same client, request id and vehicle: ctl
// re-sends until answered) is answered again without being executed twice.
// server.cpp only moves the fields between the wire and the desk.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "server/control_order.h"
#include "server/vehicle_session.h"
#include "solver/refusal.h"
#include "solver/time.h"

namespace canyon {

// The fields of a ControlRequest sample (idl/canyon.idl), codes as on the wire.
struct ControlRequest {
  std::string vehicle_id, client_id;
  std::uint64_t request_id = 0;
  std::uint64_t seq = 0;     // of the request sample
  GpsNanos time = 0;         // of the request sample
  std::uint8_t estimator = 0;
  std::uint8_t command = 0;
  bool batch = false;
  double window_s = 0;
  bool adaptive_window = false;  // set_window to the adaptive policy (batch, window_s unused)
  double adaptive_min_s = 0;     // 0: the session's default (smoother.adaptive_window)
  double adaptive_max_s = 0;
};

// The fields of one ControlReply (vehicle, client, request id and command echo the request).
struct ControlReply {
  std::uint8_t estimator = 0;  // the code answered for: the request's, or one estimator of "all"
  bool ok = false;
  std::string reason;          // empty when ok
  std::optional<Window> window;  // in force afterwards (none for a filter)
  bool enabled = false;
  GpsNanos newest_epoch = 0;   // the vehicle's newest processed epoch (0: none, or no session)
  std::optional<AdaptiveWindowOptions> adaptive;  // the policy's bounds when it chooses the window
};

struct ControlResponse {
  std::vector<ControlReply> replies;
  std::optional<Refusal> refusal;  // why the request was not executed (published as a Diagnostic)
  bool repeated = false;           // answered from memory, nothing executed
};

class ControlDesk {
 public:
  explicit ControlDesk(std::size_t remembered_clients = 256);

  // `session`: the addressed vehicle's session, nullptr when the server has none for it;
  // `served`: the vehicle ids it has, for the reason of a refusal. A refused request changes
  // nothing, but a known vehicle's reply still says what is in force.
  ControlResponse answer(const ControlRequest& request, VehicleSession* session,
                       const std::vector<std::string>& served);

  std::size_t rememberedClients() const { return remembered_.size(); }

 private:
  std::optional<Refusal> check(const ControlRequest& request, const VehicleSession* session,
                               const std::vector<std::string>& served) const;
  void remember(const ControlRequest& request, const std::vector<ControlReply>& replies);

  struct Remembered {
    std::uint64_t request_id = 0;
    std::string vehicle_id;
    std::vector<ControlReply> replies;
    std::uint64_t last_use = 0;
  };
  std::size_t capacity_;
  std::map<std::string, Remembered> remembered_;  // by client id; the least recently used leaves first
  std::uint64_t uses_ = 0;
};

}  // namespace canyon
