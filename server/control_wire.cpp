#include "server/control_wire.h"

#include <string>

#include "idl/bounded_string.h"
#include "idl/conversions/window.h"
#include "server/wire_outputs.h"
#include "solver/window.h"

namespace canyon {

ControlRequest controlRequestFromWire(const canyon_v1_ControlRequest& sample) {
  ControlRequest r;
  r.vehicle_id = std::string(boundedView(sample.vehicle_id));
  r.client_id = std::string(boundedView(sample.client_id));
  r.request_id = sample.request_id;
  r.seq = sample.seq;
  r.time = sample.time_ns;
  r.estimator = sample.estimator;
  r.command = sample.command;
  r.batch = sample.batch;
  r.window_s = sample.window_s;
  r.adaptive_window = sample.adaptive_window;
  r.adaptive_min_s = sample.adaptive_min_s;
  r.adaptive_max_s = sample.adaptive_max_s;
  return r;
}

OwnedSample<canyon_v1_ControlReply> makeControlReply(const ControlRequest& request, const ControlReply& reply,
                                                     std::uint64_t seq) {
  OwnedSample<canyon_v1_ControlReply> out;
  copyTruncated(out->vehicle_id, request.vehicle_id);
  copyTruncated(out->client_id, request.client_id);
  out->request_id = request.request_id;
  out->command = request.command;
  out->estimator = reply.estimator;
  out->ok = reply.ok;
  copyTruncated(out->reason, reply.reason);
  const wire::WireWindow window = wire::windowToWire(reply.window);
  out->batch = window.batch;
  out->window_s = window.window_s;
  out->enabled = reply.enabled;
  putAdaptiveWindow(reply.adaptive, out->adaptive_window, out->adaptive_min_s, out->adaptive_max_s);
  out->time_ns = reply.newest_epoch;
  out->seq = seq;
  return out;
}

}  // namespace canyon
