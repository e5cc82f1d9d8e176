#pragma once
// The control desk's requests and replies (server/control_desk.h) to and from their wire samples.
#include <cstdint>

#include "idl/canyon.h"
#include "idl/owned_sample.h"
#include "server/control_desk.h"

namespace canyon {

ControlRequest controlRequestFromWire(const canyon_v1_ControlRequest& sample);
// Vehicle, client, request id and command echo the request; a batch window travels as batch with
// window_s 0. Texts too long for the wire are cut to fit.
OwnedSample<canyon_v1_ControlReply> makeControlReply(const ControlRequest& request, const ControlReply& reply,
                                                     std::uint64_t seq);

}  // namespace canyon
